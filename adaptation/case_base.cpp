#include "adaptation/case_base.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "core/input_error.h"

namespace ebba::adaptation {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double clamp01(double v) {
  return std::min(1.0, std::max(0.0, v));
}

// The element-wise squared error of limit-normalized values, weighted, over the features with a
// target (eqs. 5.4, 5.6). `an` is the normalized target (NaN: not part of the query), `scale`
// and `offset` normalize p. A feature without any measured value counts as the worst error (1).
double weightedError(const Performance& an, const Performance& w, const Performance& p,
                     const Performance& offset, const Performance& scale) {
  double sum = 0.0;
  for (int i = 0; i < kPerformanceSize; ++i) {
    if (std::isnan(an[i]) || w[i] == 0.0) continue;
    double err = 1.0;
    if (!std::isnan(p[i])) {
      const double d = an[i] - clamp01((p[i] - offset[i]) * scale[i]);
      err = d * d;
    }
    sum += w[i] * err;
  }
  return sum;
}

void checkWeights(const double* w, int n, const char* what) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(w[i]) || w[i] < 0.0) {
      throw InputError(std::string("case base: ") + what + " weight " + std::to_string(i) +
                       " must be finite and >= 0, not " + std::to_string(w[i]));
    }
  }
}

// The normalized target values and the sum of the weights that take part (eq. 5.6).
double normalizedTargets(const LibraryConfig& c, const CaseQuery& q, Performance* an) {
  double sum_w = 0.0;
  for (int i = 0; i < kPerformanceSize; ++i) {
    if (std::isnan(q.a[i])) {
      (*an)[i] = kNaN;
      continue;
    }
    if (!std::isfinite(q.a[i])) {
      throw InputError("case base: target of " + std::string(performanceInfo()[i].name) +
                       " is not finite");
    }
    (*an)[i] = clamp01(c.normalizePerformance(i, q.a[i]));
    sum_w += q.w[i];
  }
  return sum_w;
}

Context normalizedContext(const LibraryConfig& c, const Context& z) {
  Context zn{};
  for (int f = 0; f < kContextSize; ++f) {
    if (!std::isfinite(z[f])) {
      throw InputError("case base: state context feature " + std::string(contextInfo()[f].name) +
                       " is not finite");
    }
    zn[f] = clamp01(c.normalizeContext(f, z[f]));
  }
  return zn;
}

double similarity(double weighted_error, double sum_w) {
  return sum_w > 0.0 ? 1.0 - weighted_error / sum_w : 1.0;
}

}  // namespace

double ContextEvaluation::variance(int i) const {
  if (n[i] == 0) return kNaN;
  return std::max(0.0, mean_sq[i] - mean[i] * mean[i]);  // eq. 5.1
}

Performance ContextEvaluation::variances() const {
  Performance v{};
  for (int i = 0; i < kPerformanceSize; ++i) v[i] = variance(i);
  return v;
}

std::size_t CaseBase::BehaviorHash::operator()(const control::Behavior& b) const {
  std::uint64_t h = 1469598103934665603ull;
  for (double v : b.values) {
    if (v == 0.0) v = 0.0;  // -0.0 == 0.0 must hash alike
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    h ^= bits + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  }
  return static_cast<std::size_t>(h);
}

CaseBase::CaseBase(const LibraryConfig& config, const CaseBaseOptions& options)
    : config_(config), options_(options) {
  for (int f = 0; f < kContextSize; ++f) {
    if (options_.bins[f] < 1 || options_.bins[f] > 65535) {
      throw InputError("case base: bins of " + std::string(contextInfo()[f].name) +
                       " must be 1..65535, not " + std::to_string(options_.bins[f]));
    }
  }
  if (options_.max_counter < 0) throw InputError("case base: max_counter must be >= 0");
  if (options_.min_evaluations < 1) throw InputError("case base: min_evaluations must be >= 1");
}

CaseBase CaseBase::build(const LibraryConfig& config, const std::vector<Experience>& experiences,
                         const CaseBaseOptions& options) {
  CaseBase cb(config, options);
  // Typical knowledge bases hold about three evaluations per behavior (Table 4.1).
  cb.reserve(experiences.size() / 2 + 16, experiences.size());
  for (const auto& e : experiences) cb.retain(e);
  return cb;
}

void CaseBase::reserve(std::size_t cases, std::size_t context_evaluations) {
  cases_.reserve(cases);
  index_.reserve(cases);
  evals_.reserve(context_evaluations);
  eval_key_.reserve(context_evaluations);
  eval_case_.reserve(context_evaluations);
  eval_usable_.reserve(context_evaluations);
}

std::array<std::uint16_t, kContextSize> CaseBase::binOf(const Context& z) const {
  std::array<std::uint16_t, kContextSize> bin{};
  for (int f = 0; f < kContextSize; ++f) {
    const int n = options_.bins[f];
    const double x = std::floor(config_.normalizeContext(f, z[f]) * n);
    bin[f] = static_cast<std::uint16_t>(x < 0.0 ? 0 : (x >= n ? n - 1 : static_cast<int>(x)));
  }
  return bin;
}

double CaseBase::binCenter(int feature, int bin) const {
  const auto& l = config_.context_limits[feature];
  return l.min + (bin + 0.5) / options_.bins[feature] * (l.max - l.min);
}

Context CaseBase::binCenters(const std::array<std::uint16_t, kContextSize>& bin) const {
  Context z{};
  for (int f = 0; f < kContextSize; ++f) z[f] = binCenter(f, bin[f]);
  return z;
}

std::uint64_t CaseBase::packedKey(const std::array<std::uint16_t, kContextSize>& bin) const {
  std::uint64_t k = 0;
  for (int f = 0; f < kContextSize; ++f) k |= static_cast<std::uint64_t>(bin[f]) << (16 * f);
  return k;
}

std::int32_t CaseBase::find(const control::Behavior& b) const {
  const auto it = index_.find(b);
  return it == index_.end() ? -1 : it->second;
}

void CaseBase::add(std::int32_t eval, const Performance& p) {
  ContextEvaluation& e = evals_[eval];
  const int cap = options_.max_counter;
  for (int i = 0; i < kPerformanceSize; ++i) {
    if (!std::isfinite(p[i])) continue;
    if (e.n[i] == 0) {
      e.mean[i] = p[i];
      e.mean_sq[i] = p[i] * p[i];
      e.n[i] = 1;
      continue;
    }
    const std::int32_t k = (cap > 0 && e.n[i] >= cap) ? cap : e.n[i] + 1;
    e.mean[i] += (p[i] - e.mean[i]) / k;  // running mean over k (5.1)
    e.mean_sq[i] += (p[i] * p[i] - e.mean_sq[i]) / k;
    e.n[i] = k;
  }
  e.counter = (cap > 0 && e.counter >= cap) ? cap : e.counter + 1;
  ++e.evaluations;
  eval_usable_[eval] = usable(e) ? 1 : 0;
}

bool CaseBase::retain(const Experience& e) {
  for (double v : e.b.values) {
    if (!std::isfinite(v)) return false;
  }
  for (double v : e.z) {
    if (!std::isfinite(v)) return false;
  }
  // Figure 5.3: a case for the behavior, then a context evaluation for the binned context.
  const auto [it, is_new] = index_.try_emplace(e.b, static_cast<std::int32_t>(cases_.size()));
  if (is_new) {
    cases_.push_back(Case{e.b, -1, 0, 0});
  }
  const std::int32_t ci = it->second;
  Case& c = cases_[ci];
  const auto bin = binOf(e.z);
  const std::uint64_t key = packedKey(bin);
  std::int32_t found = -1, last = -1;
  for (std::int32_t i = c.first; i >= 0; i = evals_[i].next) {
    if (eval_key_[i] == key) {
      found = i;
      break;
    }
    last = i;
  }
  if (found < 0) {
    found = static_cast<std::int32_t>(evals_.size());
    ContextEvaluation ev;
    ev.bin = bin;
    ev.case_index = ci;
    ev.mean.fill(kNaN);
    ev.mean_sq.fill(kNaN);
    evals_.push_back(ev);
    eval_key_.push_back(key);
    eval_case_.push_back(ci);
    eval_usable_.push_back(0);
    if (last < 0) {
      c.first = found;
    } else {
      evals_[last].next = found;
    }
    ++c.contexts;
  }
  add(found, e.p);
  ++c.evaluations;
  ++experiences_;
  return true;
}

double CaseBase::contextSimilarity(const CaseQuery& q, const ContextEvaluation& e) const {
  const Context zn = normalizedContext(config_, q.z);
  double err = 0.0, sum_w = 0.0;
  for (int f = 0; f < kContextSize; ++f) {
    const double d = zn[f] - (e.bin[f] + 0.5) / options_.bins[f];
    err += q.w_z[f] * (d * d);
    sum_w += q.w_z[f];
  }
  return similarity(err, sum_w);  // eq. 5.4
}

double CaseBase::actionSimilarity(const CaseQuery& q, const Performance& p) const {
  Performance an{}, offset{}, scale{};
  const double sum_w = normalizedTargets(config_, q, &an);
  for (int i = 0; i < kPerformanceSize; ++i) {
    offset[i] = config_.performance_limits[i].min;
    scale[i] = 1.0 / (config_.performance_limits[i].max - config_.performance_limits[i].min);
  }
  return similarity(weightedError(an, q.w, p, offset, scale), sum_w);  // eq. 5.6
}

std::vector<RankedCase> CaseBase::rank(const CaseQuery& q, std::size_t limit) const {
  checkWeights(q.w.data(), kPerformanceSize, "performance prioritization");
  checkWeights(q.w_z.data(), kContextSize, "state context");
  // Eq. 5.4 is separable per feature and a context evaluation's z_e is the center of its bin,
  // so the weighted squared error of every bin is tabulated once per query.
  const Context zn = normalizedContext(config_, q.z);
  std::array<std::vector<double>, kContextSize> table;
  double sum_wz = 0.0;
  for (int f = 0; f < kContextSize; ++f) {
    const int n = options_.bins[f];
    table[f].resize(n);
    for (int b = 0; b < n; ++b) {
      const double d = zn[f] - (b + 0.5) / n;
      table[f][b] = q.w_z[f] * (d * d);
    }
    sum_wz += q.w_z[f];
  }
  // Eqs. 5.3, 5.5: the most similar usable context evaluation of every case (the first on ties).
  std::vector<double> best_sz(cases_.size(), -std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> best_eval(cases_.size(), -1);
  for (std::size_t i = 0; i < eval_key_.size(); ++i) {
    if (!eval_usable_[i]) continue;
    const std::uint64_t k = eval_key_[i];
    double err = 0.0;
    for (int f = 0; f < kContextSize; ++f) err += table[f][(k >> (16 * f)) & 0xffff];
    const double sz = similarity(err, sum_wz);
    const std::int32_t c = eval_case_[i];
    if (sz > best_sz[c]) {
      best_sz[c] = sz;
      best_eval[c] = static_cast<std::int32_t>(i);
    }
  }
  // Eq. 5.6 with the performance of ê, and eq. 5.2.
  Performance an{}, offset{}, scale{};
  const double sum_w = normalizedTargets(config_, q, &an);
  for (int i = 0; i < kPerformanceSize; ++i) {
    offset[i] = config_.performance_limits[i].min;
    scale[i] = 1.0 / (config_.performance_limits[i].max - config_.performance_limits[i].min);
  }
  std::vector<RankedCase> out;
  out.reserve(cases_.size());
  for (std::size_t c = 0; c < cases_.size(); ++c) {
    const std::int32_t e = best_eval[c];
    if (e < 0) continue;
    RankedCase r;
    r.case_index = static_cast<std::int32_t>(c);
    r.evaluation = e;
    r.s_z = best_sz[c];
    r.s_a = similarity(weightedError(an, q.w, evals_[e].mean, offset, scale), sum_w);
    r.s_c = r.s_a * (q.context_exponent == 1.0 ? r.s_z : std::pow(r.s_z, q.context_exponent));
    out.push_back(r);
  }
  const auto better = [](const RankedCase& x, const RankedCase& y) {
    return x.s_c != y.s_c ? x.s_c > y.s_c : x.case_index < y.case_index;
  };
  if (limit > 0 && limit < out.size()) {
    std::partial_sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(limit), out.end(),
                      better);
    out.resize(limit);
  } else {
    std::sort(out.begin(), out.end(), better);
  }
  return out;
}

MergedBehavior CaseBase::merge(const std::vector<RankedCase>& ranking, int K) const {
  if (K < 1)
    throw InputError("case base: K of the k-NN merge must be >= 1, not " + std::to_string(K));
  MergedBehavior m;
  m.b = config_.behavior.defaults();
  m.expected.fill(kNaN);
  m.k = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(K), ranking.size()));
  if (m.k == 0) return m;
  m.s_c = ranking.front().s_c;
  double sum = 0.0;
  for (int k = 0; k < m.k; ++k) sum += ranking[k].s_c;
  const bool equal = !(sum > 0.0);
  const auto weight = [&](int k) { return equal ? 1.0 : ranking[k].s_c; };
  if (equal) sum = m.k;
  // Eq. 5.7 for the adaptable parameters; the others keep the library's defaults (4.2). Written
  // as b(1) + sum s_c(k) (b(k) - b(1)) / sum s_c(k), which is the same mean but keeps a value
  // that all K cases share exactly (and a single case's behavior) free of rounding.
  const control::Behavior& first = cases_[ranking[0].case_index].b;
  for (int i = 0; i < control::kBehaviorSize; ++i) {
    if (!config_.adaptable[i]) continue;
    double acc = 0.0;
    for (int k = 1; k < m.k; ++k)
      acc += weight(k) * (cases_[ranking[k].case_index].b[i] - first[i]);
    m.b[i] = first[i] + acc / sum;
  }
  m.b = config_.behavior.clamp(m.b);
  for (int i = 0; i < kPerformanceSize; ++i) {
    double acc = 0.0, wsum = 0.0;
    for (int k = 0; k < m.k; ++k) {
      const double v = evals_[ranking[k].evaluation].mean[i];
      if (std::isnan(v)) continue;
      acc += weight(k) * v;
      wsum += weight(k);
    }
    if (wsum > 0.0) m.expected[i] = acc / wsum;
  }
  return m;
}

}  // namespace ebba::adaptation
