#include "adaptation/cmaes.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace ebba::adaptation {

Cmaes::Cmaes(int dim, const CmaesOptions& o, const Box& box, const OptimizerBudget& budget)
    : AskTellOptimizer(dim, box, budget), rng_(o.seed) {
  const double n = dim;
  lambda_ = o.population > 0 ? o.population : 4 + static_cast<int>(std::floor(3 * std::log(n)));
  lambda_ = std::max(lambda_, 2);
  mu_ = lambda_ / 2;
  w_.resize(mu_);
  for (int i = 0; i < mu_; ++i) w_(i) = std::log((lambda_ + 1) / 2.0) - std::log(i + 1.0);
  w_ /= w_.sum();
  mueff_ = 1.0 / w_.squaredNorm();
  cs_ = (mueff_ + 2) / (n + mueff_ + 5);
  ds_ = 1 + 2 * std::max(0.0, std::sqrt((mueff_ - 1) / (n + 1)) - 1) + cs_;
  cc_ = (4 + mueff_ / n) / (n + 4 + 2 * mueff_ / n);
  c1_ = 2 / ((n + 1.3) * (n + 1.3) + mueff_);
  cmu_ = std::min(1 - c1_, 2 * (mueff_ - 2 + 1 / mueff_) / ((n + 2) * (n + 2) + mueff_));
  chin_ = std::sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n * n));
  tol_fun_ = o.tol_fun;
  tol_x_ = o.tol_x;
  if (o.x0.size() > 0) {
    if (o.x0.size() != dim) throw std::invalid_argument("Cmaes: x0 has the wrong dimension");
    m_ = box.clip(o.x0);
  } else {
    m_ =
        box.bounded() ? Eigen::VectorXd(0.5 * (box.lower + box.upper)) : Eigen::VectorXd::Zero(dim);
  }
  sigma_ = o.sigma0 > 0 ? o.sigma0 : (box.bounded() ? 0.3 * (box.upper - box.lower).mean() : 1.0);
  ps_.setZero(dim);
  pc_.setZero(dim);
  c_.setIdentity(dim, dim);
  b_.setIdentity(dim, dim);
  d_.setOnes(dim);
  x_.assign(lambda_, Eigen::VectorXd(dim));
  y_.assign(lambda_, Eigen::VectorXd(dim));
}

const std::vector<Eigen::VectorXd>& Cmaes::ask() {
  Eigen::VectorXd z(dim_);
  for (int k = 0; k < lambda_; ++k) {
    // x = m + sigma B D z; outside the box: resample a few times, then clip (the clipped point
    // is what the update sees, so the distribution learns the box).
    for (int attempt = 0; attempt < 10; ++attempt) {
      for (int i = 0; i < dim_; ++i) z(i) = rng_.normal();
      y_[k].noalias() = b_ * d_.cwiseProduct(z);
      x_[k] = m_ + sigma_ * y_[k];
      if (box_.contains(x_[k])) break;
    }
    if (!box_.contains(x_[k])) {
      x_[k] = box_.clip(x_[k]);
      y_[k] = (x_[k] - m_) / sigma_;
    }
  }
  asked_ = true;
  return x_;
}

void Cmaes::tell(const std::vector<double>& costs) {
  if (!asked_) throw std::logic_error("Cmaes::tell without ask");
  if (costs.size() != static_cast<size_t>(lambda_))
    throw std::invalid_argument("Cmaes::tell: one cost per candidate needed");
  asked_ = false;
  record(x_, costs);
  ++gen_;
  std::vector<int> idx(lambda_);
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return costs[a] < costs[b]; });

  Eigen::VectorXd yw = Eigen::VectorXd::Zero(dim_);
  for (int i = 0; i < mu_; ++i) yw += w_(i) * y_[idx[i]];
  m_ += sigma_ * yw;
  // C^-1/2 y_w = B D^-1 B^T y_w.
  const Eigen::VectorXd cinv_yw = b_ * (b_.transpose() * yw).cwiseQuotient(d_);
  ps_ = (1 - cs_) * ps_ + std::sqrt(cs_ * (2 - cs_) * mueff_) * cinv_yw;
  const double psn = ps_.norm();
  const double hs_lim = (1.4 + 2.0 / (dim_ + 1)) * chin_;
  const bool hsig =
      psn / std::sqrt(1 - std::pow(1 - cs_, 2.0 * static_cast<double>(gen_))) < hs_lim;
  pc_ = (1 - cc_) * pc_ + (hsig ? std::sqrt(cc_ * (2 - cc_) * mueff_) : 0.0) * yw;
  const double c1a = c1_ * (1 - (hsig ? 0.0 : cc_ * (2 - cc_)));
  c_ *= 1 - c1a - cmu_;
  c_.noalias() += c1_ * pc_ * pc_.transpose();
  for (int i = 0; i < mu_; ++i)
    c_.noalias() += (cmu_ * w_(i)) * y_[idx[i]] * y_[idx[i]].transpose();
  sigma_ *= std::exp(std::min(1.0, (cs_ / ds_) * (psn / chin_ - 1)));
  decompose();

  // Termination (Hansen's tolfun, tolx, condition number).
  best_history_.push_back(costs[idx[0]]);
  const size_t hist = 10 + static_cast<size_t>(std::ceil(30.0 * dim_ / lambda_));
  if (best_history_.size() >= hist) {
    const auto first = best_history_.end() - static_cast<long>(hist);
    const auto [lo, hi] = std::minmax_element(first, best_history_.end());
    const double gen_span = costs[idx[lambda_ - 1]] - costs[idx[0]];
    if (*hi - *lo < tol_fun_ && gen_span < tol_fun_) stop(StopReason::TolFun);
  }
  const double sx =
      sigma_ * std::max(c_.diagonal().cwiseSqrt().maxCoeff(), pc_.cwiseAbs().maxCoeff());
  if (sx < tol_x_) stop(StopReason::TolX);
  if (d_.maxCoeff() > 1e7 * d_.minCoeff() || !std::isfinite(sigma_)) stop(StopReason::Numerical);
}

void Cmaes::decompose() {
  c_ = 0.5 * (c_ + c_.transpose()).eval();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(c_);
  b_ = es.eigenvectors();
  d_ = es.eigenvalues().cwiseMax(1e-300).cwiseSqrt();
}

}  // namespace ebba::adaptation
