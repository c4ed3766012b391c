// PerformanceModel (performance_model.h): normalization, training and prediction; the file
// format is in performance_model_file.cpp.
#include "adaptation/performance_model.h"

#include <chrono>
#include <cmath>

#include "core/input_error.h"

namespace ebba::adaptation {

SogprOptions charlieSogprOptions() {
  SogprOptions o;
  o.budget = 200;
  o.delta_min = 0.5;
  o.alpha_mem = 0.9;
  o.replacement = ReplacementType::SlidingWindow;
  o.importance = ImportanceType::Distance;
  o.adapt_delta = false;
  return o;
}

SogprOptions performanceModelSogprOptions(SogprPosterior posterior) {
  SogprOptions o = charlieSogprOptions();
  if (posterior == SogprPosterior::Sparse) {
    o.posterior = SogprPosterior::Sparse;
    o.replacement = ReplacementType::Importance;
  }
  return o;
}

GpHyperparameters defaultModelHyper() {
  GpHyperparameters h;
  h.signal_std = 0.3;
  h.noise_std = 0.05;
  h.lengthscales = Eigen::VectorXd::Constant(1, 0.5);
  return h;
}

namespace {

std::vector<int> adaptableIndices(const LibraryConfig& c) {
  std::vector<int> idx;
  for (int i = 0; i < control::kBehaviorSize; ++i) {
    if (!c.adaptable[i]) continue;
    const auto& l = c.behavior.limits(i);
    if (!(l.max > l.min)) {
      throw InputError("performance model: adaptable parameter '" +
                       std::string(control::paramInfo()[i].name) + "' of library '" + c.robot +
                       "' has an empty range [" + std::to_string(l.min) + ", " +
                       std::to_string(l.max) + "]");
    }
    idx.push_back(i);
  }
  if (idx.empty()) {
    throw InputError("performance model: library '" + c.robot + "' has no adaptable parameter");
  }
  for (int f = 0; f < kContextSize; ++f) {
    if (!(c.context_limits[f].max > c.context_limits[f].min))
      throw InputError("performance model: empty context limits of " +
                       std::string(contextInfo()[f].name));
  }
  for (int f = 0; f < kPerformanceSize; ++f) {
    if (!(c.performance_limits[f].max > c.performance_limits[f].min))
      throw InputError("performance model: empty performance limits of " +
                       std::string(performanceInfo()[f].name));
  }
  return idx;
}

GpHyperparameters startHyper(const PerformanceModelOptions& o, int dim) {
  GpHyperparameters h = o.hyper;
  if (o.ard && h.lengthscales.size() != dim) {
    h.lengthscales = Eigen::VectorXd::Constant(dim, h.lengthscales(0));
  }
  return h;
}

}  // namespace

PerformanceModel::PerformanceModel(const LibraryConfig& config,
                                   const PerformanceModelOptions& options)
    : config_(config),
      opt_(options),
      adaptable_(adaptableIndices(config)),
      gp_(static_cast<int>(adaptable_.size()) + kContextSize, kPerformanceSize, options.sogpr,
          startHyper(options, static_cast<int>(adaptable_.size()) + kContextSize)),
      mean_buf_(kPerformanceSize),
      var_buf_(kPerformanceSize) {
  // The model calls the hyperparameter fit itself (also when the kernel never fills up).
  opt_.sogpr.optimize_hyper_when_full = false;
}

PerformanceModel::PerformanceModel(const LibraryConfig& config,
                                   const PerformanceModelOptions& options, Sogpr gp,
                                   bool hyper_done)
    : config_(config),
      opt_(options),
      adaptable_(adaptableIndices(config)),
      gp_(std::move(gp)),
      hyper_done_(hyper_done),
      mean_buf_(kPerformanceSize),
      var_buf_(kPerformanceSize) {}

double PerformanceModel::normalizeParam(int i, double v) const {
  const auto& l = config_.behavior.limits(i);
  return (v - l.min) / (l.max - l.min);
}

double PerformanceModel::denormalizeParam(int i, double u) const {
  const auto& l = config_.behavior.limits(i);
  return l.min + u * (l.max - l.min);
}

Eigen::VectorXd PerformanceModel::input(const control::Behavior& b, const Context& z) const {
  Eigen::VectorXd x(inputDim());
  const int nb = static_cast<int>(adaptable_.size());
  for (int k = 0; k < nb; ++k) x(k) = normalizeParam(adaptable_[k], b[adaptable_[k]]);
  for (int f = 0; f < kContextSize; ++f) x(nb + f) = config_.normalizeContext(f, z[f]);
  return x;
}

std::vector<std::string> PerformanceModel::inputNames() const {
  std::vector<std::string> n;
  for (int i : adaptable_) n.emplace_back(control::paramInfo()[i].name);
  for (const auto& c : contextInfo()) n.emplace_back(c.name);
  return n;
}

bool PerformanceModel::toSample(const Experience& e, Eigen::VectorXd* x, Eigen::VectorXd* y) const {
  if (!e.robot.empty() && e.robot != config_.robot) {
    throw InputError("performance model of robot '" + config_.robot + "': experience " +
                     std::to_string(e.id) + " is of robot '" + e.robot + "'");
  }
  *x = input(e.b, e.z);
  y->resize(kPerformanceSize);
  for (int f = 0; f < kPerformanceSize; ++f) (*y)(f) = config_.normalizePerformance(f, e.p[f]);
  return x->allFinite() && y->allFinite();
}

void PerformanceModel::maybeOptimizeHyper(bool end_of_training) {
  if (!opt_.optimize_hyper || hyper_done_) return;
  const bool full = gp_.size() == gp_.budget();
  if (full || (end_of_training && gp_.size() >= opt_.hyper_min_samples)) {
    gp_.optimizeHyperparameters();
    hyper_done_ = true;
  }
}

ModelTrainReport PerformanceModel::train(const std::vector<Experience>& experiences) {
  const auto t0 = std::chrono::steady_clock::now();
  ModelTrainReport r;
  std::vector<Eigen::VectorXd> xs, ys;
  xs.reserve(experiences.size());
  ys.reserve(experiences.size());
  Eigen::VectorXd x, y;
  for (const Experience& e : experiences) {
    if (toSample(e, &x, &y)) {
      xs.push_back(x);
      ys.push_back(y);
    } else {
      ++r.skipped;
    }
  }
  if (gp_.size() == 0 && gp_.stats().samples == 0 && !ys.empty()) {
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(kPerformanceSize);
    for (const auto& v : ys) mean += v;
    gp_.setPriorMean(mean / static_cast<double>(ys.size()));
  }
  for (std::size_t i = 0; i < xs.size(); ++i) {
    gp_.learn(xs[i], ys[i]);
    ++r.used;
    maybeOptimizeHyper(false);
  }
  maybeOptimizeHyper(true);
  r.hyper_optimized = hyper_done_;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

bool PerformanceModel::learn(const Experience& e) {
  Eigen::VectorXd x, y;
  if (!toSample(e, &x, &y)) return false;
  gp_.learn(x, y);
  maybeOptimizeHyper(false);
  return true;
}

void PerformanceModel::predictNormalized(const Eigen::Ref<const Eigen::VectorXd>& x,
                                         Eigen::Ref<Eigen::VectorXd> mean, double* variance) const {
  gp_.predict(x, mean, var_buf_);
  *variance = var_buf_(0);
}

void PerformanceModel::predictNormalizedBatch(const Eigen::Ref<const Eigen::MatrixXd>& xs,
                                              Eigen::Ref<Eigen::MatrixXd> means,
                                              Eigen::Ref<Eigen::VectorXd> variances) const {
  gp_.predictBatch(xs, means, variances);
}

PerformancePrediction PerformanceModel::denormalize(const Eigen::VectorXd& mean,
                                                    double variance) const {
  PerformancePrediction p;
  p.variance = variance;
  const double s = std::sqrt(std::max(0.0, variance));
  for (int f = 0; f < kPerformanceSize; ++f) {
    const auto& l = config_.performance_limits[f];
    p.mean[f] = l.min + mean(f) * (l.max - l.min);
    p.std[f] = s * (l.max - l.min);
  }
  return p;
}

PerformancePrediction PerformanceModel::predict(const control::Behavior& b,
                                                const Context& z) const {
  double var = 0;
  predictNormalized(input(b, z), mean_buf_, &var);
  return denormalize(mean_buf_, var);
}

std::vector<SlicePoint> PerformanceModel::slice(int param, int steps, const control::Behavior& base,
                                                const Context& z) const {
  if (param < 0 || param >= control::kBehaviorSize) {
    throw InputError("slice: no behavior parameter with index " + std::to_string(param));
  }
  if (!config_.adaptable[param]) {
    throw InputError("slice: '" + std::string(control::paramInfo()[param].name) +
                     "' is not adaptable in this model (no model input); adaptable: " + [&] {
                       std::string s;
                       for (int i : adaptable_)
                         s += (s.empty() ? "" : ", ") + std::string(control::paramInfo()[i].name);
                       return s;
                     }());
  }
  if (steps < 2) throw InputError("slice: --steps must be >= 2");
  const auto& l = config_.behavior.limits(param);
  std::vector<SlicePoint> out;
  out.reserve(steps);
  control::Behavior b = base;
  for (int s = 0; s < steps; ++s) {
    b[param] = l.min + (l.max - l.min) * s / (steps - 1);
    out.push_back({b[param], predict(b, z)});
  }
  return out;
}

void PerformanceModel::checkLayout(const LibraryConfig& other, const std::string& what) const {
  auto fail = [&](const std::string& why) {
    throw InputError(what + ": the performance model does not fit this library: " + why);
  };
  if (other.robot != config_.robot) {
    fail("the model is of robot '" + config_.robot + "', the library of '" + other.robot + "'");
  }
  if (other.adaptable != config_.adaptable) fail("other adaptable parameters");
  for (int i : adaptable_) {
    const auto& a = other.behavior.limits(i);
    const auto& b = config_.behavior.limits(i);
    if (a.min != b.min || a.max != b.max)
      fail("other limits of '" + std::string(control::paramInfo()[i].name) + "'");
  }
  for (int f = 0; f < kContextSize; ++f) {
    if (other.context_limits[f].min != config_.context_limits[f].min ||
        other.context_limits[f].max != config_.context_limits[f].max)
      fail("other limits of context feature '" + std::string(contextInfo()[f].name) + "'");
  }
  for (int f = 0; f < kPerformanceSize; ++f) {
    if (other.performance_limits[f].min != config_.performance_limits[f].min ||
        other.performance_limits[f].max != config_.performance_limits[f].max)
      fail("other limits of performance feature '" + std::string(performanceInfo()[f].name) + "'");
  }
}

}  // namespace ebba::adaptation
