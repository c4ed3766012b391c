// Speed of SOGPR at M = 200 on the Sarcos data (one core): prediction of the mean and variance
// of all 7 outputs, a sample-learning update and a case-learning (replacement) update, with the
// thesis' posterior and the sparse one (adaptation/sogpr.h). The
// baseline is a plain 200 x 200 matrix-vector product measured in the same run.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>

#include "adaptation/csv_matrix.h"
#include "adaptation/regression_eval.h"
#include "adaptation/sogpr.h"

namespace {

using namespace ebba::adaptation;

const Eigen::MatrixXd& data() {
  static const Eigen::MatrixXd d = [] {
    const Eigen::MatrixXd raw =
        CsvMatrix::load(std::string(EBBA_SHARED_DATA_DIR) + "/sarcos_inv_test.csv", 28);
    MinMaxScaler s;
    s.fit(raw);
    return s.apply(raw);
  }();
  return d;
}

GpHyperparameters sarcosHyper() {  // as fitted by --optimize-hyper on fold 0
  GpHyperparameters h;
  h.signal_std = 0.39;
  h.noise_std = 0.021;
  h.lengthscales(0) = 1.45;
  return h;
}

// A full model (n = M = 200) trained on the first 3000 rows.
Sogpr fullModel(const SogprOptions& o) {
  Sogpr m(21, 7, o, sarcosHyper());
  m.setPriorMean(Eigen::VectorXd::Constant(7, 0.5));
  for (int i = 0; i < 3000 || m.size() < m.budget(); ++i) {
    const auto r = data().row(i % data().rows());
    m.learn(r.head(21).transpose(), r.tail(7).transpose());
  }
  return m;
}

void BM_Baseline_Gemv200(benchmark::State& st) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(200, 200);
  const Eigen::VectorXd x = Eigen::VectorXd::Random(200);
  Eigen::VectorXd y(200);
  for (auto _ : st) {
    y.noalias() = a * x;
    benchmark::DoNotOptimize(y.data());
  }
}
BENCHMARK(BM_Baseline_Gemv200);

void BM_SogprPredict(benchmark::State& st) {
  Sogpr m = fullModel(SogprOptions());
  Eigen::VectorXd mean(7), var(7);
  const Eigen::MatrixXd q = data().bottomRows(400).leftCols(21).transpose();
  long i = 0;
  for (auto _ : st) {
    m.predict(q.col(i++ % q.cols()), mean, var);
    benchmark::DoNotOptimize(mean.data());
  }
  st.counters["M"] = m.size();
}
BENCHMARK(BM_SogprPredict);

SogprOptions sparseOptions() {
  SogprOptions o;
  o.posterior = SogprPosterior::Sparse;
  o.replacement = ReplacementType::Importance;
  return o;
}

// Sample learning: every query lies next to a kernel element (distance << delta_min); the
// thesis' posterior (eq. 6.8, a rank-one change of alpha) or the sparse one (a rank-one Cholesky
// update and Sherman-Morrison on the weights, a refactorization every 256 samples).
void sampleLearning(benchmark::State& st, const SogprOptions& o) {
  Sogpr m = fullModel(o);
  const Eigen::MatrixXd x = m.inputs().array() + 1e-3;
  const Eigen::MatrixXd y = m.outputs();
  long i = 0;
  for (auto _ : st) {
    const long k = i++ % x.cols();
    benchmark::DoNotOptimize(m.learn(x.col(k), y.row(k).transpose()));
  }
  st.counters["sample_share"] =
      static_cast<double>(m.stats().sample_learning) / static_cast<double>(m.stats().samples);
}
void BM_SogprSampleLearning(benchmark::State& st) {
  sampleLearning(st, SogprOptions());
}
void BM_SogprSparseSampleLearning(benchmark::State& st) {
  sampleLearning(st, sparseOptions());
}
BENCHMARK(BM_SogprSampleLearning);
BENCHMARK(BM_SogprSparseSampleLearning);

// Case learning at n = M: every sample replaces an element (delta_min < 0), sliding window
// (eq. 6.11-6.13 + 6.10) or importance-based (eq. 6.14-6.16), residual test included.
void caseLearning(benchmark::State& st, ReplacementType rt, bool sparse = false) {
  SogprOptions o = sparse ? sparseOptions() : SogprOptions();
  o.delta_min = -1;
  o.replacement = rt;
  Sogpr m = fullModel(o);
  // Rows the model has not seen (in random order, as a shuffled stream); each further pass is
  // shifted so that no input repeats.
  const long fresh = data().rows() - 3000;
  const std::vector<int> order = randomPermutation(static_cast<int>(fresh), 5);
  Eigen::VectorXd x(21);
  long i = 0;
  for (auto _ : st) {
    const long k = i++;
    const auto r = data().row(3000 + order[k % fresh]);
    x = r.head(21).transpose().array() + 1e-2 * static_cast<double>(k / fresh);
    benchmark::DoNotOptimize(m.learn(x, r.tail(7).transpose()));
  }
  st.counters["refactorizations"] = static_cast<double>(m.stats().refactorizations);
}
void BM_SogprCaseLearningWindow(benchmark::State& st) {
  caseLearning(st, ReplacementType::SlidingWindow);
}
void BM_SogprCaseLearningImportance(benchmark::State& st) {
  caseLearning(st, ReplacementType::Importance);
}
// The sparse posterior at a replacement: the projection of the new element's history and a
// refactorization of sigma_n^2 K + P (O(M^3 / 3)).
void BM_SogprSparseCaseLearningImportance(benchmark::State& st) {
  caseLearning(st, ReplacementType::Importance, true);
}
BENCHMARK(BM_SogprCaseLearningWindow);
BENCHMARK(BM_SogprCaseLearningImportance);
BENCHMARK(BM_SogprSparseCaseLearningImportance);

}  // namespace

BENCHMARK_MAIN();
