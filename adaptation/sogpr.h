// Sogpr: Stream Online Gaussian Process Regression (thesis 6.2), an incremental GP with a
// bounded kernel matrix that learns from an unlimited stream and predicts all outputs at once.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "adaptation/gp_kernel.h"
#include "adaptation/marginal_likelihood.h"

namespace ebba::adaptation {

enum class ImportanceType { Distance, Variance };          // type_delta: DD (eq. 6.6) or VD (6.4)
enum class ReplacementType { SlidingWindow, Importance };  // type_forget: SW or IB
enum class LearnResult { SampleLearning, Augmented, Replaced };

// What a prediction rests on. Targets is the thesis' model (eq. 6.3): an exact GP on the kernel
// elements, whose targets average the samples absorbed by sample learning (eq. 6.8). Sparse keeps
// the same kernel elements (chosen by the same importance and replacement rules) as the basis of
// a sparse GP posterior on every sample of the stream (the deterministic training conditional /
// subset of regressors, Quinonero-Candela and Rasmussen 2005, eq. 20-21):
//   mu(x) = k_*^T (sigma_n^2 K + P)^-1 B,  P = sum_n k_n k_n^T,  B = sum_n k_n y_n^T,
// with k_n the noise-free kernel vector of sample n to the elements and K the kernel matrix of
// eq. 6.2 (its sigma_n^2 on the diagonal a ridge of sigma_n^4). Removing an element is exact
// (its row and column of P and B drop out); a new element's correlation with the samples before
// it is projected onto the other elements (its row of P and B is e^T P, e^T B with
// e = K^-1 k_s, Csato and Opper 2002). Each sample costs O(M^2) (a rank-one Cholesky update),
// a new element O(M^3 / 3). The variance stays eq. 6.4's. Needs importance-based replacement.
enum class SogprPosterior { Targets, Sparse };

// Table 6.1; the defaults are its best combination for the manipulation data (M = 200,
// delta_min = 0.3 with DD, alpha_mem = 0.9, SW, DD, fixed threshold).
struct SogprOptions {
  int budget = 200;        // M, maximum size of the kernel matrix
  double delta_min = 0.3;  // importance threshold that triggers case learning
  double alpha_mem = 0.9;  // memorizing factor of sample learning (eq. 6.8)
  ReplacementType replacement = ReplacementType::SlidingWindow;
  ImportanceType importance = ImportanceType::Distance;
  bool adapt_delta = false;  // adapt_delta: eq. 6.19
  // Importance-based replacement by the Sherman-Morrison form of eq. 6.14-6.16 (true) or, by
  // default, by the same downdate + augment as the sliding window applied at the least
  // important slot: mathematically identical, but removing the most redundant element makes the
  // rank-2 Sherman-Morrison step ill-conditioned (on Sarcos it needed a refactorization about
  // every 6th update, downdate + augment about every 1000th).
  bool sherman_morrison = false;
  // Fit the hyperparameters (eq. 6.20-6.25) on the kernel elements when the kernel matrix
  // first becomes full (the initial ones come from the constructor).
  bool optimize_hyper_when_full = false;
  HyperOptOptions hyper_opt;
  // Numerical care of the incrementally updated inverse: after every inverse update the updated
  // column of K K^-1 - I is tested, and every check_interval updates one more (rotating)
  // column; a residual (which bounds the relative error of K^-1) above residual_tolerance (or 10x
  // the residual right after the last factorization) rebuilds K^-1 by Cholesky. 0 disables the
  // test. refactor_interval > 0 also rebuilds it on a fixed schedule.
  int check_interval = 8;
  int refactor_interval = 0;
  double residual_tolerance = 1e-8;
  int alpha_refresh_interval = 512;  // recompute K^-1 Y after this many sample-learning steps
  SogprPosterior posterior = SogprPosterior::Targets;
  // Sparse posterior: refactor sigma_n^2 K + P after this many rank-one updates.
  int sparse_refresh_interval = 256;
  // Sparse posterior: exponential forgetting of P, B and s with a memory of this many samples
  // (weight exp(-age / memory)); 0 keeps every sample at full weight. A memory lets it follow a
  // changing system (thesis 6.3.3) and keeps the history of elements that came and went from
  // outweighing the present: on a drifting stream 1000 samples cut its error six-fold.
  double sparse_memory = 0.0;
};

struct SogprStats {
  long long samples = 0;
  long long sample_learning = 0;
  long long augmented = 0;
  long long replaced = 0;
  long long refactorizations = 0;
  long long residual_checks = 0;
  long long jitter_factorizations = 0;  // Cholesky needed extra diagonal jitter
  long long hyper_optimizations = 0;
  double hyper_us = 0;  // wall-clock time spent in optimizeHyperparameters()
  double last_residual = 0;
  long long sparse_factorizations = 0;  // sparse posterior: sigma_n^2 K + P refactored
};

class Sogpr {
 public:
  Sogpr(int input_dim, int output_dim, const SogprOptions& options = SogprOptions(),
        const GpHyperparameters& hyper = GpHyperparameters());

  // One stream sample: importance (6.2.1), then sample learning (6.2.2) or case learning (6.2.3).
  LearnResult learn(const Eigen::Ref<const Eigen::VectorXd>& x,
                    const Eigen::Ref<const Eigen::VectorXd>& y);
  // Mean of every output (eq. 6.3) and its variance (eq. 6.4; the latent variance, shared by all
  // outputs because they share one kernel). No allocation; not thread-safe (shared buffers).
  void predict(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> mean,
               Eigen::Ref<Eigen::VectorXd> variance) const;
  // predict() for the B columns of xs (D x B) at once: means (A x B) and variances (B), with
  // K^-1 read once for four queries at a time (symmetricQuadForms): the model-based configurator
  // evaluates a whole CMA-ES generation or PSO swarm this way. Equal to predict() column by
  // column up to rounding. Allocates only when B changes.
  void predictBatch(const Eigen::Ref<const Eigen::MatrixXd>& xs, Eigen::Ref<Eigen::MatrixXd> means,
                    Eigen::Ref<Eigen::VectorXd> variances) const;

  // Prior mean of the outputs (subtracted before learning); default 0. Only before learning.
  void setPriorMean(const Eigen::VectorXd& mean);
  const Eigen::VectorXd& priorMean() const { return prior_mean_; }
  // New hyperparameters: the kernel matrix and its inverse are rebuilt.
  void setHyperparameters(const GpHyperparameters& hyper);
  const GpHyperparameters& hyperparameters() const { return kernel_.hyper(); }
  // Gradient ascent on the log marginal likelihood of the current kernel elements.
  HyperOptResult optimizeHyperparameters();
  // Rebuild K from the stored inputs and K^-1 by Cholesky (with jitter if needed).
  void refactorize();

  int size() const { return n_; }
  int budget() const { return m_; }
  int inputDim() const { return d_; }
  int outputDim() const { return a_; }
  double deltaMin() const { return delta_min_; }  // current threshold (eq. 6.19)
  SogprPosterior posterior() const { return opt_.posterior; }
  const SogprOptions& options() const { return opt_; }
  const SogprStats& stats() const { return stats_; }
  Eigen::MatrixXd inputs() const { return x_.leftCols(n_); }  // D x n
  Eigen::MatrixXd outputs() const;                            // n x A, prior mean added
  Eigen::MatrixXd kernelMatrix() const { return k_.topLeftCorner(n_, n_); }
  Eigen::MatrixXd inverse() const { return kinv_.topLeftCorner(n_, n_); }
  // Importance of every kernel element: distance to the nearest other element (DD) or the
  // variance at the element predicted by the others, 1/[K^-1]_ii - sigma_n^2 (VD).
  Eigen::VectorXd importanceList() const;
  // Largest |K K^-1 - I| over all entries (O(n^3); for tests and diagnostics).
  double inverseResidual() const;

  // Versioned binary file; throws ebba::InputError naming the file on any problem.
  void save(const std::string& path) const;
  static Sogpr load(const std::string& path);
  // The same file format in memory (`name` is used in error messages).
  std::string toBytes() const;
  static Sogpr fromBytes(const std::string& bytes, const std::string& name);

 private:
  void rawSqDist(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  void kernelVector(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  void caseLearning(const Eigen::Ref<const Eigen::VectorXd>& x, bool have_e);
  void augment(int j, const Eigen::Ref<const Eigen::VectorXd>& x, bool have_e);
  void downdate(int j);
  bool replaceWoodbury(int j, const Eigen::Ref<const Eigen::VectorXd>& x);
  void store(int j, const Eigen::Ref<const Eigen::VectorXd>& x);
  void updateNeighbours(int j, bool replaced_j);
  int replacementSlot() const;
  void afterInverseUpdate(int j);
  double residualLimit() const;
  double columnResidual(int p) const;
  bool sparse() const { return opt_.posterior == SogprPosterior::Sparse; }
  LearnResult learnOne(const Eigen::Ref<const Eigen::VectorXd>& x);
  void sparseDrop(int j);
  void sparseProject(int j, int n);
  void sparseObserve(const Eigen::Ref<const Eigen::VectorXd>& x, bool refactor);
  void sparseRefactor();
  void sparseReset();

  int d_, a_, m_;
  SogprOptions opt_;
  RbfKernel kernel_;
  Eigen::VectorXd prior_mean_;
  int n_ = 0;
  double delta_min_;
  bool hyper_done_ = false;
  Eigen::MatrixXd x_;             // D x M raw inputs (one kernel element per column)
  Eigen::MatrixXd xs_;            // D x M inputs scaled by 1/l
  Eigen::MatrixXd y_;             // M x A outputs minus the prior mean
  Eigen::MatrixXd k_;             // M x M kernel matrix, eq. 6.2 (top-left n x n in use)
  Eigen::MatrixXd kinv_;          // M x M its inverse, kept up to date incrementally
  Eigen::MatrixXd alpha_;         // M x A  K^-1 Y, so that eq. 6.3 is one product
  Eigen::VectorXd nn_dist_;       // DD importance list (squared distances)
  std::vector<int> nn_idx_;       // nearest kernel element of each element
  std::vector<long long> stamp_;  // insertion time, for the sliding window
  long long clock_ = 0;
  int since_check_ = 0, since_refactor_ = 0, since_alpha_ = 0;
  long long check_column_ = 0;
  double baseline_residual_ = 0;
  SogprStats stats_;

  // Preallocated work buffers (sized M or D); mutable for predict().
  mutable Eigen::MatrixXd diff_;         // D x M
  mutable Eigen::VectorXd d2_, ks_, e_;  // raw squared distances, k_s, K^-1 k_s
  mutable Eigen::VectorXd xs_buf_;       // scaled query
  Eigen::VectorXd y_buf_, f_buf_, tmp_;  // A, M, M
  Eigen::MatrixXd p_buf_, q_buf_;        // M x 2 for the Woodbury update
  Eigen::MatrixXd pty_buf_;              // 2 x A
  mutable Eigen::VectorXd res_buf_;      // M, residual test
  mutable Eigen::MatrixXd ks_batch_;     // M x B for predictBatch

  // Sparse posterior (SogprPosterior::Sparse), over the same slots as K: P (M x M), B (M x A),
  // s = sum_n k_n (M, for a change of the prior mean), W = (sigma_n^2 K + P)^-1 B (M x A) and
  // the Cholesky factor of sigma_n^2 K + P (n x n).
  Eigen::MatrixXd sp_p_, sp_b_, sp_w_;
  Eigen::VectorXd sp_s_, sp_g_, sp_y_, sp_r_;
  Eigen::LLT<Eigen::MatrixXd> sp_llt_;
  int sp_since_refactor_ = 0;
  int sp_since_decay_ = 0;  // samples since the last forgetting step
};

const char* toString(LearnResult r);
// "targets" / "sparse", the names the command line, the model files' reports and the
// experiments' stored inputs use.
const char* toString(SogprPosterior p);
// The posterior of that name; InputError naming `what` (e.g. "run: --model-posterior") else.
SogprPosterior parseSogprPosterior(const std::string& name, const std::string& what);

}  // namespace ebba::adaptation
