// Save and load of Sogpr (declared in sogpr.h): a versioned little-endian binary file.
//   "EBBASGPR" | uint32 version | dimensions | options | hyperparameters | prior mean |
//   stamps | X (D x n) | Y (n x A) | statistics | "ENDSGPR" + NUL
// Only the kernel elements are stored; K and K^-1 are rebuilt by Cholesky on load, so a loaded
// model is exact to working precision.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>

#include "adaptation/sogpr.h"
#include "core/input_error.h"

namespace ebba::adaptation {

namespace {

constexpr char kMagic[8] = {'E', 'B', 'B', 'A', 'S', 'G', 'P', 'R'};
constexpr char kEnd[8] = {'E', 'N', 'D', 'S', 'G', 'P', 'R', '\0'};
constexpr std::uint32_t kVersion = 1;

class Writer {
 public:
  explicit Writer(std::ofstream& out) : out_(out) {}
  template <typename T>
  void put(T v) {
    out_.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void putArray(const double* p, std::size_t n) {
    out_.write(reinterpret_cast<const char*>(p), static_cast<std::streamsize>(n * sizeof(double)));
  }

 private:
  std::ofstream& out_;
};

class Reader {
 public:
  Reader(std::ifstream& in, const std::string& path) : in_(in), path_(path) {}
  template <typename T>
  T get() {
    T v{};
    in_.read(reinterpret_cast<char*>(&v), sizeof(T));
    if (!in_) truncated();
    return v;
  }
  void getArray(double* p, std::size_t n) {
    in_.read(reinterpret_cast<char*>(p), static_cast<std::streamsize>(n * sizeof(double)));
    if (!in_) truncated();
  }
  int getInt(int lo, int hi, const char* what) {
    const std::int32_t v = get<std::int32_t>();
    if (v < lo || v > hi)
      throw InputError(path_, 0, std::string("corrupt SOGPR file: bad ") + what);
    return v;
  }
  [[noreturn]] void truncated() const {
    throw InputError(path_, 0, "truncated SOGPR file (ends before the model is complete)");
  }

 private:
  std::ifstream& in_;
  const std::string& path_;
};

}  // namespace

void Sogpr::save(const std::string& path) const {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path, 0, "cannot open for writing");
  Writer w(out);
  out.write(kMagic, sizeof(kMagic));
  w.put<std::uint32_t>(kVersion);
  w.put<std::int32_t>(d_);
  w.put<std::int32_t>(a_);
  w.put<std::int32_t>(m_);
  w.put<std::int32_t>(n_);
  w.put<double>(opt_.delta_min);
  w.put<double>(opt_.alpha_mem);
  w.put<std::int32_t>(static_cast<std::int32_t>(opt_.replacement));
  w.put<std::int32_t>(static_cast<std::int32_t>(opt_.importance));
  w.put<std::int32_t>(opt_.adapt_delta);
  w.put<std::int32_t>(opt_.optimize_hyper_when_full);
  w.put<std::int32_t>(opt_.sherman_morrison);
  w.put<std::int32_t>(opt_.check_interval);
  w.put<std::int32_t>(opt_.refactor_interval);
  w.put<double>(opt_.residual_tolerance);
  w.put<std::int32_t>(opt_.alpha_refresh_interval);
  const HyperOptOptions& h = opt_.hyper_opt;
  w.put<std::int32_t>(h.max_iterations);
  for (double v : {h.initial_step, h.tolerance, h.min_noise_std, h.max_noise_std, h.min_lengthscale,
                   h.max_lengthscale, h.min_signal_std, h.max_signal_std})
    w.put<double>(v);
  w.put<double>(delta_min_);
  w.put<std::int32_t>(hyper_done_);
  w.put<std::int64_t>(clock_);
  const GpHyperparameters& hp = kernel_.hyper();
  w.put<double>(hp.signal_std);
  w.put<double>(hp.noise_std);
  w.put<std::int32_t>(static_cast<std::int32_t>(hp.lengthscales.size()));
  w.putArray(hp.lengthscales.data(), hp.lengthscales.size());
  w.putArray(prior_mean_.data(), a_);
  for (int i = 0; i < n_; ++i) w.put<std::int64_t>(stamp_[i]);
  const Eigen::MatrixXd x = x_.leftCols(n_);
  const Eigen::MatrixXd y = y_.topRows(n_);
  w.putArray(x.data(), x.size());
  w.putArray(y.data(), y.size());
  for (long long v : {stats_.samples, stats_.sample_learning, stats_.augmented, stats_.replaced,
                      stats_.refactorizations, stats_.residual_checks, stats_.jitter_factorizations,
                      stats_.hyper_optimizations})
    w.put<std::int64_t>(v);
  out.write(kEnd, sizeof(kEnd));
  out.flush();
  if (!out) throw InputError(path, 0, "write failed");
}

Sogpr Sogpr::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open SOGPR model file");
  Reader r(in, path);
  char magic[8];
  in.read(magic, sizeof(magic));
  if (!in) r.truncated();
  if (std::memcmp(magic, kMagic, sizeof(magic)) != 0)
    throw InputError(path, 0, "not a SOGPR model file (bad magic)");
  const std::uint32_t version = r.get<std::uint32_t>();
  if (version != kVersion)
    throw InputError(path, 0,
                     "SOGPR model file version " + std::to_string(version) +
                         " is not supported (this build reads version " + std::to_string(kVersion) +
                         ")");
  const int d = r.getInt(1, 1 << 20, "input dimension");
  const int a = r.getInt(1, 1 << 20, "output dimension");
  const int m = r.getInt(1, 1 << 20, "budget");
  const int n = r.getInt(0, m, "size");
  SogprOptions o;
  o.budget = m;
  o.delta_min = r.get<double>();
  o.alpha_mem = r.get<double>();
  o.replacement = static_cast<ReplacementType>(r.getInt(0, 1, "replacement type"));
  o.importance = static_cast<ImportanceType>(r.getInt(0, 1, "importance type"));
  o.adapt_delta = r.getInt(0, 1, "flag") != 0;
  o.optimize_hyper_when_full = r.getInt(0, 1, "flag") != 0;
  o.sherman_morrison = r.getInt(0, 1, "flag") != 0;
  o.check_interval = r.get<std::int32_t>();
  o.refactor_interval = r.get<std::int32_t>();
  o.residual_tolerance = r.get<double>();
  o.alpha_refresh_interval = r.get<std::int32_t>();
  HyperOptOptions& h = o.hyper_opt;
  h.max_iterations = r.get<std::int32_t>();
  for (double* v : {&h.initial_step, &h.tolerance, &h.min_noise_std, &h.max_noise_std,
                    &h.min_lengthscale, &h.max_lengthscale, &h.min_signal_std, &h.max_signal_std})
    *v = r.get<double>();
  const double delta_now = r.get<double>();
  const bool hyper_done = r.getInt(0, 1, "flag") != 0;
  const std::int64_t clock = r.get<std::int64_t>();
  GpHyperparameters hp;
  hp.signal_std = r.get<double>();
  hp.noise_std = r.get<double>();
  const int nl = r.getInt(1, d, "lengthscale count");
  if (nl != 1 && nl != d) throw InputError(path, 0, "corrupt SOGPR file: bad lengthscale count");
  hp.lengthscales.resize(nl);
  r.getArray(hp.lengthscales.data(), nl);
  Eigen::VectorXd prior(a);
  r.getArray(prior.data(), a);
  std::vector<long long> stamps(n);
  for (int i = 0; i < n; ++i) stamps[i] = r.get<std::int64_t>();
  Eigen::MatrixXd x(d, n), y(n, a);
  r.getArray(x.data(), x.size());
  r.getArray(y.data(), y.size());
  SogprStats st;
  for (long long* v :
       {&st.samples, &st.sample_learning, &st.augmented, &st.replaced, &st.refactorizations,
        &st.residual_checks, &st.jitter_factorizations, &st.hyper_optimizations})
    *v = r.get<std::int64_t>();
  char end[8];
  in.read(end, sizeof(end));
  if (!in) r.truncated();
  if (std::memcmp(end, kEnd, sizeof(end)) != 0)
    throw InputError(path, 0, "corrupt SOGPR file: bad end marker");

  Sogpr s = [&] {
    try {
      return Sogpr(d, a, o, hp);
    } catch (const std::invalid_argument& e) {
      throw InputError(path, 0, std::string("invalid SOGPR model: ") + e.what());
    }
  }();
  s.prior_mean_ = prior;
  s.n_ = n;
  s.delta_min_ = delta_now;
  s.hyper_done_ = hyper_done;
  s.clock_ = clock;
  for (int i = 0; i < n; ++i) {
    s.stamp_[i] = stamps[i];
    s.x_.col(i) = x.col(i);
    s.kernel_.scale(x.col(i), s.xs_.col(i));
  }
  s.y_.topRows(n) = y;
  for (int i = 0; i < n; ++i) {  // rebuild the distance-based importance list
    double best = std::numeric_limits<double>::infinity();
    int bi = -1;
    for (int k = 0; k < n; ++k) {
      if (k == i) continue;
      const double dk = (x.col(k) - x.col(i)).squaredNorm();
      if (dk < best) best = dk, bi = k;
    }
    s.nn_dist_(i) = best;
    s.nn_idx_[i] = bi;
  }
  s.refactorize();
  st.last_residual = s.stats_.last_residual;
  s.stats_ = st;
  return s;
}

}  // namespace ebba::adaptation
