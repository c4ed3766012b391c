// `ebba regress`: k-fold cross-validated accuracy and speed of SOGPR, the exact GP or I-SSGPR on a
// CSV data set (thesis 6.3), printed as one JSON object.
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "adaptation/csv_matrix.h"
#include "adaptation/regression_eval.h"
#include "app/cli/cli.h"
#include "core/input_error.h"

namespace {

using namespace ebba::adaptation;
using nlohmann::json;

const char* kUsage =
    "ebba regress --data FILE.csv --inputs N --model sogpr|exact|issgpr [options]\n"
    "  data: numeric CSV without header; the first N columns are inputs, the rest outputs.\n"
    "  Inputs and outputs are min-max scaled to [0, 1]; prints one JSON object.\n"
    "  --folds K (5)  --fold I (only fold I)  --seed S (0)\n"
    "  kernel (eq. 6.2): --signal-std (1) --noise-std (0.05) --lengthscale (1) --ard\n"
    "    --optimize-hyper (gradient ascent on the log marginal likelihood, eq. 6.20-6.25)\n"
    "    --hyper-iterations (60)  --hyper-subset N (exact: ML fit on N random points, 500)\n"
    "  sogpr (Table 6.1): --budget M (200) --delta-min (0.3) --alpha-mem (0.9)\n"
    "    --replacement window|importance (window; importance with --posterior sparse)\n"
    "    --importance distance|variance  --adapt-delta (eq. 6.19)\n"
    "    --check-interval (8) --refactor-interval (0)\n"
    "    --posterior targets|sparse (targets: eq. 6.3 on the elements' averaged targets;\n"
    "      sparse: the elements as the basis of a sparse GP posterior on every sample;\n"
    "      best on Sarcos: --posterior sparse --adapt-delta --delta-min 0.2)\n"
    "    --sparse-memory N (0: every sample; else exponential forgetting over N samples)\n"
    "  exact: --max-train N (random subset of each training fold)  --no-variance\n"
    "    (the JSON has each fold's log marginal likelihood on its whole training fold)\n"
    "  --write-folds FILE.csv: the fold of every data row (row,fold; rows from 0), the split\n"
    "    this run uses, for another tool to fit on the same rows (tools/gp_reference.py)\n"
    "  issgpr (incremental sparse spectrum GP, Gijsberts and Metta 2013): --features D (200)";

json hyperJson(const GpHyperparameters& h) {
  json l = json::array();
  for (Eigen::Index i = 0; i < h.lengthscales.size(); ++i) l.push_back(h.lengthscales(i));
  return {{"signal_std", h.signal_std}, {"noise_std", h.noise_std}, {"lengthscales", l}};
}

struct RegressRequest {
  std::string path, model, replacement, importance, posterior;
  long long inputs = -1;
  RegressOptions options;
  std::string write_folds;
};

RegressRequest parse(const std::vector<std::string>& argv) {
  ebba::app::Args args(argv, "regress");
  RegressRequest q;
  q.path = args.required("data");
  q.inputs = args.integer("inputs", -1);
  q.model = args.str("model", "sogpr");
  RegressOptions& o = q.options;
  const std::string& model = q.model;
  if (model == "sogpr") {
    o.model = RegressModel::Sogpr;
  } else if (model == "exact") {
    o.model = RegressModel::Exact;
  } else if (model == "issgpr") {
    o.model = RegressModel::Issgpr;
  } else {
    throw ebba::InputError("regress: --model must be sogpr, exact or issgpr, not '" + model + "'");
  }
  o.folds = static_cast<int>(args.integer("folds", 5, 2, 1000));
  o.only_fold = static_cast<int>(args.integer("fold", -1, -1, 999));
  o.seed = static_cast<std::uint64_t>(args.integer("seed", 0, 0, (1LL << 53)));
  o.hyper.signal_std = args.num("signal-std", o.hyper.signal_std, 1e-9, 1e9);
  o.hyper.noise_std = args.num("noise-std", o.hyper.noise_std, 1e-9, 1e9);
  o.hyper.lengthscales.setConstant(1, args.num("lengthscale", 1.0, 1e-9, 1e9));
  o.ard = args.flag("ard");
  o.optimize_hyper = args.flag("optimize-hyper");
  o.hyper_opt.max_iterations = static_cast<int>(args.integer("hyper-iterations", 60, 0, 100000));
  o.hyper_subset = static_cast<int>(args.integer("hyper-subset", 500, 1, 10000000));
  o.sogpr.budget = static_cast<int>(args.integer("budget", 200, 1, 5000));
  o.sogpr.delta_min = args.num("delta-min", 0.3, 0.0, 1e6);
  o.sogpr.alpha_mem = args.num("alpha-mem", 0.9, 0.0, 1.0);
  q.posterior = args.str("posterior", "targets");
  o.sogpr.posterior = parseSogprPosterior(q.posterior, "regress: --posterior");
  const bool sparse = o.sogpr.posterior == SogprPosterior::Sparse;
  q.replacement = args.str("replacement", sparse ? "importance" : "window");
  const std::string& repl = q.replacement;
  if (repl == "window") {
    o.sogpr.replacement = ReplacementType::SlidingWindow;
  } else if (repl == "importance") {
    o.sogpr.replacement = ReplacementType::Importance;
  } else {
    throw ebba::InputError("regress: --replacement must be window or importance");
  }
  q.importance = args.str("importance", "distance");
  const std::string& imp = q.importance;
  if (imp == "distance") {
    o.sogpr.importance = ImportanceType::Distance;
  } else if (imp == "variance") {
    o.sogpr.importance = ImportanceType::Variance;
  } else {
    throw ebba::InputError("regress: --importance must be distance or variance");
  }
  if (sparse && o.sogpr.replacement != ReplacementType::Importance)
    throw ebba::InputError(
        "regress: --posterior sparse needs --replacement importance (a sliding window forgets "
        "the elements but not the samples they explained)");
  o.sogpr.sparse_memory = args.num("sparse-memory", 0.0, 0.0, 1e12);
  if (!sparse && o.sogpr.sparse_memory > 0)
    throw ebba::InputError("regress: --sparse-memory needs --posterior sparse");
  o.sogpr.adapt_delta = args.flag("adapt-delta");
  o.sogpr.check_interval = static_cast<int>(args.integer("check-interval", 8, 1, 1000000));
  o.sogpr.refactor_interval = static_cast<int>(args.integer("refactor-interval", 0, 0, 1000000));
  o.max_train = static_cast<int>(args.integer("max-train", 0, 0, 1000000000LL));
  o.issgpr_features = static_cast<int>(args.integer("features", 200, 1, 5000));
  o.predict_variance = !args.flag("no-variance");
  q.write_folds = args.str("write-folds", "");
  args.finish();

  if (o.hyper.signal_std <= 0 || o.hyper.noise_std <= 0 || o.hyper.lengthscales(0) <= 0)
    throw ebba::InputError("regress: --signal-std, --noise-std, --lengthscale must be > 0");
  if (o.sogpr.budget < 1) throw ebba::InputError("regress: --budget must be >= 1");
  if (o.sogpr.alpha_mem < 0 || o.sogpr.alpha_mem > 1)
    throw ebba::InputError("regress: --alpha-mem must be in [0, 1]");
  if (o.max_train < 0 || o.hyper_subset < 2 || o.hyper_opt.max_iterations < 0)
    throw ebba::InputError("regress: --max-train, --hyper-subset, --hyper-iterations invalid");

  return q;
}

json render(const RegressRequest& q, const Eigen::MatrixXd& data, const RegressReport& r) {
  const RegressOptions& o = q.options;
  const std::string& path = q.path;
  const long long inputs = q.inputs;
  json folds = json::array();
  for (const FoldResult& f : r.folds) {
    json jf = {{"fold", f.fold},
               {"n_train", f.n_train},
               {"n_test", f.n_test},
               {"mse01", f.mse01},
               {"nmse", f.nmse},
               {"train_us_per_sample", f.train_us_per_sample},
               {"hyper_fit_ms", f.hyper_us * 1e-3},
               {"predict_us_per_sample", f.predict_us_per_sample},
               {"model_size", f.model_size},
               {"log_marginal_likelihood", f.log_marginal_likelihood},
               {"hyper", hyperJson(f.hyper)}};
    if (o.model == RegressModel::Sogpr)
      jf["updates"] = {{"sample_learning", f.sogpr.sample_learning},
                       {"augmented", f.sogpr.augmented},
                       {"replaced", f.sogpr.replaced},
                       {"refactorizations", f.sogpr.refactorizations}};
    folds.push_back(jf);
  }
  json out = {{"data", path},
              {"model", q.model},
              {"rows", data.rows()},
              {"inputs", inputs},
              {"outputs", data.cols() - inputs},
              {"seed", o.seed},
              {"kernel", o.ard ? "rbf-ard" : "rbf-shared"},
              {"optimize_hyper", o.optimize_hyper},
              {"mse01", r.mse01},
              {"nmse", r.nmse},
              {"train_us_per_sample", r.train_us_per_sample},
              {"predict_us_per_sample", r.predict_us_per_sample},
              {"folds", folds}};
  if (o.model == RegressModel::Sogpr) {
    out["sogpr"] = {{"budget", o.sogpr.budget},       {"delta_min", o.sogpr.delta_min},
                    {"alpha_mem", o.sogpr.alpha_mem}, {"replacement", q.replacement},
                    {"importance", q.importance},     {"adapt_delta", o.sogpr.adapt_delta},
                    {"posterior", q.posterior}};
  } else {
    out["max_train"] = o.max_train;
    if (o.optimize_hyper) out["hyper_subset"] = o.hyper_subset;
  }
  return out;
}

int runRegress(const std::vector<std::string>& argv) {
  const RegressRequest q = parse(argv);
  const RegressOptions& o = q.options;
  const std::string& path = q.path;
  const long long inputs = q.inputs;
  const Eigen::MatrixXd data = CsvMatrix::load(path);
  if (inputs < 1 || inputs >= data.cols())
    throw ebba::InputError(path, 0,
                           "--inputs must be between 1 and " + std::to_string(data.cols() - 1) +
                               " (the file has " + std::to_string(data.cols()) + " columns)");
  if (o.folds < 2 || o.folds > data.rows())
    throw ebba::InputError("regress: --folds must be between 2 and the number of rows");
  if (o.only_fold >= o.folds) throw ebba::InputError("regress: --fold must be < --folds");

  if (!q.write_folds.empty()) {
    const std::vector<int> fold =
        RegressionEval::foldOfRows(static_cast<int>(data.rows()), o.folds, o.seed);
    std::string csv = "row,fold\n";
    for (size_t i = 0; i < fold.size(); ++i)
      csv += std::to_string(i) + "," + std::to_string(fold[i]) + "\n";
    ebba::app::writeReportFile(q.write_folds, csv);
  }
  const RegressReport r = RegressionEval::crossValidate(data, static_cast<int>(inputs), o);
  std::cout << render(q, data, r).dump(2) << "\n";
  return 0;
}

}  // namespace

EBBA_COMMAND("regress", "cross-validated accuracy and speed of SOGPR or the exact GP", kUsage,
             runRegress);
