#include "adaptation/sogpr.h"

#include "adaptation/simd_kernels.h"
#include "core/input_error.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ebba::adaptation {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

const char* toString(LearnResult r) {
  switch (r) {
    case LearnResult::SampleLearning:
      return "sample";
    case LearnResult::Augmented:
      return "augmented";
    case LearnResult::Replaced:
      return "replaced";
  }
  return "?";
}

const char* toString(SogprPosterior p) {
  return p == SogprPosterior::Sparse ? "sparse" : "targets";
}

SogprPosterior parseSogprPosterior(const std::string& name, const std::string& what) {
  if (name == "targets") return SogprPosterior::Targets;
  if (name == "sparse") return SogprPosterior::Sparse;
  throw InputError(what + " must be targets or sparse, not '" + name + "'");
}

Sogpr::Sogpr(int input_dim, int output_dim, const SogprOptions& options,
             const GpHyperparameters& hyper)
    : d_(input_dim),
      a_(output_dim),
      m_(options.budget),
      opt_(options),
      kernel_(hyper, input_dim),
      prior_mean_(Eigen::VectorXd::Zero(output_dim)),
      delta_min_(options.delta_min) {
  if (d_ < 1 || a_ < 1) throw std::invalid_argument("Sogpr: dimensions must be >= 1");
  if (m_ < 1) throw std::invalid_argument("Sogpr: budget M must be >= 1");
  if (opt_.alpha_mem < 0 || opt_.alpha_mem > 1)
    throw std::invalid_argument("Sogpr: alpha_mem must be in [0, 1]");
  if (kernel_.noiseVariance() <= 0)
    throw std::invalid_argument("Sogpr: sigma_n must be > 0 (duplicates need the noise term)");
  x_.setZero(d_, m_);
  xs_.setZero(d_, m_);
  y_.setZero(m_, a_);
  k_.setZero(m_, m_);
  kinv_.setZero(m_, m_);
  alpha_.setZero(m_, a_);
  nn_dist_.setConstant(m_, kInf);
  nn_idx_.assign(m_, -1);
  stamp_.assign(m_, 0);
  diff_.setZero(d_, m_);
  d2_.setZero(m_);
  ks_.setZero(m_);
  e_.setZero(m_);
  xs_buf_.setZero(d_);
  y_buf_.setZero(a_);
  f_buf_.setZero(m_);
  tmp_.setZero(m_);
  p_buf_.setZero(m_, 2);
  pty_buf_.setZero(2, a_);
  res_buf_.setZero(m_);
  q_buf_.setZero(m_, 2);
  if (opt_.sparse_refresh_interval < 1)
    throw std::invalid_argument("Sogpr: sparse_refresh_interval must be >= 1");
  if (!(opt_.sparse_memory >= 0) || !std::isfinite(opt_.sparse_memory))
    throw std::invalid_argument("Sogpr: sparse_memory must be >= 0 (0: every sample)");
  // A sliding window forgets elements but not the samples they explained: that evidence would
  // then fall on the tails of the elements left (measured: 25x the error of the targets on a
  // drifting stream). Importance-based replacement keeps the elements spread over the samples.
  if (sparse() && opt_.replacement != ReplacementType::Importance)
    throw std::invalid_argument(
        "Sogpr: the sparse posterior needs importance-based replacement (a sliding window "
        "forgets the elements but not the samples they explained)");
  if (sparse()) {
    sp_p_.setZero(m_, m_);
    sp_b_.setZero(m_, a_);
    sp_w_.setZero(m_, a_);
    sp_s_.setZero(m_);
    sp_g_.setZero(m_);
    sp_y_.setZero(a_);
    sp_r_.setZero(a_);
  }
}

void Sogpr::setPriorMean(const Eigen::VectorXd& mean) {
  if (mean.size() != a_) throw std::invalid_argument("Sogpr::setPriorMean: wrong size");
  y_.topRows(n_).rowwise() += (prior_mean_ - mean).transpose();
  // Sparse posterior: B = sum_n k_n (y_n - prior)^T moves by s (prior_old - prior_new)^T.
  if (sparse()) sp_b_.topRows(n_).noalias() += sp_s_.head(n_) * (prior_mean_ - mean).transpose();
  prior_mean_ = mean;
  if (n_ > 0) alpha_.topRows(n_).noalias() = kinv_.topLeftCorner(n_, n_) * y_.topRows(n_);
  if (sparse() && n_ > 0) sparseRefactor();
}

Eigen::MatrixXd Sogpr::outputs() const {
  Eigen::MatrixXd y = y_.topRows(n_);
  y.rowwise() += prior_mean_.transpose();
  return y;
}

// Squared Euclidean distances |x - x_i|^2 to every kernel element (eq. 6.6, 6.7) into d2_.
void Sogpr::rawSqDist(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  squaredDistances(x_.leftCols(n_), x, d2_.head(n_));
}

// k_s: the noise-free kernel (eq. 6.2, m != n) between x and every kernel element, into ks_.
// With a shared lengthscale it reuses d2_ (call rawSqDist first).
void Sogpr::kernelVector(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  const double sf2 = kernel_.signalVariance();
  if (kernel_.shared()) {
    const double c = -0.5 * kernel_.sharedInvL2();
    rbfValues(d2_.head(n_), c, sf2, ks_.head(n_));
    return;
  }
  kernel_.scale(x, xs_buf_);
  diff_.leftCols(n_) = xs_.leftCols(n_).colwise() - xs_buf_;
  ks_.head(n_) = sf2 * (-0.5 * diff_.leftCols(n_).colwise().squaredNorm().array()).exp();
}

void Sogpr::predict(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> mean,
                    Eigen::Ref<Eigen::VectorXd> variance) const {
  const double sf2 = kernel_.signalVariance();
  if (n_ == 0) {
    mean = prior_mean_;
    variance.setConstant(sf2);
    return;
  }
  if (kernel_.shared()) rawSqDist(x);
  kernelVector(x);
  const auto ks = ks_.head(n_);
  // Eq. 6.3: mu = k_*^T K^-1 y for all outputs at once (alpha = K^-1 Y), or the sparse
  // posterior's mu = k_*^T W.
  mean.noalias() = (sparse() ? sp_w_ : alpha_).topRows(n_).transpose() * ks;
  mean += prior_mean_;
  // Eq. 6.4: sigma^2 = k_** - k_*^T K^-1 k_* (K^-1 is kept whole and symmetric; the quadratic
  // form reads its upper triangle, with the CPU's widest kernel).
  variance.setConstant(std::max(0.0, sf2 - symmetricQuadForm(kinv_.topLeftCorner(n_, n_), ks)));
}

void Sogpr::predictBatch(const Eigen::Ref<const Eigen::MatrixXd>& xs,
                         Eigen::Ref<Eigen::MatrixXd> means,
                         Eigen::Ref<Eigen::VectorXd> variances) const {
  const Eigen::Index b = xs.cols();
  if (xs.rows() != d_ || means.rows() != a_ || means.cols() != b || variances.size() != b)
    throw std::invalid_argument("Sogpr::predictBatch: wrong size");
  const double sf2 = kernel_.signalVariance();
  if (n_ == 0) {
    means.colwise() = prior_mean_;
    variances.setConstant(sf2);
    return;
  }
  if (ks_batch_.rows() != n_ || ks_batch_.cols() != b) ks_batch_.resize(n_, b);
  for (Eigen::Index j = 0; j < b; ++j) {
    if (kernel_.shared()) rawSqDist(xs.col(j));
    kernelVector(xs.col(j));
    ks_batch_.col(j) = ks_.head(n_);
  }
  // Eq. 6.3 and 6.4 for every column, as in predict() (a matrix-vector product per column: for
  // 7 x M by M x B, 4 % faster per solve than Eigen's blocked matrix product, bench_model).
  const auto w = (sparse() ? sp_w_ : alpha_).topRows(n_);
  for (Eigen::Index j = 0; j < b; ++j) means.col(j).noalias() = w.transpose() * ks_batch_.col(j);
  means.colwise() += prior_mean_;
  symmetricQuadForms(kinv_.topLeftCorner(n_, n_), ks_batch_, variances);
  variances = (sf2 - variances.array()).cwiseMax(0.0).matrix();
}

LearnResult Sogpr::learn(const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (x.size() != d_ || y.size() != a_) throw std::invalid_argument("Sogpr::learn: wrong size");
  if (!x.allFinite() || !y.allFinite())
    throw std::invalid_argument("Sogpr::learn: non-finite sample");
  ++stats_.samples;
  y_buf_ = y - prior_mean_;
  if (!sparse()) return learnOne(x);
  sp_y_ = y_buf_;
  const long long hyper_before = stats_.hyper_optimizations;
  const LearnResult r = learnOne(x);
  // A hyperparameter fit rebuilt the posterior from the elements, this sample among them.
  if (stats_.hyper_optimizations == hyper_before)
    sparseObserve(x, r != LearnResult::SampleLearning);
  return r;
}

// learn() after the checks, with y_buf_ = y - prior mean.
LearnResult Sogpr::learnOne(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (n_ == 0) {
    augment(0, x, false);
    return LearnResult::Augmented;
  }
  rawSqDist(x);
  int sim = 0;
  const double dmin = d2_.head(n_).minCoeff(&sim);  // eq. 6.7
  // Eq. 6.6 writes the squared norm, but the thesis' own observations (Sarcos fills M = 200
  // within ~250 samples at delta_min = 0.3, Fig. 6.8c) match the plain Euclidean distance: the
  // squared one leaves the kernel at ~120 elements after 3500 Sarcos samples. So DD compares
  // |x_s - x_sim| with delta_min.
  double importance = std::sqrt(dmin);
  bool have_e = false;
  if (opt_.importance == ImportanceType::Variance) {
    // Variance-based importance: eq. 6.4 at x_s.
    kernelVector(x);
    e_.head(n_).noalias() =
        kinv_.topLeftCorner(n_, n_).selfadjointView<Eigen::Lower>() * ks_.head(n_);
    importance = kernel_.signalVariance() - ks_.head(n_).dot(e_.head(n_));
    have_e = true;
  }
  if (importance > delta_min_) {
    const bool full = n_ == m_;
    caseLearning(x, have_e);
    return full ? LearnResult::Replaced : LearnResult::Augmented;
  }
  // Sample learning, eq. 6.8: y_sim = alpha_mem y_sim + (1 - alpha_mem) y_s, and the matching
  // rank-one change of alpha = K^-1 Y.
  ++stats_.sample_learning;
  if (opt_.alpha_mem < 1.0) {
    y_buf_ = (1.0 - opt_.alpha_mem) * (y_buf_ - y_.row(sim).transpose());
    y_.row(sim) += y_buf_.transpose();
    // Column sim of the symmetric K^-1 is its row sim (both triangles are kept).
    alpha_.topRows(n_).noalias() += kinv_.col(sim).head(n_) * y_buf_.transpose();
    if (opt_.alpha_refresh_interval > 0 && ++since_alpha_ >= opt_.alpha_refresh_interval) {
      since_alpha_ = 0;
      alpha_.topRows(n_).noalias() = kinv_.topLeftCorner(n_, n_) * y_.topRows(n_);
    }
  }
  return LearnResult::SampleLearning;
}

void Sogpr::caseLearning(const Eigen::Ref<const Eigen::VectorXd>& x, bool have_e) {
  if (n_ < m_) {
    augment(n_, x, have_e);
  } else {
    const int j = replacementSlot();
    bool done = false;
    // (The sparse posterior's projection needs e = K^-1 k_s of augment().)
    if (opt_.replacement == ReplacementType::Importance && opt_.sherman_morrison && !sparse())
      done = replaceWoodbury(j, x);
    if (!done) {
      // Sliding window (eq. 6.11-6.13, then 6.10): drop element j, append the sample at j (the
      // oldest element, or the least important one for importance-based replacement).
      // The kernel vector must not see the dropped element: k_s(j) = 0.
      downdate(j);
      if (!kernel_.shared()) rawSqDist(x);  // d2_ still valid for the shared kernel
      kernelVector(x);
      ks_(j) = 0.0;
      augment(j, x, false);
    }
    ++stats_.replaced;
  }
  if (opt_.adapt_delta && n_ == m_) delta_min_ = importanceList().minCoeff();  // eq. 6.19
  if (opt_.optimize_hyper_when_full && !hyper_done_ && n_ == m_) {
    hyper_done_ = true;
    optimizeHyperparameters();
  }
}

int Sogpr::replacementSlot() const {
  int j = 0;
  if (opt_.replacement == ReplacementType::SlidingWindow) {
    long long oldest = stamp_[0];
    for (int i = 1; i < n_; ++i)
      if (stamp_[i] < oldest) oldest = stamp_[i], j = i;
  } else {
    importanceList().minCoeff(&j);  // least important element
  }
  return j;
}

void Sogpr::store(int j, const Eigen::Ref<const Eigen::VectorXd>& x) {
  x_.col(j) = x;
  kernel_.scale(x, xs_.col(j));
  y_.row(j) = y_buf_.transpose();
  stamp_[j] = clock_++;
}

// Augmented update at slot j (eq. 6.9, 6.10). Slot j is empty: j == n_ (growing) or a slot
// cleared by downdate(). ks_ holds k_s with ks_(j) = 0; e_ = K^-1 k_s when have_e.
void Sogpr::augment(int j, const Eigen::Ref<const Eigen::VectorXd>& x, bool have_e) {
  const bool grow = j == n_;
  const int n = n_;  // extent of K^-1 that holds the other elements (slot j is empty)
  const double kss = kernel_.diagonal();
  if (n == 0) {
    store(0, x);
    k_(0, 0) = kss;
    kinv_(0, 0) = 1.0 / kss;
    alpha_.row(0) = y_.row(0) / kss;
    n_ = 1;
    nn_dist_(0) = kInf;
    nn_idx_[0] = -1;
    ++stats_.augmented;
    return;
  }
  if (grow) {
    if (!have_e) kernelVector(x);
  }
  auto ks = ks_.head(n);
  auto e = e_.head(n);
  if (!have_e || !grow)
    e.noalias() = kinv_.topLeftCorner(n, n).selfadjointView<Eigen::Lower>() * ks;
  if (sparse()) sparseProject(j, n);
  // g = (k_ss - k_s^T e)^-1: the inverse predictive variance (with noise) at x_s, >= sigma_n^2.
  const double var = kss - ks.dot(e);
  const int next = grow ? n + 1 : n;
  // Eq. 6.9: new row and column of K.
  k_.col(j).head(n) = ks;
  k_.row(j).head(n) = ks.transpose();
  k_(j, j) = kss;
  store(j, x);
  if (grow) n_ = next;
  updateNeighbours(j, !grow);
  if (grow) ++stats_.augmented;
  if (!(var > 0.5 * kernel_.noiseVariance())) {
    // The incremental inverse has lost too much accuracy to trust the pivot.
    refactorize();
    return;
  }
  const double g = 1.0 / var;
  // Eq. 6.10: [K^-1 + g e e^T, -g e; -g e^T, g].
  kinv_.topLeftCorner(n, n).noalias() += (g * e) * e.transpose();
  kinv_.col(j).head(n) = -g * e;
  kinv_.row(j).head(n) = -g * e.transpose();
  kinv_(j, j) = g;
  // alpha: c = g (y_s - Y^T e), top part alpha - e c, new row c (e(j) = 0 when j < n).
  y_buf_.noalias() -= y_.topRows(n).transpose() * e;  // row j does not count: e(j) = 0
  y_buf_ *= g;
  alpha_.topRows(n).noalias() -= e * y_buf_.transpose();
  alpha_.row(j) = y_buf_.transpose();
  afterInverseUpdate(j);
}

// Remove element j from K^-1 in place (eq. 6.12, 6.13): K_r^-1 = K_r-1 - f f^T / e. Row and
// column j of K^-1 become zero, so slot j can be refilled by augment().
void Sogpr::downdate(int j) {
  const int n = n_;
  f_buf_.head(n) = kinv_.col(j).head(n);
  const double e = f_buf_(j);
  const auto f = f_buf_.head(n);
  kinv_.topLeftCorner(n, n).noalias() -= (f / e) * f.transpose();
  kinv_.col(j).head(n).setZero();
  kinv_.row(j).head(n).setZero();
  if (sparse()) sparseDrop(j);
  // alpha_r = alpha - f alpha_j / e (row j then vanishes).
  tmp_.head(a_) = alpha_.row(j).transpose() / e;
  alpha_.topRows(n).noalias() -= f * tmp_.head(a_).transpose();
  alpha_.row(j).setZero();
}

// Importance-based replacement (eq. 6.14-6.16): column and row j of K change by r = k_s - K(:,j)
// (r_j = 0, both diagonals are sigma_f^2 + sigma_n^2). The two Sherman-Morrison steps of eq.
// 6.15/6.16 are applied together as one symmetric rank-2 Woodbury update, which stays defined
// even when the intermediate one-sided matrix of eq. 6.16 is singular. Returns false (caller
// falls back to downdate + augment) if the 2x2 capacitance is too ill-conditioned.
bool Sogpr::replaceWoodbury(int j, const Eigen::Ref<const Eigen::VectorXd>& x) {
  const int n = n_;
  if (!kernel_.shared()) rawSqDist(x);
  kernelVector(x);
  ks_(j) = kernel_.diagonal();
  auto r = tmp_.head(n);
  r = ks_.head(n) - k_.col(j).head(n);
  r(j) = 0.0;
  auto pq = p_buf_.topRows(n);  // [K^-1 r, K^-1 e_j]
  pq.col(0).noalias() = kinv_.topLeftCorner(n, n).selfadjointView<Eigen::Lower>() * r;
  pq.col(1) = kinv_.col(j).head(n);
  const double rp = r.dot(pq.col(0)), rq = r.dot(pq.col(1)), qj = pq(j, 1);
  const double det = rp * qj - (1.0 + rq) * (1.0 + rq);
  const double scale = std::abs(rp * qj) + (1.0 + rq) * (1.0 + rq);
  if (!std::isfinite(det) || std::abs(det) <= 1e-10 * scale) return false;
  Eigen::Matrix2d sinv;  // (C^-1 + U^T K^-1 U)^-1 with U = [r, e_j], C = [0 1; 1 0]
  sinv << qj, -(1.0 + rq), -(1.0 + rq), rp;
  sinv /= det;
  auto w = q_buf_.topRows(n);
  w.noalias() = pq * sinv;
  // alpha_new = K_new^-1 Y_new = alpha + q dy^T - P S^-1 P^T Y_new.
  y_buf_ -= y_.row(j).transpose();  // dy (y_buf_ held y_s - prior)
  alpha_.topRows(n).noalias() += pq.col(1) * y_buf_.transpose();
  y_buf_ += y_.row(j).transpose();
  kinv_.topLeftCorner(n, n).noalias() -= w * pq.transpose();
  // Eq. 6.14: replace row and column j of K; eq. 6.17, 6.18: X(j) = x_s, y(j) = y_s.
  k_.col(j).head(n) = ks_.head(n);
  k_.row(j).head(n) = ks_.head(n).transpose();
  store(j, x);
  pty_buf_.noalias() = pq.transpose() * y_.topRows(n);
  alpha_.topRows(n).noalias() -= w * pty_buf_;
  updateNeighbours(j, true);
  afterInverseUpdate(j);
  return true;
}

// Keep the distance-based importance list current after element j was (re)written.
void Sogpr::updateNeighbours(int j, bool replaced_j) {
  // d2_ holds the distances of the new sample to the elements (stale at j).
  double best = kInf;
  int best_i = -1;
  for (int i = 0; i < n_; ++i) {
    if (i == j) continue;
    const double d = d2_(i);
    if (d < best) best = d, best_i = i;
    if (replaced_j && nn_idx_[i] == j) {
      // i lost its nearest neighbour: search again (rare, O(n D)).
      // The same distance kernel as d2_ (and the loader), so that ties break alike.
      Eigen::VectorXd dist(n_);
      squaredDistances(x_.leftCols(n_), x_.col(i), dist);
      double bi = kInf;
      int ii = -1;
      for (int k = 0; k < n_; ++k) {
        if (k == i) continue;
        const double dk = dist(k);
        if (dk < bi) bi = dk, ii = k;
      }
      nn_dist_(i) = bi;
      nn_idx_[i] = ii;
    } else if (d < nn_dist_(i)) {
      nn_dist_(i) = d;
      nn_idx_[i] = j;
    }
  }
  nn_dist_(j) = best;
  nn_idx_[j] = best_i;
}

Eigen::VectorXd Sogpr::importanceList() const {
  if (opt_.importance == ImportanceType::Distance) return nn_dist_.head(n_).cwiseSqrt();
  return (kinv_.diagonal().head(n_).array().inverse() - kernel_.noiseVariance()).matrix();
}

double Sogpr::columnResidual(int p) const {
  Eigen::VectorXd& t = res_buf_;
  t.head(n_).noalias() = k_.topLeftCorner(n_, n_) * kinv_.col(p).head(n_);
  t(p) -= 1.0;
  return t.head(n_).norm();
}

// Drift control after an update of row and column j of K^-1. Every update tests column j of
// K K^-1 - I (one O(n^2) product): an ill-conditioned update (e.g. removing one of several
// identical inputs) shows there at once. Every check_interval updates a rotating column is
// tested as well and alpha = K^-1 Y is recomputed. A residual above the tolerance (or above 10x
// the residual of a fresh factorization) rebuilds K^-1 by Cholesky.
void Sogpr::afterInverseUpdate(int j) {
  ++since_refactor_;
  if (opt_.refactor_interval > 0 && since_refactor_ >= opt_.refactor_interval) {
    refactorize();
    return;
  }
  if (opt_.check_interval <= 0) return;
  const double limit = std::max(residualLimit(), 10.0 * baseline_residual_);
  double r = columnResidual(j);
  ++stats_.residual_checks;
  if (r <= limit && ++since_check_ >= opt_.check_interval) {
    since_check_ = 0;
    ++stats_.residual_checks;
    r = std::max(r, columnResidual(static_cast<int>(check_column_++ % n_)));
    if (r <= limit) alpha_.topRows(n_).noalias() = kinv_.topLeftCorner(n_, n_) * y_.topRows(n_);
  }
  stats_.last_residual = r;
  if (!(r <= limit)) refactorize();
}

// With R = K K^-1 - I the error of the maintained inverse is dK^-1 = K^-1 R, so |R| bounds its
// relative error |dK^-1| / |K^-1|; columnResidual() returns |R e_p| (2-norm).
double Sogpr::residualLimit() const {
  return opt_.residual_tolerance;
}

void Sogpr::refactorize() {
  ++stats_.refactorizations;
  since_refactor_ = since_check_ = since_alpha_ = 0;
  if (n_ == 0) return;
  const Eigen::MatrixXd k = kernel_.matrix(xs_.leftCols(n_));
  k_.topLeftCorner(n_, n_) = k;
  Eigen::LLT<Eigen::MatrixXd> llt(k);
  double jitter = 1e-12 * kernel_.diagonal();
  while (llt.info() != Eigen::Success && jitter < kernel_.diagonal()) {
    ++stats_.jitter_factorizations;
    llt.compute(k + jitter * Eigen::MatrixXd::Identity(n_, n_));
    jitter *= 10.0;
  }
  if (llt.info() != Eigen::Success) throw std::runtime_error("Sogpr: kernel matrix singular");
  Eigen::MatrixXd inv = llt.solve(Eigen::MatrixXd::Identity(n_, n_));
  kinv_.topLeftCorner(n_, n_) = 0.5 * (inv + inv.transpose());
  alpha_.topRows(n_).noalias() = kinv_.topLeftCorner(n_, n_) * y_.topRows(n_);
  baseline_residual_ = columnResidual(static_cast<int>(check_column_ % n_));
  stats_.last_residual = baseline_residual_;
}

double Sogpr::inverseResidual() const {
  if (n_ == 0) return 0;
  Eigen::MatrixXd r = k_.topLeftCorner(n_, n_) * kinv_.topLeftCorner(n_, n_);
  r.diagonal().array() -= 1.0;
  return r.cwiseAbs().maxCoeff();
}

void Sogpr::setHyperparameters(const GpHyperparameters& hyper) {
  RbfKernel k(hyper, d_);
  if (k.noiseVariance() <= 0) throw std::invalid_argument("Sogpr: sigma_n must be > 0");
  kernel_ = k;
  for (int i = 0; i < m_; ++i) kernel_.scale(x_.col(i), xs_.col(i));
  refactorize();
  sparseReset();
}

HyperOptResult Sogpr::optimizeHyperparameters() {
  if (n_ < 2) throw std::runtime_error("Sogpr::optimizeHyperparameters: need >= 2 elements");
  const auto t0 = std::chrono::steady_clock::now();
  const MarginalLikelihood ml(x_.leftCols(n_), y_.topRows(n_));
  HyperOptResult r = ml.maximize(kernel_.hyper(), opt_.hyper_opt);
  setHyperparameters(r.hyper);
  ++stats_.hyper_optimizations;
  stats_.hyper_us +=
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

// Sparse posterior: element j leaves. The sums over the samples restricted to the other
// elements are exactly the old ones without row and column j.
void Sogpr::sparseDrop(int j) {
  sp_p_.col(j).head(n_).setZero();
  sp_p_.row(j).head(n_).setZero();
  sp_b_.row(j).setZero();
  sp_s_(j) = 0.0;
}

// Sparse posterior: a new element at the empty slot j, with e_ = K^-1 k_s over the n others
// (e(j) = 0). The samples before it never saw its kernel function; projected onto the others,
// k(x_j, x_n) ~ e^T k_n, so its row of P is e^T P, its diagonal e^T P e, its row of B e^T B.
void Sogpr::sparseProject(int j, int n) {
  const auto e = e_.head(n);
  auto t = sp_g_.head(n);
  t.noalias() = sp_p_.topLeftCorner(n, n) * e;  // P is kept whole and symmetric
  const double pjj = e.dot(t);
  sp_p_.col(j).head(n) = t;
  sp_p_.row(j).head(n) = t.transpose();
  sp_p_(j, j) = pjj;
  sp_r_.noalias() = sp_b_.topRows(n).transpose() * e;
  sp_b_.row(j) = sp_r_.transpose();
  sp_s_(j) = e.dot(sp_s_.head(n));
}

// Sparse posterior: the sample (sp_y_, centred) joins the sums with its kernel vector to the
// current elements. Between refactorizations W follows by Sherman-Morrison,
//   W' = W + g (y - W^T k)^T / (1 + k^T g),  g = (sigma_n^2 K + P)^-1 k,
// and the Cholesky factor by a rank-one update.
void Sogpr::sparseObserve(const Eigen::Ref<const Eigen::VectorXd>& x, bool refactor) {
  const int n = n_;
  if (kernel_.shared()) rawSqDist(x);
  kernelVector(x);
  const auto k = ks_.head(n);
  const bool incremental =
      !refactor && sp_llt_.rows() == n && ++sp_since_refactor_ < opt_.sparse_refresh_interval;
  if (incremental) {
    auto g = sp_g_.head(n);
    g = k;
    sp_llt_.solveInPlace(g);
    const double c = 1.0 + k.dot(g);
    sp_r_ = sp_y_;
    sp_r_.noalias() -= sp_w_.topRows(n).transpose() * k;
    sp_w_.topRows(n).noalias() += (g / c) * sp_r_.transpose();
    sp_llt_.rankUpdate(k, 1.0);
  } else if (opt_.sparse_memory > 0 && sp_since_decay_ > 0) {
    // Exponential forgetting with a memory of sparse_memory samples, applied to the sums at
    // each refactorization (so in chunks of at most sparse_refresh_interval samples).
    const double f = std::exp(-sp_since_decay_ / opt_.sparse_memory);
    sp_p_.topLeftCorner(n, n) *= f;
    sp_b_.topRows(n) *= f;
    sp_s_.head(n) *= f;
    sp_since_decay_ = 0;
  }
  sp_p_.topLeftCorner(n, n).noalias() += k * k.transpose();
  sp_b_.topRows(n).noalias() += k * sp_y_.transpose();
  sp_s_.head(n) += k;
  ++sp_since_decay_;
  if (!incremental) sparseRefactor();
}

// Sparse posterior: Cholesky of sigma_n^2 K + P and W from it (O(n^3 / 3 + n^2 A)).
void Sogpr::sparseRefactor() {
  sp_since_refactor_ = 0;
  ++stats_.sparse_factorizations;
  const int n = n_;
  Eigen::MatrixXd s = kernel_.noiseVariance() * k_.topLeftCorner(n, n);
  s += sp_p_.topLeftCorner(n, n);
  sp_llt_.compute(s);
  const double scale = s.diagonal().cwiseAbs().maxCoeff();
  double jitter = 1e-12 * scale;
  while (sp_llt_.info() != Eigen::Success && jitter < scale) {
    ++stats_.jitter_factorizations;
    sp_llt_.compute(s + jitter * Eigen::MatrixXd::Identity(n, n));
    jitter *= 10.0;
  }
  if (sp_llt_.info() != Eigen::Success)
    throw std::runtime_error("Sogpr: sparse posterior matrix singular");
  sp_w_.topRows(n) = sp_llt_.solve(sp_b_.topRows(n));
}

// Sparse posterior after new hyperparameters: the kernel functions changed, so the sums over
// past samples cannot be carried over; they restart from the elements themselves (each with its
// stored target), which makes the posterior that of the elements alone.
void Sogpr::sparseReset() {
  if (!sparse() || n_ == 0) return;
  const int n = n_;
  Eigen::MatrixXd k0 = k_.topLeftCorner(n, n);
  k0.diagonal().array() -= kernel_.noiseVariance();
  sp_p_.topLeftCorner(n, n).noalias() = k0 * k0;
  sp_b_.topRows(n).noalias() = k0 * y_.topRows(n);
  sp_s_.head(n) = k0.rowwise().sum();
  sparseRefactor();
}

}  // namespace ebba::adaptation
