// Save and load of Sogpr (declared in sogpr.h): a versioned little-endian binary file.
//   "EBBASGPR" | uint32 version | dimensions | options | hyperparameters | prior mean |
//   stamps | X (D x n) | Y (n x A) | [sparse posterior: P (n x n), B (n x A), s (n), int64
//   samples since the last forgetting step] |
//   statistics | "ENDSGPR" + NUL | uint64 CRC-64
// Version 3 added the posterior type (after the options) and the sparse posterior's sums;
// version 2 files (no posterior type: the thesis' targets) are still read.
// The CRC-64 (core/checksum.h) covers every byte before it. Loading checks, in this order: the
// magic and version, every size against a hard limit (kMax*), the file's length against the
// length those sizes imply (before anything is allocated), the checksum, then the values.
// K and K^-1 (and the sparse posterior's factor) are rebuilt by Cholesky on load, so a loaded
// model is exact to working precision; the sparse posterior's sums over the whole stream cannot
// be rebuilt from the elements and are stored.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "adaptation/simd_kernels.h"
#include "adaptation/sogpr.h"
#include "core/checksum.h"
#include "core/input_error.h"

namespace ebba::adaptation {

namespace {

constexpr char kMagic[8] = {'E', 'B', 'B', 'A', 'S', 'G', 'P', 'R'};
constexpr char kEnd[8] = {'E', 'N', 'D', 'S', 'G', 'P', 'R', '\0'};
constexpr std::uint32_t kVersion = 3;  // 2: CRC-64 at the end; 3: posterior type
constexpr std::uint32_t kOldestVersion = 2;
}  // namespace

// Hard limits on what a model file may declare (the constructor allocates M x M matrices).
constexpr int kMaxSogprDim = 1024;
constexpr int kMaxSogprBudget = 5000;

namespace {

class Writer {
 public:
  template <typename T>
  void put(T v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void putArray(const double* p, std::size_t n) {
    out_.append(reinterpret_cast<const char*>(p), n * sizeof(double));
  }
  void putRaw(const char* p, std::size_t n) { out_.append(p, n); }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

// Reads from a byte buffer; every read is bounds-checked ("truncated").
class Reader {
 public:
  Reader(const std::string& bytes, const std::string& path) : b_(bytes), path_(path) {}
  template <typename T>
  T get() {
    T v{};
    need(sizeof(T));
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  void getArray(double* p, std::size_t n) {
    if (n > (b_.size() - pos_) / sizeof(double)) truncated();
    std::memcpy(p, b_.data() + pos_, n * sizeof(double));
    pos_ += n * sizeof(double);
  }
  void getRaw(char* p, std::size_t n) {
    need(n);
    std::memcpy(p, b_.data() + pos_, n);
    pos_ += n;
  }
  int getInt(int lo, int hi, const char* what) {
    const std::int32_t v = get<std::int32_t>();
    if (v < lo || v > hi) {
      fail(std::string("bad ") + what + " " + std::to_string(v) + " (must be " +
           std::to_string(lo) + " to " + std::to_string(hi) + ")");
    }
    return v;
  }
  double getFinite(const char* what) {
    const double v = get<double>();
    if (!std::isfinite(v)) fail(std::string("non-finite ") + what);
    return v;
  }
  std::size_t position() const { return pos_; }
  void need(std::size_t n) const {
    if (n > b_.size() - pos_) truncated();
  }
  [[noreturn]] void truncated() const {
    throw InputError(path_, 0, "truncated SOGPR file (ends before the model is complete)");
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(path_, 0, "corrupt SOGPR file: " + why);
  }

 private:
  const std::string& b_;
  const std::string& path_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string Sogpr::toBytes() const {
  Writer w;
  w.putRaw(kMagic, sizeof(kMagic));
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
  w.put<std::int32_t>(static_cast<std::int32_t>(opt_.posterior));
  w.put<std::int32_t>(opt_.sparse_refresh_interval);
  w.put<double>(opt_.sparse_memory);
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
  if (sparse()) {
    const Eigen::MatrixXd p = sp_p_.topLeftCorner(n_, n_);
    const Eigen::MatrixXd b = sp_b_.topRows(n_);
    w.putArray(p.data(), p.size());
    w.putArray(b.data(), b.size());
    w.putArray(sp_s_.data(), n_);
    w.put<std::int64_t>(sp_since_decay_);
  }
  for (long long v : {stats_.samples, stats_.sample_learning, stats_.augmented, stats_.replaced,
                      stats_.refactorizations, stats_.residual_checks, stats_.jitter_factorizations,
                      stats_.hyper_optimizations})
    w.put<std::int64_t>(v);
  w.putRaw(kEnd, sizeof(kEnd));
  w.put<std::uint64_t>(crc64(w.bytes()));
  return std::move(w.bytes());
}

void Sogpr::save(const std::string& path) const {
  const std::string bytes = toBytes();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path, 0, "cannot open for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw InputError(path, 0, "write failed");
}

Sogpr Sogpr::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open SOGPR model file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  // The largest file the limits allow is well below this; refuse before reading it in.
  if (size < 0 || size > (std::streamoff(1) << 31)) {
    throw InputError(path, 0, "not a SOGPR model file (larger than 2 GiB)");
  }
  in.seekg(0, std::ios::beg);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), size);
  if (!in) throw InputError(path, 0, "cannot read SOGPR model file");
  return fromBytes(bytes, path);
}

Sogpr Sogpr::fromBytes(const std::string& bytes, const std::string& path) {
  Reader r(bytes, path);
  char magic[8];
  r.getRaw(magic, sizeof(magic));
  if (std::memcmp(magic, kMagic, sizeof(magic)) != 0)
    throw InputError(path, 0, "not a SOGPR model file (bad magic)");
  const std::uint32_t version = r.get<std::uint32_t>();
  if (version < kOldestVersion || version > kVersion)
    throw InputError(path, 0,
                     "SOGPR model file version " + std::to_string(version) +
                         " is not supported (this build reads versions " +
                         std::to_string(kOldestVersion) + " to " + std::to_string(kVersion) +
                         "; train the model again with `ebba model train`)");
  const int d = r.getInt(1, kMaxSogprDim, "input dimension");
  const int a = r.getInt(1, kMaxSogprDim, "output dimension");
  const int m = r.getInt(1, kMaxSogprBudget, "budget");
  const int n = r.getInt(0, m, "size");
  SogprOptions o;
  o.budget = m;
  o.delta_min = r.getFinite("delta_min");
  o.alpha_mem = r.getFinite("alpha_mem");
  o.replacement = static_cast<ReplacementType>(r.getInt(0, 1, "replacement type"));
  o.importance = static_cast<ImportanceType>(r.getInt(0, 1, "importance type"));
  o.adapt_delta = r.getInt(0, 1, "flag") != 0;
  o.optimize_hyper_when_full = r.getInt(0, 1, "flag") != 0;
  o.sherman_morrison = r.getInt(0, 1, "flag") != 0;
  o.check_interval = r.getInt(0, std::numeric_limits<int>::max(), "check interval");
  o.refactor_interval = r.getInt(0, std::numeric_limits<int>::max(), "refactor interval");
  o.residual_tolerance = r.getFinite("residual tolerance");
  o.alpha_refresh_interval = r.getInt(0, std::numeric_limits<int>::max(), "alpha interval");
  if (version >= 3) {
    o.posterior = static_cast<SogprPosterior>(r.getInt(0, 1, "posterior type"));
    o.sparse_refresh_interval =
        r.getInt(1, std::numeric_limits<int>::max(), "sparse refresh interval");
    o.sparse_memory = r.getFinite("sparse memory");
    if (o.sparse_memory < 0) r.fail("negative sparse memory");
  }
  const bool sparse = o.posterior == SogprPosterior::Sparse;
  HyperOptOptions& h = o.hyper_opt;
  h.max_iterations = r.getInt(0, 1000000, "hyperparameter iterations");
  for (double* v : {&h.initial_step, &h.tolerance, &h.min_noise_std, &h.max_noise_std,
                    &h.min_lengthscale, &h.max_lengthscale, &h.min_signal_std, &h.max_signal_std})
    *v = r.getFinite("hyperparameter option");
  const double delta_now = r.getFinite("delta");
  const bool hyper_done = r.getInt(0, 1, "flag") != 0;
  const std::int64_t clock = r.get<std::int64_t>();
  GpHyperparameters hp;
  hp.signal_std = r.getFinite("signal std");
  hp.noise_std = r.getFinite("noise std");
  const int nl = r.getInt(1, d, "lengthscale count");
  if (nl != 1 && nl != d) r.fail("bad lengthscale count");
  // Every size is known now: the file must be exactly as long as they say, checked before
  // anything of that size is allocated.
  const std::uint64_t sparse_doubles =
      sparse ? static_cast<std::uint64_t>(n) * (static_cast<std::uint64_t>(n) + a + 1) + 1 : 0;
  const std::uint64_t rest = 8ull * static_cast<std::uint64_t>(nl + a + n) +
                             8ull * static_cast<std::uint64_t>(d + a) * n + 8ull * sparse_doubles +
                             8ull * 8 + sizeof(kEnd) + sizeof(std::uint64_t);
  const std::uint64_t used = r.position();
  if (bytes.size() < used + rest) r.truncated();
  if (bytes.size() > used + rest) r.fail("trailing bytes after the model");
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof stored, sizeof stored);
  if (stored != crc64(std::string_view(bytes.data(), bytes.size() - sizeof stored))) {
    throw InputError(path, 0,
                     "corrupt SOGPR file: checksum mismatch (the file was changed or damaged "
                     "after it was written)");
  }
  hp.lengthscales.resize(nl);
  r.getArray(hp.lengthscales.data(), nl);
  Eigen::VectorXd prior(a);
  r.getArray(prior.data(), a);
  std::vector<long long> stamps(n);
  for (int i = 0; i < n; ++i) stamps[i] = r.get<std::int64_t>();
  Eigen::MatrixXd x(d, n), y(n, a);
  r.getArray(x.data(), x.size());
  r.getArray(y.data(), y.size());
  if (!hp.lengthscales.allFinite() || !prior.allFinite() || !x.allFinite() || !y.allFinite()) {
    r.fail("non-finite values in the model");
  }
  Eigen::MatrixXd sp_p, sp_b;
  Eigen::VectorXd sp_s;
  std::int64_t since_decay = 0;
  if (sparse) {
    sp_p.resize(n, n);
    sp_b.resize(n, a);
    sp_s.resize(n);
    r.getArray(sp_p.data(), sp_p.size());
    r.getArray(sp_b.data(), sp_b.size());
    r.getArray(sp_s.data(), n);
    since_decay = r.get<std::int64_t>();
    if (since_decay < 0 || since_decay > std::numeric_limits<int>::max())
      r.fail("bad sample count of the sparse posterior");
    if (!sp_p.allFinite() || !sp_b.allFinite() || !sp_s.allFinite())
      r.fail("non-finite values in the sparse posterior");
    if (!sp_p.isApprox(sp_p.transpose(), 1e-12) && n > 0)
      r.fail("the sparse posterior's P is not symmetric");
  }
  SogprStats st;
  for (long long* v :
       {&st.samples, &st.sample_learning, &st.augmented, &st.replaced, &st.refactorizations,
        &st.residual_checks, &st.jitter_factorizations, &st.hyper_optimizations})
    *v = r.get<std::int64_t>();
  char end[8];
  r.getRaw(end, sizeof(end));
  if (std::memcmp(end, kEnd, sizeof(end)) != 0) r.fail("bad end marker");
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
  // Rebuild the distance-based importance list, with the distances learning computes
  // (squaredDistances, the same kernel and rounding), so that the loaded model replaces the same
  // elements as the saved one would have.
  Eigen::VectorXd dist(n);
  for (int i = 0; i < n; ++i) {
    squaredDistances(x.leftCols(n), x.col(i), dist);
    double best = std::numeric_limits<double>::infinity();
    int bi = -1;
    for (int k = 0; k < n; ++k) {
      if (k == i) continue;
      const double dk = dist(k);
      if (dk < best) best = dk, bi = k;
    }
    s.nn_dist_(i) = best;
    s.nn_idx_[i] = bi;
  }
  s.refactorize();
  if (sparse && n > 0) {
    s.sp_p_.topLeftCorner(n, n) = sp_p;
    s.sp_b_.topRows(n) = sp_b;
    s.sp_s_.head(n) = sp_s;
    s.sp_since_decay_ = static_cast<int>(since_decay);
    try {
      s.sparseRefactor();
    } catch (const std::runtime_error&) {
      r.fail("the sparse posterior's sigma_n^2 K + P is not positive definite");
    }
    st.sparse_factorizations = s.stats_.sparse_factorizations;
  }
  st.last_residual = s.stats_.last_residual;
  s.stats_ = st;
  return s;
}

}  // namespace ebba::adaptation
