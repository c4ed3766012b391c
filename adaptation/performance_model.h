// PerformanceModel: the behavior performance model of the model-based adaptation (thesis 6.1,
// eq. 1.2): SOGPR (6.2) predicting the 10 performance features p from (adaptable b, context z).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "adaptation/experience.h"
#include "adaptation/library_config.h"
#include "adaptation/sogpr.h"

namespace ebba::adaptation {

// Table 6.1's best combination for Charlie: M = 200, delta_min = 0.5 with DD, alpha_mem = 0.9,
// sliding window, fixed threshold.
SogprOptions charlieSogprOptions();
// The performance model's SOGPR: Charlie's Table 6.1 budget and threshold with, by default, the
// sparse posterior on every experience and the importance-based replacement it needs
// (adaptation/sogpr.h); SogprPosterior::Targets gives Table 6.1's combination itself. Measured
// on the quick standard knowledge bases (README, `ebba run --model-posterior`): model-based on
// `drc` (hexapod, 5 seeds) 73.7 % median overall and no failure against 65.2 % and 1 failure.
SogprOptions performanceModelSogprOptions(SogprPosterior posterior = SogprPosterior::Sparse);
// Start hyperparameters in normalized units: sigma_f 0.3, sigma_n 0.05, l 0.5.
GpHyperparameters defaultModelHyper();

// SOGPR settings and the hyperparameter fit of 6.2.4.
struct PerformanceModelOptions {
  SogprOptions sogpr = performanceModelSogprOptions();
  // Start values in normalized units (inputs and outputs in [0, 1]).
  GpHyperparameters hyper = defaultModelHyper();
  bool ard = false;  // one lengthscale per input instead of the thesis' shared one
  // Fit the hyperparameters (eq. 6.20-6.25) once: when the kernel matrix first becomes full,
  // or at the end of train() if it never did but holds at least hyper_min_samples elements.
  bool optimize_hyper = true;
  int hyper_min_samples = 20;
};

struct PerformancePrediction {
  Performance mean{};   // physical units (eq. 6.3)
  Performance std{};    // physical units: sqrt(eq. 6.4) x the feature's limit range
  double variance = 0;  // eq. 6.4 in normalized units (one kernel: the same for every output)
};

struct ModelTrainReport {
  long long used = 0;     // experiences streamed into SOGPR
  long long skipped = 0;  // with a non-finite behavior, context or performance value
  bool hyper_optimized = false;
  double seconds = 0;
};

// One row of a slice (thesis fig. 7.3): a parameter value and the prediction there.
struct SlicePoint {
  double value = 0;
  PerformancePrediction prediction;
};

class PerformanceModel {
 public:
  // Inputs: the library's adaptable parameters (normalized by its behavior limits), then the
  // 4 context features (normalized by the context limits); outputs: the 10 performance features
  // normalized by the performance limits. Throws InputError if no parameter is adaptable or an
  // adaptable one has an empty range.
  explicit PerformanceModel(const LibraryConfig& config,
                            const PerformanceModelOptions& options = PerformanceModelOptions());

  // Streams the experiences into SOGPR in order. The first call on an empty model sets the
  // prior mean to the mean of their normalized performance. Experiences of another robot are
  // an InputError; non-finite ones are skipped.
  ModelTrainReport train(const std::vector<Experience>& experiences);
  // One online update (thesis 6.2: "learns over its life time"); false if it was skipped.
  bool learn(const Experience& e);

  PerformancePrediction predict(const control::Behavior& b, const Context& z) const;
  // The normalized model: x from input(), mean of the 10 normalized outputs, variance (eq.
  // 6.4). No allocation; not thread-safe (SOGPR's shared buffers).
  void predictNormalized(const Eigen::Ref<const Eigen::VectorXd>& x,
                         Eigen::Ref<Eigen::VectorXd> mean, double* variance) const;
  // predictNormalized() for the columns of xs at once (Sogpr::predictBatch).
  void predictNormalizedBatch(const Eigen::Ref<const Eigen::MatrixXd>& xs,
                              Eigen::Ref<Eigen::MatrixXd> means,
                              Eigen::Ref<Eigen::VectorXd> variances) const;
  Eigen::VectorXd input(const control::Behavior& b, const Context& z) const;
  // The physical prediction of a normalized one.
  PerformancePrediction denormalize(const Eigen::VectorXd& mean, double variance) const;

  // Predictions along one adaptable parameter over its limits (steps >= 2 values, both limits
  // included), the other parameters as in `base`, context z. InputError for a parameter that is
  // not adaptable (it is no model input).
  std::vector<SlicePoint> slice(int param, int steps, const control::Behavior& base,
                                const Context& z) const;

  const LibraryConfig& config() const { return config_; }
  const std::vector<int>& adaptable() const { return adaptable_; }  // parameter indices
  int inputDim() const { return static_cast<int>(adaptable_.size()) + kContextSize; }
  const Sogpr& sogpr() const { return gp_; }
  const PerformanceModelOptions& options() const { return opt_; }
  bool hyperOptimized() const { return hyper_done_; }
  // Normalized value of behavior parameter i and back (library limits).
  double normalizeParam(int i, double v) const;
  double denormalizeParam(int i, double u) const;

  // Versioned file: a text header with the feature layout (robot, input and output names) and
  // the library configuration, then SOGPR's own versioned binary format. Throws InputError
  // naming the file: not a model file, newer version, corrupt, or another robot than
  // `expected_robot` (if given).
  void save(const std::string& path) const;
  static PerformanceModel load(const std::string& path, const std::string& expected_robot = "");
  // InputError unless `other` has this model's robot, adaptable parameters and the same
  // behavior, context and performance limits (the model's normalization).
  void checkLayout(const LibraryConfig& other, const std::string& what) const;
  // The input names: adaptable parameters, then context features.
  std::vector<std::string> inputNames() const;
  // An experience as the model sees it: x = input(b, z), y = its 10 normalized performance
  // features. False if a value is not finite; InputError for an experience of another robot.
  bool toSample(const Experience& e, Eigen::VectorXd* x, Eigen::VectorXd* y) const;

 private:
  PerformanceModel(const LibraryConfig& config, const PerformanceModelOptions& options, Sogpr gp,
                   bool hyper_done);
  void maybeOptimizeHyper(bool end_of_training);

  LibraryConfig config_;
  PerformanceModelOptions opt_;
  std::vector<int> adaptable_;
  Sogpr gp_;
  bool hyper_done_ = false;
  mutable Eigen::VectorXd mean_buf_, var_buf_;
};

}  // namespace ebba::adaptation
