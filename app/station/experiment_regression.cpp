// `ebba experiment run regression` (thesis 6.3, Table 6.1, Tables A.1 - A.4): SOGPR's option
// grid against the exact GP and two published baselines of bounded cost, a GP on a random
// subset of M training points (subset of data) and I-SSGPR (incremental sparse spectrum GP,
// adaptation/issgpr.h), on numeric CSV data (the Sarcos arm) and on EBBA's own knowledge bases
// (b, z -> p as the model-based configurator sees them). One job per data set and fold: the
// hyperparameters are fitted once there (marginal likelihood of an exact GP on 500 random
// training points, eq. 6.20 - 6.25) and every method uses them, so the methods differ only in
// how they approximate the GP; all run in the same process one after the other, so their times
// compare. MSE on [0, 1]-scaled outputs, nMSE, training and prediction time per sample.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "adaptation/csv_matrix.h"
#include "adaptation/knowledge_base.h"
#include "adaptation/performance_model.h"
#include "adaptation/regression_eval.h"
#include "app/station/experiment_util.h"
#include "core/input_error.h"
#include "core/number_text.h"
#include "core/text.h"

namespace ebba::app::experiment_util {
namespace {

using adaptation::RegressModel;
using adaptation::RegressOptions;

// A method of the comparison and its options (JSON, so that a stored run names them).
struct Method {
  std::string name;  // "sogpr-M200-dd0.3-a0.9-sw-ft", "exact", "subset-M200", "issgpr-D100"
  nlohmann::json options;
};

std::string num(double v) {
  return formatDouble(v);
}

std::vector<Method> sogprGrid(ExperimentScale scale) {
  // Table 6.1. quick: the budgets and distance deltas around the thesis' best values with both
  // replacement types (and the sparse posterior with importance-based replacement); full: the whole
  // grid of the thesis (1280 models per fold and data set there, over four data sets; here both
  // delta types, both replacements, both delta modes).
  struct Delta {
    const char* type;
    std::vector<double> values;
  };
  std::vector<int> budgets;
  std::vector<Delta> deltas;
  std::vector<double> alphas;
  std::vector<const char*> replacements{"sw", "ib"};
  std::vector<bool> adapt;
  if (scale == ExperimentScale::Quick) {
    budgets = {100, 200};
    deltas = {{"dd", {0.3, 0.5}}};
    alphas = {0.9};
    adapt = {false};
  } else {
    budgets = {100, 200, 300, 400};
    deltas = {{"dd", {0.1, 0.2, 0.3, 0.4, 0.5, 0.6}}, {"vd", {0.001, 0.005, 0.01, 0.02}}};
    alphas = {0.5, 0.8, 0.9, 1.0};
    adapt = {false, true};
  }
  std::vector<Method> out;
  for (int m : budgets) {
    for (const Delta& d : deltas) {
      for (double delta : d.values) {
        for (double a : alphas) {
          for (const char* repl : replacements) {
            for (bool at : adapt) {
              // EBBA's sparse posterior on the same elements (adaptation/sogpr.h), with the
              // importance-based replacement it needs.
              for (const bool sparse : {false, true}) {
                if (sparse && std::string(repl) != "ib") continue;
                const std::string name = "sogpr-M" + std::to_string(m) + "-" + d.type + num(delta) +
                                         "-a" + num(a) + "-" + repl + (at ? "-at" : "-ft") +
                                         (sparse ? "-sparse" : "");
                nlohmann::json o = {{"model", "sogpr"},   {"budget", m},    {"delta_type", d.type},
                                    {"delta_min", delta}, {"alpha_mem", a}, {"replacement", repl},
                                    {"adapt_delta", at}};
                if (sparse) o["posterior"] = toString(adaptation::SogprPosterior::Sparse);
                out.push_back({name, o});
              }
            }
          }
        }
      }
    }
  }
  return out;
}

std::vector<Method> methodsFor(ExperimentScale scale) {
  std::vector<Method> out = sogprGrid(scale);
  out.push_back({"exact", {{"model", "exact"}}});
  const std::vector<int> subsets =
      scale == ExperimentScale::Quick ? std::vector<int>{200} : std::vector<int>{100, 200, 400};
  for (int m : subsets)
    out.push_back({"subset-M" + std::to_string(m), {{"model", "exact"}, {"max_train", m}}});
  // D features are 2D basis functions: D = 100 has the 200 of SOGPR's M = 200.
  const std::vector<int> features = scale == ExperimentScale::Quick
                                        ? std::vector<int>{100, 200}
                                        : std::vector<int>{50, 100, 200, 400};
  for (int d : features)
    out.push_back({"issgpr-D" + std::to_string(d), {{"model", "issgpr"}, {"features", d}}});
  return out;
}

RegressOptions optionsOf(const nlohmann::json& m, int fold, int folds, std::uint64_t seed,
                         const adaptation::GpHyperparameters& hyper) {
  RegressOptions o;
  o.folds = folds;
  o.only_fold = fold;
  o.seed = seed;
  o.hyper = hyper;
  o.predict_variance = false;  // the mean is scored; I-SSGPR's and SOGPR's variance is cheap,
                               // the exact GP's is not, and it would dominate its time
  const std::string model = m.at("model");
  if (model == "exact") {
    o.model = RegressModel::Exact;
    o.max_train = m.value("max_train", 0);
  } else if (model == "issgpr") {
    o.model = RegressModel::Issgpr;
    o.issgpr_features = m.at("features").get<int>();
  } else {
    o.model = RegressModel::Sogpr;
    o.sogpr.budget = m.at("budget").get<int>();
    o.sogpr.delta_min = m.at("delta_min").get<double>();
    o.sogpr.alpha_mem = m.at("alpha_mem").get<double>();
    o.sogpr.importance = m.at("delta_type") == "vd" ? adaptation::ImportanceType::Variance
                                                    : adaptation::ImportanceType::Distance;
    o.sogpr.replacement = m.at("replacement") == "ib" ? adaptation::ReplacementType::Importance
                                                      : adaptation::ReplacementType::SlidingWindow;
    o.sogpr.adapt_delta = m.at("adapt_delta").get<bool>();
    o.sogpr.posterior =
        adaptation::parseSogprPosterior(m.value("posterior", "targets"), "regression: posterior");
  }
  return o;
}

// A data set as rows [inputs | outputs]: a numeric CSV with `inputs` leading input columns, or a
// knowledge base's experiences of `walk` as the model-based configurator's samples
// (PerformanceModel::toSample: adaptable parameters and context in, 10 features out).
Eigen::MatrixXd loadData(const nlohmann::json& in, int* inputs) {
  const std::string source = in.at("source");
  if (in.at("kind") == "csv") {
    *inputs = in.at("inputs").get<int>();
    return adaptation::CsvMatrix::load(source);
  }
  const adaptation::BehaviorLibrary lib = adaptation::BehaviorLibrary::open(source);
  adaptation::ExperienceFilter f;
  f.action = "walk";
  const auto setups = lib.setupsInUse();
  f.setup = setups.empty() ? "sim" : setups.front();
  const adaptation::PerformanceModel model(lib.config());
  std::vector<Eigen::VectorXd> rows;
  Eigen::VectorXd x, y;
  for (const adaptation::Experience& e : lib.experiences(f)) {
    if (!model.toSample(e, &x, &y)) continue;
    Eigen::VectorXd r(x.size() + y.size());
    r << x, y;
    rows.push_back(r);
  }
  *inputs = model.inputDim();
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), model.inputDim() + 10);
  for (size_t i = 0; i < rows.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = rows[i];
  return m;
}

nlohmann::json hyperJson(const adaptation::GpHyperparameters& h) {
  return {
      {"signal_std", h.signal_std}, {"noise_std", h.noise_std}, {"lengthscale", h.lengthscales(0)}};
}

// One data set, one fold: the hyperparameter fit, then every method on the same split.
nlohmann::json runFold(const nlohmann::json& in) {
  int inputs = 0;
  const Eigen::MatrixXd data = loadData(in, &inputs);
  const int folds = in.at("folds").get<int>(), fold = in.at("fold").get<int>();
  const std::uint64_t seed = in.at("seed").get<std::uint64_t>();
  if (data.rows() < 2 * folds || data.cols() <= inputs) {
    return {{"error", "too few samples (" + std::to_string(data.rows()) + ") or no outputs"}};
  }
  RegressOptions fit;
  fit.model = RegressModel::Exact;
  fit.folds = folds;
  fit.only_fold = fold;
  fit.seed = seed;
  fit.optimize_hyper = true;
  fit.hyper_subset = in.at("hyper_subset").get<int>();
  fit.max_train = fit.hyper_subset;
  fit.predict_variance = false;
  fit.hyper.signal_std = 0.3;  // start values in [0, 1] units, as the model-based configurator's
  fit.hyper.noise_std = 0.05;
  fit.hyper.lengthscales.setConstant(1, 0.5);
  const adaptation::FoldResult h =
      adaptation::RegressionEval::crossValidate(data, inputs, fit).folds.at(0);
  nlohmann::json methods = nlohmann::json::object();
  for (const auto& [name, opt] : in.at("methods").items()) {
    const adaptation::FoldResult r = adaptation::RegressionEval::crossValidate(
                                         data, inputs, optionsOf(opt, fold, folds, seed, h.hyper))
                                         .folds.at(0);
    methods[name] = {{"mse01", r.mse01},
                     {"nmse", r.nmse},
                     {"train_us_per_sample", r.train_us_per_sample},
                     {"predict_us_per_sample", r.predict_us_per_sample},
                     {"model_size", r.model_size},
                     {"n_train", r.n_train},
                     {"n_test", r.n_test}};
  }
  return {{"rows", data.rows()},
          {"inputs", inputs},
          {"outputs", data.cols() - inputs},
          {"hyper", hyperJson(h.hyper)},
          {"hyper_fit_ms", h.hyper_us * 1e-3},
          {"methods", methods}};
}

struct DataSet {
  std::string name, kind, source;
  int inputs = 0;
};

// --data FILE.csv:N (comma-separated list) and --library A.ebba[,B.ebba]: the data sets, named
// by their file stems.
std::vector<DataSet> dataSets(const ExperimentRequest& r) {
  std::vector<DataSet> out;
  std::set<std::string> names;
  auto add = [&](DataSet d) {
    if (!names.insert(d.name).second)
      throw InputError("experiment run regression: two data sets are named '" + d.name + "'");
    out.push_back(std::move(d));
  };
  for (const std::string& item : r.data) {
    const size_t colon = item.rfind(':');
    const auto n = colon == std::string::npos ? std::nullopt : parseInteger(item.substr(colon + 1));
    if (!n || *n < 1)
      throw InputError("experiment run regression: --data '" + item +
                       "': give FILE.csv:N, N the number of input columns");
    const std::string file = item.substr(0, colon);
    if (!std::filesystem::exists(file)) throw InputError(file, 0, "--data: no such file");
    // Read here once, so that a bad file is named before any worker starts.
    const Eigen::MatrixXd m = adaptation::CsvMatrix::load(file);
    if (m.cols() <= *n) {
      throw InputError(file, 0,
                       "--data: " + std::to_string(m.cols()) + " columns leave no output after " +
                           std::to_string(*n) + " inputs");
    }
    add({std::filesystem::path(file).stem().string(), "csv", file, static_cast<int>(*n)});
  }
  std::stringstream ss(r.library);
  for (std::string lib; std::getline(ss, lib, ',');) {
    if (lib.empty()) continue;
    if (!std::filesystem::exists(lib)) throw InputError(lib, 0, "--library: no such file");
    adaptation::BehaviorLibrary::open(lib);  // a file that is no library is named now
    add({std::filesystem::path(lib).stem().string(), "library", lib, 0});
  }
  if (out.empty()) {
    throw InputError(
        "experiment run regression: name the data: --data FILE.csv:N (N input columns) and/or "
        "--library A.ebba[,B.ebba] (knowledge bases)");
  }
  return out;
}

struct MethodStats {
  std::vector<double> mse, nmse, train_us, predict_us, size;
};

double median(const std::vector<double>& v) {
  return quantile(v, 0.5);
}

std::string sci(double v) {  // MSE in units of 1e-2, as the thesis' Table A.2
  return std::isfinite(v) ? formatDouble(v * 100.0, 3) : "-";
}

class RegressionExperiment : public Experiment {
 public:
  const char* name() const override { return "regression"; }
  const char* section() const override { return "6.3, Table 6.1, Tables A.1 - A.4"; }
  const char* summary() const override {
    return "SOGPR's option grid against the exact GP, a random-subset GP and I-SSGPR on CSV data "
           "and knowledge bases (6.3, Table 6.1)";
  }
  bool needsLibrary() const override { return false; }

  ExperimentReport run(const ExperimentRequest& r, ExperimentHarness& h) const override {
    const std::vector<DataSet> sets = dataSets(r);
    const std::vector<Method> methods = methodsFor(r.scale);
    const int folds = r.seeds > 0 ? std::max(2, r.seeds) : 5;
    nlohmann::json mj = nlohmann::json::object();
    for (const Method& m : methods) mj[m.name] = m.options;
    std::vector<ExperimentJob> jobs;
    for (const DataSet& d : sets) {
      for (int f = 0; f < folds; ++f) {
        nlohmann::json in = {{"dataset", d.name},  {"kind", d.kind},      {"source", d.source},
                             {"inputs", d.inputs}, {"fold", f},           {"folds", folds},
                             {"seed", 0},          {"hyper_subset", 500}, {"methods", mj}};
        jobs.push_back({d.name + "-fold" + std::to_string(f), in,
                        d.name + " fold " + std::to_string(f + 1) + "/" + std::to_string(folds)});
      }
    }
    const auto results = h.run(jobs, runFold, [](const nlohmann::json& res) {
      return std::to_string(res.at("rows").get<long long>()) + " samples, hyperparameters in " +
             fmt1(res.at("hyper_fit_ms").get<double>() / 1000.0) + " s";
    });
    if (h.interrupted()) return interruptedReport();
    return report(r, sets, methods, folds, jobs, results);
  }

 private:
  ExperimentReport report(const ExperimentRequest& r, const std::vector<DataSet>& sets,
                          const std::vector<Method>& methods, int folds,
                          const std::vector<ExperimentJob>& jobs,
                          const std::map<std::string, nlohmann::json>& results) const {
    ExperimentReport rep;
    std::map<std::string, std::map<std::string, MethodStats>> stats;  // data set -> method
    std::map<std::string, long long> rowsOf;
    rep.csv_header = {"dataset",
                      "fold",
                      "method",
                      "mse01",
                      "nmse",
                      "train_us_per_sample",
                      "predict_us_per_sample",
                      "model_size",
                      "n_train"};
    nlohmann::json runs = nlohmann::json::array();
    for (const ExperimentJob& job : jobs) {
      const nlohmann::json& res = results.at(job.key);
      const std::string ds = job.input.at("dataset");
      const int fold = job.input.at("fold").get<int>();
      runs.push_back({{"dataset", ds}, {"fold", fold}, {"input", job.input}, {"result", res}});
      if (res.contains("error")) {
        ++rep.failed;
        rep.csv_rows.push_back({ds, std::to_string(fold), "-"});
        continue;
      }
      rowsOf[ds] = res.at("rows").get<long long>();
      for (const Method& m : methods) {
        const nlohmann::json& v = res.at("methods").at(m.name);
        MethodStats& s = stats[ds][m.name];
        s.mse.push_back(v.at("mse01").get<double>());
        s.nmse.push_back(v.at("nmse").get<double>());
        s.train_us.push_back(v.at("train_us_per_sample").get<double>());
        s.predict_us.push_back(v.at("predict_us_per_sample").get<double>());
        s.size.push_back(v.at("model_size").get<double>());
        rep.csv_rows.push_back({ds, std::to_string(fold), m.name, formatDouble(s.mse.back(), 6),
                                formatDouble(s.nmse.back(), 6), formatDouble(s.train_us.back(), 4),
                                formatDouble(s.predict_us.back(), 4),
                                std::to_string(v.at("model_size").get<int>()),
                                std::to_string(v.at("n_train").get<int>())});
      }
    }
    // Table 6.1's selection: per data set, the SOGPR options of the lowest median error.
    std::map<std::string, std::string> bestSogpr;
    for (const auto& [ds, ms] : stats) {
      double best = 1e300;
      for (const auto& [name, s] : ms) {
        if (name.rfind("sogpr", 0) == 0 && median(s.mse) < best) {
          best = median(s.mse);
          bestSogpr[ds] = name;
        }
      }
    }
    const std::string sogprDefault = "sogpr-M200-dd0.3-a0.9-sw-ft";  // Table 6.1's best values
    // The finding: on the knowledge bases (the noisy locomotion data), the best SOGPR is more
    // accurate than the bounded-cost baselines of its size (a GP on 200 random points, I-SSGPR
    // with 200 basis functions). The best SOGPR is chosen on the same folds, as Table 6.1's.
    bool holds = true, anyKb = false;
    std::ostringstream why;
    for (const DataSet& d : sets) {
      if (d.kind != "library" || !stats.count(d.name)) continue;
      anyKb = true;
      const auto& ms = stats.at(d.name);
      const double s = median(ms.at(bestSogpr[d.name]).mse);
      double baseline = 1e300;
      std::string baselineName;
      for (const auto& [name, st] : ms) {
        // The baselines of SOGPR's size: 200 training points or basis functions (M = 200).
        if ((name == "subset-M200" || name == "issgpr-D100") && median(st.mse) < baseline) {
          baseline = median(st.mse);
          baselineName = name;
        }
      }
      const bool ok = s <= baseline;
      holds = holds && ok;
      why << (why.tellp() ? "; " : "") << d.name << ": " << bestSogpr[d.name] << " " << sci(s)
          << " against " << baselineName << " " << sci(baseline) << " (exact GP "
          << sci(median(ms.at("exact").mse)) << ")";
    }
    if (!anyKb) holds = false;

    rep.json = {{"experiment", name()},
                {"section", section()},
                {"scale", scaleName(r.scale)},
                {"folds", folds},
                {"datasets", nlohmann::json::array()},
                {"methods", nlohmann::json::object()},
                {"best_sogpr", bestSogpr},
                {"runs", runs},
                {"finding_holds", holds}};
    for (const DataSet& d : sets)
      rep.json["datasets"].push_back({{"name", d.name}, {"kind", d.kind}, {"source", d.source}});
    for (const Method& m : methods) rep.json["methods"][m.name] = m.options;
    rep.markdown =
        markdown(r, sets, stats, rowsOf, bestSogpr, sogprDefault, folds, holds, anyKb, why.str());
    chart(rep.chart, sets, stats, bestSogpr, sogprDefault);
    return rep;
  }

  // The methods the table and the figure show per data set: the best and the default SOGPR,
  // then every baseline.
  static std::vector<std::string> shown(const std::map<std::string, MethodStats>& ms,
                                        const std::string& best, const std::string& def) {
    std::vector<std::string> out{best};
    if (def != best && ms.count(def)) out.push_back(def);
    for (const auto& [name, s] : ms) {
      if (name.rfind("sogpr", 0) != 0) out.push_back(name);
    }
    return out;
  }

  std::string markdown(const ExperimentRequest& r, const std::vector<DataSet>& sets,
                       const std::map<std::string, std::map<std::string, MethodStats>>& stats,
                       const std::map<std::string, long long>& rowsOf,
                       const std::map<std::string, std::string>& bestSogpr,
                       const std::string& sogprDefault, int folds, bool holds, bool anyKb,
                       const std::string& why) const {
    std::ostringstream md;
    md << "# regression: SOGPR against the exact GP and bounded-cost baselines (thesis "
       << section() << ")\n\n"
       << folds << "-fold cross-validation (seed 0), inputs and outputs min-max scaled to [0, 1]; "
       << "per fold the hyperparameters (shared lengthscale) are fitted once by the marginal "
          "likelihood of an exact GP on 500 random training points and every method uses them. "
       << "MSE on the [0, 1] outputs in units of 1e-2 (as the thesis' Table A.2), median [min, "
          "max] over the folds; times per sample on one core, median. Scale "
       << scaleName(r.scale) << ": " << (r.scale == ExperimentScale::Quick ? "8" : "640")
       << " SOGPR option sets of Table 6.1.\n\n";
    for (const DataSet& d : sets) {
      if (!stats.count(d.name)) continue;
      const auto& ms = stats.at(d.name);
      md << "## " << d.name << " (" << (d.kind == "csv" ? "CSV" : "knowledge base") << ", "
         << rowsOf.at(d.name) << " samples)\n\n"
         << "| method | MSE (1e-2) | nMSE | train us/sample | predict us/sample | size |\n"
         << "|---|---|---|---|---|---|\n";
      for (const std::string& name : shown(ms, bestSogpr.at(d.name), sogprDefault)) {
        const MethodStats& s = ms.at(name);
        md << "| " << name << (name == bestSogpr.at(d.name) ? " (best SOGPR)" : "") << " | "
           << sci(median(s.mse)) << " [" << sci(quantile(s.mse, 0)) << ", "
           << sci(quantile(s.mse, 1)) << "] | " << formatDouble(median(s.nmse), 3) << " | "
           << fmt1(median(s.train_us)) << " | " << fmt1(median(s.predict_us)) << " | "
           << formatDouble(median(s.size), 4) << " |\n";
      }
      md << "\n";
    }
    md << "Thesis (Table A.2, full Sarcos data, MSE in 1e-2): SOGPR 1.31, LGP 0.87, SONIG 8.65; "
          "Charlie 2.86 / 13.00 / 43.80, SpaceClimber 15.47 / 31.44 / 39.07. Table 6.1's best "
          "options: M 200, alpha_mem 0.9, distance delta 0.3 (Charlie 0.5, SpaceClimber 0.4), "
          "sliding window, fixed threshold. EBBA has only the 4449-row Sarcos test split "
          "(../shared/data/README.md).\n\n"
       << "The best SOGPR options are chosen on the same folds they are scored on, as Table "
          "6.1's were. The finding compares them with the baselines of the same size (200 points "
          "or basis functions: subset-M200, issgpr-D100).\n\n"
       << "**Finding (SOGPR is the most accurate method on the noisy locomotion data): "
       << (anyKb ? (holds ? "holds" : "does not hold") : "not measured (no knowledge base given)")
       << "**" << (why.empty() ? "." : " in EBBA: " + why + ".") << "\n";
    return md.str();
  }

  static void chart(ExperimentChart& c, const std::vector<DataSet>& sets,
                    const std::map<std::string, std::map<std::string, MethodStats>>& stats,
                    const std::map<std::string, std::string>& bestSogpr,
                    const std::string& sogprDefault) {
    c.title = "Regression: nMSE per data set over the folds (6.3)";
    c.y_label = "nMSE (MSE / output variance)";
    c.x_label = "data set";
    // Series: best SOGPR, default SOGPR, then the baselines, in the first data set's order.
    std::vector<std::string> series{"best SOGPR", "SOGPR M200 (Table 6.1)"};
    for (const DataSet& d : sets) {
      if (!stats.count(d.name)) continue;
      for (const auto& [name, s] : stats.at(d.name)) {
        if (name.rfind("sogpr", 0) != 0 &&
            std::find(series.begin(), series.end(), name) == series.end())
          series.push_back(name);
      }
    }
    for (const std::string& s : series) c.series.push_back({s, {}});
    double top = 0.0;
    for (const DataSet& d : sets) {
      if (!stats.count(d.name)) continue;
      const auto& ms = stats.at(d.name);
      c.categories.push_back(d.name);
      for (size_t i = 0; i < series.size(); ++i) {
        const std::string key = i == 0 ? bestSogpr.at(d.name) : (i == 1 ? sogprDefault : series[i]);
        std::vector<double> v = ms.count(key) ? ms.at(key).nmse : std::vector<double>{};
        for (double x : v) top = std::max(top, x);
        c.series[i].values.push_back(v);
      }
    }
    c.y_min = 0.0;
    c.y_max = top > 0.0 ? std::min(1.0, niceCeil(top * 1.05)) : 1.0;
  }
};

}  // namespace

const Experiment& regressionExperiment() {
  static const RegressionExperiment e;
  return e;
}

}  // namespace ebba::app::experiment_util
