// `ebba model`: the behavior performance model of the model-based adaptation (thesis 6): train
// it from a behavior library, predict, slice it along one parameter (fig. 7.3), and solve for
// the supposedly best behavior of an action context (eq. 6.5).
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "adaptation/knowledge_base.h"
#include "adaptation/model_based_configurator.h"
#include "adaptation/performance_model.h"
#include "app/cli/cli.h"
#include "app/station/configurator_options.h"
#include "core/input_error.h"
#include "core/number_text.h"

namespace ebba::app {
namespace {

using namespace ebba::adaptation;
using nlohmann::json;
using Weights = std::array<double, kPerformanceSize>;

const char* kUsage =
    "ebba model SUBCOMMAND [OPTIONS]   the performance model p(b, z) (thesis 6)\n"
    "  train   --library FILE --out MODEL [--setup S] [--action A (walk)] [--controller C]\n"
    "          [--budget M (200)] [--delta-min D (0.5)] [--alpha-mem A (0.9)]\n"
    "          [--replacement window|importance (importance with --posterior sparse)]\n"
    "          [--importance distance|variance]\n"
    "          [--adapt-delta] [--posterior sparse|targets (sparse)] [--sparse-memory N (0)]\n"
    "          [--ard] [--no-hyper]\n"
    "          [--signal-std 0.3] [--noise-std 0.05]\n"
    "          [--lengthscale 0.5] [--json]\n"
    "      streams the experiences into SOGPR (defaults: Table 6.1, Charlie, with the\n"
    "      sparse posterior and importance-based replacement; --posterior targets: the\n"
    "      thesis' own); the hyperparameters are fitted once when the kernel matrix is full\n"
    "  predict --model MODEL [--behavior FILE.yaml|default] [--context slope_x=0,...] [--json]\n"
    "  slice   --model MODEL --param NAME [--steps 50] [--behavior FILE.yaml|default]\n"
    "          [--context ...] [--out FILE.csv]\n"
    "      prediction with std along one adaptable parameter over its limits (fig. 7.3)\n"
    "  solve   --model MODEL --target velocity_x=0.1,... [--action walk] [--context ...]\n"
    "          [--prio w1,...,w10 | --prio-file FILE.yaml] [--optimizer cmaes|pso]\n"
    "          [--budget-s 1] [--max-evals 20000] [--no-uncertainty] [--error squared|absolute]\n"
    "          [--seed 1] [--step-lengths searched|command] [--out BEHAVIOR.yaml] [--json]\n"
    "      minimizes c = w^T err(a, p) + u (eq. 6.5); commanded features not given in\n"
    "      --target are left out of the cost; meta targets are the best limits; --prio\n"
    "      defaults to Table 5.2 (velocity_x 0.8, velocity_y 0.2, velocity_rot 1, ssm, epd,\n"
    "      vibration 0.1); a prio file maps feature names to weights (missing: 0);\n"
    "      --step-lengths command: step_length_x / y and turn_rate are not searched but\n"
    "      eq. 3.9's for the target velocities at each candidate's cycle (as ebba run\n"
    "      --model-step-lengths command)\n"
    "examples:\n"
    "  ebba model train --library in.ebba --setup sim --out walk.model\n"
    "  ebba model slice --model walk.model --param t_cycle --out t_cycle.csv\n"
    "  ebba model solve --model walk.model --target velocity_x=0.1,velocity_y=0,velocity_rot=0";

// "name=value,name=value" with names looked up by `index`.
std::vector<std::pair<int, double>> namedValues(const std::string& text, const std::string& opt,
                                                int (*index)(const std::string&),
                                                const std::string& kind) {
  std::vector<std::pair<int, double>> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw InputError("--" + opt + ": expected name=value, not '" + item + "'");
    const std::string name = item.substr(0, eq);
    const int i = index(name);
    if (i < 0) throw InputError("--" + opt + ": '" + name + "' is not a " + kind);
    const auto v = parseDouble(item.substr(eq + 1));
    if (!v || !std::isfinite(*v)) {
      throw InputError("--" + opt + ": '" + item.substr(eq + 1) + "' is not a number (" + name +
                       ")");
    }
    out.emplace_back(i, *v);
  }
  return out;
}

Context readContext(Args& args) {
  Context z{};
  for (const auto& [i, v] : namedValues(args.str("context", ""), "context", &contextIndex,
                                        "context feature (slope_x, slope_y, obstacle_height, "
                                        "roughness)"))
    z[i] = v;
  return z;
}

control::Behavior readBehavior(Args& args, const LibraryConfig& c) {
  const std::string file = args.str("behavior", "default");
  if (file == "default") return c.behavior.defaults();
  std::vector<control::ClampReport> report;
  const control::Behavior b = c.behavior.loadPreset(file, &report);
  for (const auto& r : report)
    std::cerr << "warning: " << file << ": " << r.name << " = " << r.requested
              << " is outside the library limits, clamped to " << r.applied << "\n";
  return b;
}

json performanceJson(const PerformancePrediction& p) {
  json j = json::object();
  for (int f = 0; f < kPerformanceSize; ++f)
    j[performanceInfo()[f].name] = {{"mean", p.mean[f]}, {"std", p.std[f]}};
  return j;
}

void printPrediction(const PerformancePrediction& p) {
  std::cout << std::left << std::setw(22) << "feature" << std::right << std::setw(13) << "mean"
            << std::setw(13) << "std"
            << "\n";
  for (int f = 0; f < kPerformanceSize; ++f) {
    const auto& info = performanceInfo()[f];
    std::cout << std::left << std::setw(22) << labelWithUnit(info.name, info.unit) << std::right
              << std::setw(13) << std::setprecision(5) << p.mean[f] << std::setw(13) << p.std[f]
              << "\n";
  }
}

int modelTrain(Args& args) {
  const std::string lib_path = args.required("library");
  const std::string out = args.required("out");
  ExperienceFilter f;
  f.setup = args.str("setup", "");
  f.action = args.str("action", "walk");
  f.motion_controller = args.str("controller", "");
  PerformanceModelOptions o;
  const SogprPosterior posterior = parseSogprPosterior(
      args.str("posterior", toString(SogprPosterior::Sparse)), "model train: --posterior");
  o.sogpr = performanceModelSogprOptions(posterior);
  o.sogpr.budget = static_cast<int>(args.integer("budget", o.sogpr.budget, 1, 5000));
  o.sogpr.delta_min = args.num("delta-min", o.sogpr.delta_min, 0.0, 1e6);
  o.sogpr.alpha_mem = args.num("alpha-mem", o.sogpr.alpha_mem, 0.0, 1.0);
  const std::string repl =
      args.str("replacement", posterior == SogprPosterior::Sparse ? "importance" : "window");
  if (repl != "window" && repl != "importance")
    throw InputError("model train: --replacement must be window or importance");
  o.sogpr.replacement =
      repl == "window" ? ReplacementType::SlidingWindow : ReplacementType::Importance;
  const std::string imp = args.str("importance", "distance");
  if (imp != "distance" && imp != "variance")
    throw InputError("model train: --importance must be distance or variance");
  o.sogpr.importance = imp == "distance" ? ImportanceType::Distance : ImportanceType::Variance;
  o.sogpr.adapt_delta = args.flag("adapt-delta");
  o.sogpr.sparse_memory = args.num("sparse-memory", 0.0, 0.0, 1e12);
  if (o.sogpr.posterior != SogprPosterior::Sparse && o.sogpr.sparse_memory > 0)
    throw InputError("model train: --sparse-memory needs --posterior sparse");
  if (o.sogpr.posterior == SogprPosterior::Sparse &&
      o.sogpr.replacement != ReplacementType::Importance)
    throw InputError(
        "model train: --posterior sparse needs --replacement importance (a sliding window "
        "forgets the elements but not the samples they explained)");
  o.ard = args.flag("ard");
  o.optimize_hyper = !args.flag("no-hyper");
  o.hyper.signal_std = args.num("signal-std", o.hyper.signal_std, 1e-9, 1e9);
  o.hyper.noise_std = args.num("noise-std", o.hyper.noise_std, 1e-9, 1e9);
  o.hyper.lengthscales.setConstant(1, args.num("lengthscale", o.hyper.lengthscales(0), 1e-9, 1e9));
  const bool as_json = args.flag("json");
  args.finish();
  if (o.sogpr.budget < 1) throw InputError("model train: --budget must be >= 1");
  if (o.sogpr.alpha_mem < 0 || o.sogpr.alpha_mem > 1)
    throw InputError("model train: --alpha-mem must be in [0, 1]");
  if (o.hyper.signal_std <= 0 || o.hyper.noise_std <= 0 || o.hyper.lengthscales(0) <= 0)
    throw InputError("model train: --signal-std, --noise-std, --lengthscale must be > 0");

  BehaviorLibrary lib = BehaviorLibrary::open(lib_path);
  if (!lib.config().findAction(f.action))
    throw InputError(lib_path, 0, "--action: unknown action '" + f.action + "'");
  if (f.setup.empty()) {
    const auto used = lib.setupsInUse();
    if (used.size() > 1)
      throw InputError(lib_path, 0,
                       "the library holds experiences of several setups, which "
                       "never mix: choose one with --setup");
    f.setup = used.empty() ? "sim" : used.front();
  }
  const std::vector<Experience> es = lib.experiences(f);
  if (es.empty())
    throw InputError(lib_path, 0,
                     "no experiences of setup '" + f.setup + "' and action '" + f.action + "'");
  PerformanceModel model(lib.config(), o);
  const ModelTrainReport r = model.train(es);
  model.save(out);
  const auto& h = model.sogpr().hyperparameters();
  if (as_json) {
    json j = {{"model", out},
              {"experiences", r.used},
              {"skipped", r.skipped},
              {"kernel_elements", model.sogpr().size()},
              {"hyper_optimized", r.hyper_optimized},
              {"signal_std", h.signal_std},
              {"noise_std", h.noise_std},
              {"lengthscales", std::vector<double>(h.lengthscales.data(),
                                                   h.lengthscales.data() + h.lengthscales.size())},
              {"seconds", r.seconds}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "trained " << out << " from " << r.used << " experiences (" << r.skipped
              << " skipped, non-finite) in " << r.seconds << " s: " << model.sogpr().size()
              << " kernel elements, sigma_f " << h.signal_std << ", sigma_n " << h.noise_std
              << ", l " << h.lengthscales.transpose() << (r.hyper_optimized ? " (fitted)" : "")
              << "\n";
  }
  return 0;
}

int modelPredict(Args& args) {
  const PerformanceModel model = PerformanceModel::load(args.required("model"));
  const control::Behavior b = readBehavior(args, model.config());
  const Context z = readContext(args);
  const bool as_json = args.flag("json");
  args.finish();
  const PerformancePrediction p = model.predict(b, z);
  if (as_json) {
    std::cout << json{{"performance", performanceJson(p)}, {"variance", p.variance}}.dump(2)
              << "\n";
  } else {
    printPrediction(p);
  }
  return 0;
}

int modelSlice(Args& args) {
  const PerformanceModel model = PerformanceModel::load(args.required("model"));
  const std::string name = args.required("param");
  const int param = control::paramIndex(name);
  if (param < 0) throw InputError("model slice: --param: '" + name + "' is no behavior parameter");
  const long long steps = args.integer("steps", 50, 2, 100000);
  if (steps < 2 || steps > 100000) throw InputError("model slice: --steps must be in [2, 100000]");
  const control::Behavior b = readBehavior(args, model.config());
  const Context z = readContext(args);
  const std::string out = args.str("out", "");
  args.finish();
  const auto rows = model.slice(param, static_cast<int>(steps), b, z);
  std::ofstream file;
  if (!out.empty()) {
    file.open(out);
    if (!file) throw InputError(out, 0, "cannot open for writing");
  }
  std::ostream& os = out.empty() ? std::cout : file;
  os << labelWithUnit(control::paramInfo()[param].name, control::paramInfo()[param].unit);
  for (const auto& f : performanceInfo()) {
    os << "," << labelWithUnit(f.name, f.unit) << "," << f.name << "_std";
  }
  os << "\n" << std::setprecision(10);
  for (const SlicePoint& s : rows) {
    os << s.value;
    for (int f = 0; f < kPerformanceSize; ++f)
      os << "," << s.prediction.mean[f] << "," << s.prediction.std[f];
    os << "\n";
  }
  if (!out.empty()) {
    file.close();  // a full disk shows only when the buffer is flushed
    if (!file) throw InputError(out, 0, "write failed");
    std::cout << "wrote " << rows.size() << " rows to " << out << "\n";
  }
  return 0;
}

Weights readPrio(Args& args) {
  Weights w = {0.8, 0.2, 1.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.1, 0.1};  // Table 5.2
  if (args.has("prio") && args.has("prio-file"))
    throw InputError("model solve: give --prio or --prio-file, not both");
  if (args.has("prio")) {
    const std::vector<double> v = args.nums("prio", kPerformanceSize);
    std::copy(v.begin(), v.end(), w.begin());
  } else if (args.has("prio-file")) {
    const YamlNode root = YamlNode::loadFile(args.required("prio-file"));
    if (!root.isMap()) root.fail("expected a map of performance feature names to weights");
    w.fill(0.0);
    for (const std::string& k : root.keys()) {
      const int f = performanceIndex(k);
      if (f < 0) root[k].fail("'" + k + "' is not a performance feature");
      w[f] = root[k].asDouble();
    }
  }
  return w;
}

int modelSolve(Args& args) {
  const PerformanceModel model = PerformanceModel::load(args.required("model"));
  const std::string action = args.str("action", "walk");
  Performance commanded;
  commanded.fill(std::numeric_limits<double>::quiet_NaN());
  const ActionConfig* ac = model.config().findAction(action);
  if (!ac) throw InputError("model solve: --action: unknown action '" + action + "'");
  for (const auto& [f, v] :
       namedValues(args.required("target"), "target", &performanceIndex, "performance feature")) {
    if (ac->targets[f] != TargetKind::Commanded) {
      throw InputError("model solve: --target: " + std::string(performanceInfo()[f].name) +
                       " is not a commanded feature of action '" + action + "' (it is " +
                       targetKindName(ac->targets[f]) + ")");
    }
    commanded[f] = v;
  }
  const Context z = readContext(args);
  const Weights w = readPrio(args);
  ConfiguratorOptions o;
  o.optimizer = parseOptimizer(args.str("optimizer", "cmaes"), "model solve: --optimizer");
  o.max_seconds = args.num("budget-s", 1.0, 0.0, 86400.0);
  o.max_evaluations = args.integer("max-evals", o.max_evaluations, 0, 1000000000LL);
  o.use_uncertainty = !args.flag("no-uncertainty");
  const std::string err = args.str("error", "squared");
  if (err != "squared" && err != "absolute")
    throw InputError("model solve: --error must be squared or absolute");
  o.error = err == "squared" ? ErrorFunction::Squared : ErrorFunction::Absolute;
  o.seed = static_cast<std::uint64_t>(args.integer("seed", 1, 0, (1LL << 53)));
  o.step_lengths_from_command = ebba::app::parseModelStepLengths(
      args.str("step-lengths", "searched"), "model solve: --step-lengths");
  const std::string out = args.str("out", "");
  const bool as_json = args.flag("json");
  args.finish();
  if (!(o.max_seconds >= 0) || o.max_evaluations < 0)
    throw InputError("model solve: --budget-s and --max-evals must be >= 0");

  const ConfiguratorResult r = ModelBasedConfigurator(model, o).solve(action, commanded, z, w);
  if (!out.empty()) {
    writeReportFile(out, model.config().behavior.toPresetYaml(r.behavior));
  }
  if (as_json) {
    json b = json::object();
    for (int i : model.adaptable()) b[control::paramInfo()[i].name] = r.behavior[i];
    json t = json::object();
    for (int f = 0; f < kPerformanceSize; ++f)
      if (std::isfinite(r.target[f])) t[performanceInfo()[f].name] = r.target[f];
    std::cout << json{{"behavior", b},
                      {"target", t},
                      {"predicted", performanceJson(r.predicted)},
                      {"cost", r.cost.total},
                      {"error_cost", r.cost.error},
                      {"uncertainty_cost", r.cost.uncertainty},
                      {"variance", r.predicted.variance},
                      {"evaluations", r.evaluations},
                      {"stop", toString(r.stop)},
                      {"converged", r.converged},
                      {"seconds", r.seconds}}
                     .dump(2)
              << "\n";
    return 0;
  }
  std::cout << "adaptable parameters (" << toString(o.optimizer) << ", "
            << (o.use_uncertainty ? "eq. 6.5" : "eq. 6.1") << "):\n";
  for (int i : model.adaptable())
    std::cout << "  " << std::left << std::setw(16) << control::paramInfo()[i].name << std::right
              << std::setprecision(5) << r.behavior[i] << " " << control::paramInfo()[i].unit
              << "\n";
  std::cout << "predicted performance at the solution:\n";
  printPrediction(r.predicted);
  std::cout << "cost " << r.cost.total << " = error " << r.cost.error << " + uncertainty "
            << r.cost.uncertainty << "; " << r.evaluations << " evaluations in " << r.seconds
            << " s, stop: " << toString(r.stop) << (r.converged ? " (converged)" : " (budget)")
            << "\n";
  if (!out.empty()) std::cout << "wrote " << out << "\n";
  return 0;
}

int cmdModel(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0].rfind("--", 0) == 0)
    throw InputError("model: missing subcommand (train, predict, slice, solve)");
  const std::string sub = argv[0];
  Args args(std::vector<std::string>(argv.begin() + 1, argv.end()), "model " + sub);
  if (!args.positional().empty())
    throw InputError("model " + sub + ": unexpected argument '" + args.positional().front() + "'");
  if (sub == "train") return modelTrain(args);
  if (sub == "predict") return modelPredict(args);
  if (sub == "slice") return modelSlice(args);
  if (sub == "solve") return modelSolve(args);
  throw InputError("model: unknown subcommand '" + sub + "' (train, predict, slice, solve)");
}

}  // namespace

EBBA_COMMAND("model", "performance model (SOGPR): train, predict, slice, solve (thesis 6)", kUsage,
             cmdModel);

}  // namespace ebba::app
