// `ebba cbr rank`: the case-based behavior configurator as an expert system (thesis 5.2): the
// ranked cases of a behavior library for a desired action, state context and prioritization,
// with their similarities, counters, means and variances, and the k-NN merged behavior.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "adaptation/case_base.h"
#include "adaptation/case_based_configurator.h"
#include "app/cli/cli.h"
#include "core/input_error.h"
#include "core/number_text.h"

namespace ebba::app {
namespace {

using namespace ebba::adaptation;
using nlohmann::json;

const char* kUsage =
    "ebba cbr rank --library FILE [OPTIONS]   rank the cases of a behavior library (thesis 5.2)\n"
    "  --setup S          the setup whose experiences are used (default: the one in use)\n"
    "  --action A         default: the library's first action\n"
    "  --target LIST      commanded targets, e.g. velocity_x=0.1,velocity_rot=0; commanded\n"
    "                     features not listed take no part; meta targets (ssm, power...) are\n"
    "                     the best limits and cannot be commanded\n"
    "  --context LIST     state context z, e.g. slope_x=0,slope_y=0,obstacle_height=0,roughness=0\n"
    "                     (features not listed: 0)\n"
    "  --prio P           a preset (path_following, efficiency, stability, vibration, accuracy,\n"
    "                     scores) or a YAML file `feature: weight` (default path_following)\n"
    "  --k K              cases merged by eq. 5.7 (default 3)\n"
    "  --context-exponent G   s_c = s_a s_z^G (default: the library's, set by kb standard;\n"
    "                     else 1, eq. 5.2)\n"
    "  --top N            ranked cases shown (default 10, 0: all)\n"
    "  --bins N           context bins per feature (default 10)\n"
    "  --max-counter N    forgetting: counter limit of a context evaluation (default 0: none)\n"
    "  --min-evaluations N  evaluations a context evaluation needs to be used (default 1)\n"
    "  --json             machine-readable output\n"
    "example:\n"
    "  ebba cbr rank --library full.ebba --target velocity_x=0.1,velocity_rot=0 \\\n"
    "      --context slope_x=10,roughness=20 --prio efficiency --k 5";

template <std::size_t N>
std::string namesOf(const std::array<FeatureInfo, N>& info) {
  std::string s;
  for (const auto& f : info) s += (s.empty() ? "" : ", ") + std::string(f.name);
  return s;
}

// "name=value,name=value" -> (index, value) pairs; unknown names are InputErrors.
template <std::size_t N>
std::vector<std::pair<int, double>> parseAssignments(const std::string& text, const char* option,
                                                     const std::array<FeatureInfo, N>& info,
                                                     int (*index)(const std::string&)) {
  std::vector<std::pair<int, double>> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, end - pos);
    pos = end + 1;
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) {
      throw InputError(std::string("cbr rank: --") + option + ": expected name=value, not '" +
                       item + "'");
    }
    const std::string name = item.substr(0, eq), value = item.substr(eq + 1);
    const int i = index(name);
    if (i < 0) {
      throw InputError(std::string("cbr rank: --") + option + ": unknown feature '" + name +
                       "' (features: " + namesOf(info) + ")");
    }
    for (const auto& [j, v] : out) {
      if (j == i)
        throw InputError(std::string("cbr rank: --") + option + ": '" + name + "' given twice");
    }
    const auto parsed = parseDouble(value);
    if (!parsed) {
      throw InputError(std::string("cbr rank: --") + option + ": " + name + ": '" + value +
                       "' is not a number");
    }
    const double v = *parsed;
    if (!std::isfinite(v)) {
      throw InputError(std::string("cbr rank: --") + option + ": " + name + " must be finite");
    }
    out.emplace_back(i, v);
  }
  return out;
}

std::string resolveSetup(const BehaviorLibrary& lib, std::string setup) {
  if (!setup.empty()) {
    if (!lib.config().findSetup(setup)) {
      std::string names;
      for (const auto& s : lib.config().setups) names += (names.empty() ? "" : ", ") + s.name;
      throw InputError(
          lib.path(), 0,
          "--setup: unknown setup '" + setup + "' (the library declares " + names + ")");
    }
    return setup;
  }
  const auto used = lib.setupsInUse();
  if (used.size() > 1) {
    std::string names;
    for (const auto& s : used) names += (names.empty() ? "" : ", ") + s;
    throw InputError(lib.path(), 0,
                     "the library holds experiences of the setups " + names +
                         ", which never mix: choose one with --setup");
  }
  return used.empty() ? lib.config().setups.front().name : used.front();
}

json perfJson(const Performance& p) {
  json j = json::object();
  for (int i = 0; i < kPerformanceSize; ++i) {
    j[performanceInfo()[i].name] = std::isfinite(p[i]) ? json(p[i]) : json(nullptr);
  }
  return j;
}

json contextJson(const Context& z) {
  json j = json::object();
  for (int f = 0; f < kContextSize; ++f) j[contextInfo()[f].name] = z[f];
  return j;
}

json behaviorJson(const control::Behavior& b) {
  json j = json::object();
  for (int i = 0; i < control::kBehaviorSize; ++i) j[control::paramInfo()[i].name] = b[i];
  return j;
}

// The parameters where b differs from the defaults, "name=value ...".
std::string changedParams(const LibraryConfig& c, const control::Behavior& b) {
  const control::Behavior def = c.behavior.defaults();
  std::string s;
  char buf[96];
  for (int i = 0; i < control::kBehaviorSize; ++i) {
    if (b[i] == def[i]) continue;
    std::snprintf(buf, sizeof buf, "%s%s=%.4g", s.empty() ? "" : " ", control::paramInfo()[i].name,
                  b[i]);
    s += buf;
  }
  return s.empty() ? "(the defaults)" : s;
}

struct Row {
  const ControllerRanking* controller;
  RankedCase r;
};

// What `cbr rank` was asked (parse), what it found (compute), and how it shows it (render).
struct RankRequest {
  std::string path, setup_option, action_name, prio;
  Performance commanded;
  Context z{};
  CaseBasedConfiguratorOptions opt;
  std::optional<double> context_exponent;  // none: the library's
  long long top = 10;
  bool as_json = false;
  std::string target_text;
};

struct RankResult {
  explicit RankResult(BehaviorLibrary l) : lib(std::move(l)) {}
  BehaviorLibrary lib;
  std::string setup;
  const ActionConfig* action = nullptr;
  Prioritization prio;
  std::optional<CaseBasedConfigurator> cbr;  // owns the case bases the rankings point into
  Inference inf;
  std::vector<ControllerRanking> rankings;
  CaseQuery q;
  std::vector<Row> rows;  // all controllers' cases in one ranking, the best s_c first
  double build_ms = 0.0, infer_ms = 0.0;
};

RankRequest parseRank(Args& args) {
  RankRequest r;
  r.path = args.required("library");
  r.setup_option = args.str("setup", "");
  r.action_name = args.str("action", "");
  r.target_text = args.str("target", "");
  for (const auto& [f, v] :
       parseAssignments(args.str("context", ""), "context", contextInfo(), &contextIndex)) {
    r.z[f] = v;
  }
  r.prio = args.str("prio", "path_following");
  r.opt.k = static_cast<int>(args.integer("k", 3, 1, 100000));
  if (args.has("context-exponent")) {
    r.context_exponent = args.num("context-exponent", kEq52ContextExponent, kEq52ContextExponent,
                                  kMaxContextExponent);
  }
  r.top = args.integer("top", 10, 0, 1000000000LL);
  const long long bins = args.integer("bins", 10, 1, 65535);
  r.opt.case_base.max_counter = static_cast<int>(args.integer("max-counter", 0, 0, 1000000000LL));
  r.opt.case_base.min_evaluations =
      static_cast<int>(args.integer("min-evaluations", 1, 1, 1000000000LL));
  r.as_json = args.flag("json");
  args.finish();
  r.opt.case_base.bins.fill(static_cast<int>(bins));
  return r;
}

// The commanded targets of --target: each a commanded target of the action (InputError naming
// the feature otherwise).
Performance commandedOf(const RankRequest& r, const ActionConfig& action) {
  Performance commanded;
  commanded.fill(std::numeric_limits<double>::quiet_NaN());
  for (const auto& [i, v] :
       parseAssignments(r.target_text, "target", performanceInfo(), &performanceIndex)) {
    const TargetKind kind = action.targets[i];
    const std::string name = performanceInfo()[i].name;
    if (kind == TargetKind::None) {
      throw InputError("cbr rank: --target: " + name + " is not a target of action '" +
                       action.name + "'");
    }
    if (kind != TargetKind::Commanded) {
      throw InputError("cbr rank: --target: " + name + " is a meta target of action '" +
                       action.name + "' (" + targetKindName(kind) +
                       "): its target is the best limit and cannot be commanded");
    }
    commanded[i] = v;
  }
  return commanded;
}

std::unique_ptr<RankResult> computeRank(RankRequest& req) {
  auto res = std::make_unique<RankResult>(BehaviorLibrary::open(req.path));
  RankResult& o = *res;
  const LibraryConfig& config = o.lib.config();
  o.setup = resolveSetup(o.lib, req.setup_option);
  if (req.action_name.empty()) req.action_name = config.actions.front().name;
  o.action = config.findAction(req.action_name);
  if (!o.action) {
    std::string names;
    for (const auto& a : config.actions) names += (names.empty() ? "" : ", ") + a.name;
    throw InputError(
        req.path, 0,
        "--action: unknown action '" + req.action_name + "' (the library declares " + names + ")");
  }
  req.commanded = commandedOf(req, *o.action);
  // As `ebba run`: the library's own exponent unless --context-exponent gives one.
  req.opt.context_exponent =
      req.context_exponent ? *req.context_exponent : o.lib.effectiveContextExponent();
  o.prio = Prioritization::presetOrFile(req.prio);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  o.cbr.emplace(CaseBasedConfigurator::fromLibrary(o.lib, o.setup, req.opt));
  const auto t1 = Clock::now();
  o.inf = o.cbr->infer(req.action_name, req.commanded, req.z, o.prio);
  const auto t2 = Clock::now();
  o.rankings =
      o.cbr->rank(req.action_name, req.commanded, req.z, o.prio, static_cast<std::size_t>(req.top));
  o.q = o.cbr->query(req.action_name, req.commanded, req.z, o.prio);
  o.build_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  o.infer_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  for (const auto& cr : o.rankings) {
    for (const auto& r : cr.ranking) o.rows.push_back({&cr, r});
  }
  std::stable_sort(o.rows.begin(), o.rows.end(),
                   [](const Row& a, const Row& b) { return a.r.s_c > b.r.s_c; });
  if (req.top > 0 && o.rows.size() > static_cast<std::size_t>(req.top)) o.rows.resize(req.top);
  return res;
}

void renderRankJson(const RankRequest& req, const RankResult& o) {
  json out = {
      {"library", req.path},
      {"robot", o.lib.robot()},
      {"setup", o.setup},
      {"action", req.action_name},
      {"target", perfJson(o.q.a)},
      {"context", contextJson(req.z)},
      {"prioritization",
       {{"name", o.prio.name}, {"w", perfJson(o.prio.w)}, {"w_z", contextJson(o.prio.w_z)}}},
      {"k", req.opt.k},
      {"context_exponent", req.opt.context_exponent},
      {"build_ms", o.build_ms},
      {"infer_ms", o.infer_ms},
      {"case_bases", json::array()},
      {"ranking", json::array()}};
  for (const auto& cr : o.rankings) {
    out["case_bases"].push_back({{"motion_controller", cr.motion_controller},
                                 {"cases", cr.case_base->caseCount()},
                                 {"context_evaluations", cr.case_base->contextEvaluationCount()},
                                 {"experiences", cr.case_base->experienceCount()}});
  }
  int n = 0;
  for (const auto& row : o.rows) {
    const CaseBase& cb = *row.controller->case_base;
    const Case& c = cb.at(row.r.case_index);
    const ContextEvaluation& e = cb.evaluation(row.r.evaluation);
    out["ranking"].push_back({{"rank", ++n},
                              {"motion_controller", row.controller->motion_controller},
                              {"case", row.r.case_index},
                              {"s_c", row.r.s_c},
                              {"s_a", row.r.s_a},
                              {"s_z", row.r.s_z},
                              {"counter", e.counter},
                              {"evaluations", e.evaluations},
                              {"case_evaluations", c.evaluations},
                              {"case_contexts", c.contexts},
                              {"z_e", contextJson(cb.binCenters(e.bin))},
                              {"behavior", behaviorJson(c.b)},
                              {"mean", perfJson(e.mean)},
                              {"variance", perfJson(e.variances())}});
  }
  out["inference"] = {{"motion_controller", o.inf.motion_controller},
                      {"is_default", o.inf.is_default},
                      {"note", o.inf.note},
                      {"s_c", o.inf.s_c},
                      {"k", o.inf.k},
                      {"behavior", behaviorJson(o.inf.behavior)},
                      {"expected", perfJson(o.inf.expected)}};
  std::cout << out.dump(2) << "\n";
}

void renderRankText(const RankRequest& req, const RankResult& o) {
  const LibraryConfig& config = o.lib.config();
  std::printf("library %s (robot %s), setup %s, action %s\n", req.path.c_str(),
              o.lib.robot().c_str(), o.setup.c_str(), req.action_name.c_str());
  for (const auto& cr : o.rankings) {
    std::printf("  case base %-10s %8zu cases %8zu context evaluations %9lld experiences\n",
                cr.motion_controller.c_str(), cr.case_base->caseCount(),
                cr.case_base->contextEvaluationCount(),
                static_cast<long long>(cr.case_base->experienceCount()));
  }
  std::printf("  built in %.1f ms; inference (rank + merge) %.2f ms\n", o.build_ms, o.infer_ms);
  std::printf("%-14s %12s %12s %12s\n", "feature", "target a", "weight w", "");
  for (int i = 0; i < kPerformanceSize; ++i) {
    const TargetKind kind = o.action->targets[i];
    const char* note = kind == TargetKind::Commanded
                           ? (std::isnan(o.q.a[i]) ? "not commanded" : "commanded")
                           : targetKindName(kind);
    std::printf("%-14s %12.4g %12.4g   %s\n", performanceInfo()[i].name, o.q.a[i], o.prio.w[i],
                note);
  }
  for (int f = 0; f < kContextSize; ++f) {
    std::printf("%-14s %12.4g %12.4g   state context (z, w_z)\n", contextInfo()[f].name, req.z[f],
                o.prio.w_z[f]);
  }
  std::printf("prioritization %s\n\n", o.prio.name.c_str());
  if (o.rows.empty()) std::printf("(no usable case)\n");
  int n = 0;
  for (const auto& row : o.rows) {
    const CaseBase& cb = *row.controller->case_base;
    const Case& c = cb.at(row.r.case_index);
    const ContextEvaluation& e = cb.evaluation(row.r.evaluation);
    const Context ze = cb.binCenters(e.bin);
    std::printf(
        "#%-3d %-10s case %-6d s_c %.4f  s_a %.4f  s_z %.4f  counter %d (%lld evaluations; case: "
        "%lld in %d contexts)\n",
        ++n, row.controller->motion_controller.c_str(), row.r.case_index, row.r.s_c, row.r.s_a,
        row.r.s_z, e.counter, static_cast<long long>(e.evaluations),
        static_cast<long long>(c.evaluations), c.contexts);
    std::printf("     z_e");
    for (int f = 0; f < kContextSize; ++f) std::printf(" %s=%.4g", contextInfo()[f].name, ze[f]);
    std::printf("\n     b   %s\n", changedParams(config, c.b).c_str());
    std::printf("     %-9s", "");
    for (const auto& p : performanceInfo()) std::printf(" %12s", p.name);
    std::printf("\n     %-9s", "mean");
    for (double v : e.mean) std::printf(" %12.4g", v);
    std::printf("\n     %-9s", "variance");
    for (double v : e.variances()) std::printf(" %12.4g", v);
    std::printf("\n");
  }
  std::printf("\nmerged behavior (eq. 5.7, K = %d, context exponent %g): %s\n", req.opt.k,
              req.opt.context_exponent, o.inf.note.c_str());
  const control::Behavior def = config.behavior.defaults();
  std::printf("  %-16s %10s %10s %-8s\n", "parameter", "value", "default", "unit");
  for (int i = 0; i < control::kBehaviorSize; ++i) {
    std::printf("  %-16s %10.4g %10.4g %-8s%s%s\n", control::paramInfo()[i].name, o.inf.behavior[i],
                def[i], control::paramInfo()[i].unit, config.adaptable[i] ? "" : " (fixed)",
                o.inf.behavior[i] != def[i] ? " *" : "");
  }
  std::printf("expected performance:");
  for (int i = 0; i < kPerformanceSize; ++i) {
    std::printf(" %s=%.4g", performanceInfo()[i].name, o.inf.expected[i]);
  }
  std::printf("\n");
}

int cbrRank(Args& args) {
  RankRequest req = parseRank(args);
  const std::unique_ptr<RankResult> res = computeRank(req);
  if (req.as_json) {
    renderRankJson(req, *res);
  } else {
    renderRankText(req, *res);
  }
  return 0;
}

int cmdCbr(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0].rfind("--", 0) == 0) {
    throw InputError("cbr: missing subcommand (rank)");
  }
  const std::string sub = argv[0];
  Args args(std::vector<std::string>(argv.begin() + 1, argv.end()), "cbr " + sub);
  if (!args.positional().empty()) {
    throw InputError("cbr " + sub + ": unexpected argument '" + args.positional().front() + "'");
  }
  if (sub == "rank") return cbrRank(args);
  throw InputError("cbr: unknown subcommand '" + sub + "' (rank)");
}

}  // namespace

EBBA_COMMAND("cbr", "case-based behavior configurator: rank the cases of a library (thesis 5.2)",
             kUsage, cmdCbr);

}  // namespace ebba::app
