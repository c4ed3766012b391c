// `ebba experiment run cbr-vs-model` (thesis chapter 7, figs 7.1 - 7.4): the quadruped on
// flat ground follows the velocity profile of 7.1 (0.025 m/s up to 0.15 m/s and back, each
// command 10 s, heading corrected by eq. 7.1), driven by the case-based and by the model-based
// configurator, first from the given knowledge base, then after 1 and after N training runs
// (quick 5, full 30 as the thesis): runs with learning on whose experiences are stored into a
// copy of the library, one chain per configurator. Per command interval: the distance to the
// theoretical position, the mean epd and vibration, and the gait applied (fig 7.4).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include "adaptation/knowledge_base.h"
#include "app/station/experiment_util.h"
#include "app/station/session.h"
#include "app/station/velocity_profile.h"
#include "core/input_error.h"
#include "core/number_text.h"
#include "core/resources.h"

namespace ebba::app::experiment_util {
namespace {

namespace fs = std::filesystem;

// One run of the profile. With `library_out`, learning is on: the run starts from a copy of
// `library`, stores and learns its experiences (thesis 7.1's training runs), and the copy
// becomes `library_out` once the run is over and the library closed.
nlohmann::json runProfile(const nlohmann::json& in) {
  const std::string source = in.at("library"), out = in.at("library_out");
  requireMadeLibrary(source);
  const bool learn = !out.empty();
  std::optional<LibraryCopy> copy;
  if (learn) copy.emplace(source, out);
  const std::string lib = learn ? copy->path() : source;
  nlohmann::json result;
  {
    SessionOptions so;
    so.station.sim.seed = in.at("seed").get<std::uint64_t>();
    so.library = lib;
    so.create_library = false;
    so.store_runs = false;
    so.recording = learn;
    so.recorder.operator_name = learn ? "training" : "autonomous";
    so.recorder.setup = "sim";
    so.recorder.selection = adaptation::Selection::Auto;
    so.autonomous.learn = learn;
    so.autonomous.k = in.at("k").get<int>();
    so.autonomous.model_posterior = adaptation::parseSogprPosterior(
        in.at("model_posterior").get<std::string>(), "cbr-vs-model: model_posterior");
    so.autonomous.context_exponent = in.at("context_exponent").get<double>();
    so.autonomous.merge =
        adaptation::parseMergeRule(in.at("merge").get<std::string>(), "cbr-vs-model: merge");
    so.mode = in.at("mode") == "model" ? Mode::ModelBased : Mode::CaseBased;
    Session session(loadScenario(in.at("robot"), in.at("track")), so);
    Station& station = session.station();
    const VelocityProfile profile = VelocityProfile::load(in.at("profile"));
    ProfileDriver driver(profile, station);
    station.addExperienceListener(
        [&driver](Station&, const adaptation::Experience& e) { driver.experience(e); });
    const Session::DriveResult res =
        session.drive(std::min(profile.duration_s, in.at("max_time_s").get<double>()), false,
                      [&driver](Session& s) { driver.update(s.station()); });
    if (res.diverged) {
      return {{"error", "the physics diverged at t = " + formatDouble(station.time()) + " s"}};
    }
    result = {{"steps", driver.report(station)},
              {"falls", session.scorer().scores().failures},  // tip-overs and leaving bounds
              {"experiences_recorded", session.view()->recorded}};
  }
  if (copy) copy->commit();
  return result;
}

std::string profileSummary(const nlohmann::json& r) {
  double err = 0.0;
  for (const auto& s : r.at("steps")) err += s.at("position_error_m").get<double>();
  const size_t n = std::max<size_t>(r.at("steps").size(), 1);
  return "mean position error " + fmt2(err / static_cast<double>(n)) + " m, " +
         std::to_string(r.at("falls").get<int>()) + " falls, " +
         std::to_string(r.at("experiences_recorded").get<long long>()) + " stored";
}

// The per-run figures of one (configurator, condition).
struct Condition {
  std::vector<double> mean_error, end_error, epd, vibration, peak_vx;
  int falls = 0, runs = 0;
  // Per command interval (index), over the seeds.
  std::map<size_t, std::vector<double>> vx, error, phase_shift, t_cycle;
  std::vector<double> at_s, commanded;
};

double meanOf(const std::vector<double>& v) {
  double s = 0.0;
  int n = 0;
  for (double x : v) {
    if (std::isfinite(x)) {
      s += x;
      ++n;
    }
  }
  return n ? s / n : kNaN;
}

void addRun(Condition& c, const nlohmann::json& res) {
  const auto& steps = res.at("steps");
  std::vector<double> err, epd, vib;
  double peak = 0.0;
  for (size_t i = 0; i < steps.size(); ++i) {
    const auto& s = steps[i];
    const double e = s.at("position_error_m").get<double>(), v = s.at("actual_vx").get<double>();
    err.push_back(e);
    peak = std::max(peak, v);
    if (!s.at("mean_epd").is_null()) epd.push_back(s.at("mean_epd").get<double>());
    if (!s.at("mean_vibration").is_null()) vib.push_back(s.at("mean_vibration").get<double>());
    c.vx[i].push_back(v);
    c.error[i].push_back(e);
    c.phase_shift[i].push_back(s.at("behavior").at("phase_shift").get<double>());
    c.t_cycle[i].push_back(s.at("behavior").at("t_cycle").get<double>());
    if (c.at_s.size() <= i) {
      c.at_s.push_back(s.at("at_s").get<double>());
      c.commanded.push_back(s.at("commanded_vx").get<double>());
    }
  }
  c.mean_error.push_back(meanOf(err));
  c.end_error.push_back(err.empty() ? kNaN : err.back());
  c.epd.push_back(meanOf(epd));
  c.vibration.push_back(meanOf(vib));
  c.peak_vx.push_back(peak);
  c.falls += res.at("falls").get<int>();
  ++c.runs;
}

double range(const std::vector<double>& v) {
  return quantile(v, 1.0) - quantile(v, 0.0);
}

class CbrVsModel : public Experiment {
 public:
  const char* name() const override { return "cbr-vs-model"; }
  const char* section() const override { return "chapter 7, figs 7.1 - 7.4"; }
  const char* summary() const override {
    return "the quadruped on chapter 7's velocity profile, case-based against model-based, "
           "before and after training runs (chapter 7, figs 7.1 - 7.4)";
  }

  ExperimentReport run(const ExperimentRequest& r, ExperimentHarness& h) const override {
    requireLibrary(*this, r);
    if (r.out.empty()) throw InputError("experiment run cbr-vs-model: --out is required");
    const int seeds = seedsFor(r, 2, 5);
    const int trainN = r.scale == ExperimentScale::Quick ? 5 : 30;
    const std::string libs = (fs::path(r.out) / "cbr-vs-model.libs").string();
    fs::create_directories(libs);
    auto trained = [&](const std::string& mode, int t) {
      return t == 0 ? r.library : libs + "/" + mode + "-train-" + std::to_string(t) + ".ebba";
    };
    const std::vector<std::string> modes{"cbr", "model"};
    const std::vector<int> evalAfter{0, 1, trainN};
    const std::string robot = r.robot.empty() ? "quadruped" : r.robot;
    const double contextExponent = libraryContextExponent(r.library);
    auto job = [&](const std::string& mode, int after, int seed, bool train) {
      nlohmann::json in = {
          {"robot", robot},
          {"track", r.track.empty()
                        ? (fs::path(resourceRoot()) / "experiments" / "flat_straight.yaml").string()
                        : r.track},
          {"profile", (fs::path(resourceRoot()) / "profiles" / "chapter7.yaml").string()},
          {"mode", mode},
          {"k", 3},  // 7.1: "K = 3"
          // Stored with the run: `ebba run --model-posterior`'s default.
          {"model_posterior", adaptation::toString(AutonomousOptions{}.model_posterior)},
          {"context_exponent", contextExponent},                       // the knowledge base's
          {"merge", adaptation::toString(AutonomousOptions{}.merge)},  // `ebba run --merge`'s
          {"seed", seed},
          {"max_time_s", maxTime(r, 110.0)},  // the profile's 110 s unless shorter
          {"after_training_runs", after},     // of the library the run starts from
          {"library", trained(mode, after)},
          {"library_out", train ? trained(mode, after + 1) : ""}};
      addWalkingController(in);
      const std::string key =
          train ? mode + "-train-" + std::to_string(after + 1)
                : mode + "-after-" + std::to_string(after) + "-seed" + std::to_string(seed);
      return ExperimentJob{key, in, key};
    };
    // Training step t (t = 1..N) per configurator runs beside the evaluations that its
    // predecessor made possible.
    std::vector<ExperimentJob> all;
    std::map<std::string, nlohmann::json> results;
    for (int t = 0; t <= trainN; ++t) {
      std::vector<ExperimentJob> batch;
      for (const std::string& m : modes) {
        if (t < trainN) batch.push_back(job(m, t, 100 + t + 1, true));
        if (std::find(evalAfter.begin(), evalAfter.end(), t) != evalAfter.end()) {
          for (int s = 1; s <= seeds; ++s) batch.push_back(job(m, t, s, false));
        }
      }
      const auto res = h.run(batch, runProfile, profileSummary);
      if (h.interrupted()) return interruptedReport();
      results.insert(res.begin(), res.end());
      all.insert(all.end(), batch.begin(), batch.end());
      // A failed training run ends its chain: the later ones would find no library.
      for (const auto& b : batch) {
        if (b.input.at("library_out") != "" && results.at(b.key).contains("error")) t = trainN;
      }
    }
    return report(r, seeds, trainN, all, results);
  }

 private:
  ExperimentReport report(const ExperimentRequest& r, int seeds, int trainN,
                          const std::vector<ExperimentJob>& all,
                          const std::map<std::string, nlohmann::json>& results) const {
    ExperimentReport rep;
    std::map<std::pair<std::string, int>, Condition> conds;
    std::map<std::string, std::vector<double>> storedPerTraining;
    nlohmann::json runs = nlohmann::json::array();
    rep.csv_header = {
        "mode",           "phase",  "after_training_runs",   "seed",        "ok",
        "falls",          "stored", "mean_position_error_m", "end_error_m", "mean_epd",
        "mean_vibration", "peak_vx"};
    for (const ExperimentJob& j : all) {
      const nlohmann::json& res = results.at(j.key);
      const std::string mode = j.input.at("mode");
      const bool train = j.input.at("library_out") != "";
      const int after = j.input.at("after_training_runs").get<int>();
      runs.push_back({{"mode", mode},
                      {"phase", train ? "training" : "evaluation"},
                      {"after_training_runs", after},
                      {"input", j.input},
                      {"result", res}});
      std::vector<std::string> row = {mode, train ? "training" : "evaluation",
                                      std::to_string(after),
                                      std::to_string(j.input.at("seed").get<int>())};
      if (res.contains("error")) {
        ++rep.failed;
        row.push_back("0");
        rep.csv_rows.push_back(row);
        continue;
      }
      Condition one;
      addRun(one, res);
      row.insert(row.end(), {"1", std::to_string(one.falls),
                             std::to_string(res.at("experiences_recorded").get<long long>()),
                             formatDouble(one.mean_error[0], 4), formatDouble(one.end_error[0], 4),
                             formatDouble(one.epd[0], 4), formatDouble(one.vibration[0], 4),
                             formatDouble(one.peak_vx[0], 4)});
      rep.csv_rows.push_back(row);
      if (train) {
        storedPerTraining[mode].push_back(
            static_cast<double>(res.at("experiences_recorded").get<long long>()));
      } else {
        addRun(conds[{mode, after}], res);
      }
    }
    const Findings f = findings(conds, trainN);
    rep.json = {{"experiment", name()}, {"section", section()}, {"scale", scaleName(r.scale)},
                {"library", r.library}, {"seeds", seeds},       {"training_runs", trainN},
                {"runs", runs},         {"findings", f.json},   {"finding_holds", f.holds}};
    rep.markdown = markdown(r, seeds, trainN, conds, storedPerTraining, f);
    charts(rep, conds, trainN);
    return rep;
  }

  struct Findings {
    bool finer = false, reliable = false, trot = false, holds = false;
    nlohmann::json json;
    std::string text;
  };

  // Chapter 7's three findings, each from the numbers.
  static Findings findings(const std::map<std::pair<std::string, int>, Condition>& conds,
                           int trainN) {
    Findings f;
    const auto cbr = conds.find({"cbr", trainN}), model = conds.find({"model", trainN});
    if (cbr == conds.end() || model == conds.end()) {
      f.text = "not measured (a condition has no finished run)";
      return f;
    }
    const Condition &c = cbr->second, &m = model->second;
    const double ec = quantile(c.mean_error, 0.5), em = quantile(m.mean_error, 0.5);
    f.finer = em < ec;
    f.reliable = c.falls <= m.falls && range(c.mean_error) <= range(m.mean_error);
    // Walk towards trot: phase_shift lower (0.2 trot, 1.0 walk) at the top speed than at the
    // slowest, for either configurator (the thesis' model-based one trots, its case-based one
    // stays a walk; the text says which).
    auto phaseAt = [](const Condition& k, bool top) {
      size_t best = 0;
      for (size_t i = 0; i < k.commanded.size(); ++i) {
        if (top ? k.commanded[i] > k.commanded[best] : k.commanded[i] < k.commanded[best]) best = i;
      }
      return k.phase_shift.count(best) ? quantile(k.phase_shift.at(best), 0.5) : kNaN;
    };
    const double mSlow = phaseAt(m, false), mTop = phaseAt(m, true);
    const double cSlow = phaseAt(c, false), cTop = phaseAt(c, true);
    f.trot = mTop < mSlow || cTop < cSlow;
    f.holds = f.finer && f.reliable && f.trot;
    std::ostringstream t;
    t << "after " << trainN << " training runs the model-based configurator's median mean "
      << "position error is " << fmt2(em) << " m against the case-based " << fmt2(ec)
      << " m (finer: " << (f.finer ? "yes" : "no") << "); failures " << m.falls << " against "
      << c.falls << ", spread of the error over the seeds " << fmt2(range(m.mean_error))
      << " against " << fmt2(range(c.mean_error))
      << " m (case-based more reliable: " << (f.reliable ? "yes" : "no")
      << "); median phase_shift at the slowest and the top "
      << "speed: model-based " << fmt2(mSlow) << " -> " << fmt2(mTop) << ", case-based "
      << fmt2(cSlow) << " -> " << fmt2(cTop) << " (towards a trot: "
      << (mTop < mSlow && cTop < cSlow ? "both"
          : mTop < mSlow               ? "the model-based one"
          : cTop < cSlow               ? "the case-based one"
                                       : "no")
      << ")";
    f.text = t.str();
    f.json = {{"model_tracks_finer", f.finer},
              {"cbr_more_reliable", f.reliable},
              {"walk_to_trot", f.trot},
              {"median_mean_position_error_m", {{"cbr", ec}, {"model", em}}},
              {"falls", {{"cbr", c.falls}, {"model", m.falls}}},
              {"phase_shift_slowest_top", {{"cbr", {cSlow, cTop}}, {"model", {mSlow, mTop}}}}};
    return f;
  }

  std::string markdown(const ExperimentRequest& r, int seeds, int trainN,
                       const std::map<std::pair<std::string, int>, Condition>& conds,
                       const std::map<std::string, std::vector<double>>& stored,
                       const Findings& f) const {
    std::ostringstream md;
    md << "# cbr-vs-model: the quadruped on chapter 7's velocity profile (thesis " << section()
       << ")\n\n"
       << "Flat ground, velocity_x 0.025 m/s up to 0.15 m/s and back in 0.025 m/s steps of 10 s "
          "(resources/profiles/chapter7.yaml, heading correction of eq. 7.1), K = 3, library "
       << r.library << ", scale " << scaleName(r.scale) << ": evaluations at seeds 1.." << seeds
       << " from the library as given and after 1 and " << trainN
       << " training runs (learning on, one chain per configurator). Median [min, max] over the "
          "seeds.\n\n"
       << "| configurator | training runs | mean position error (m) | error at the end (m) | "
          "mean epd (Wh/m) | mean vibration | peak vx (m/s) | failures |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (const auto& [key, c] : conds) {
      md << "| " << key.first << " | " << key.second << " | " << medianRange2(c.mean_error) << " | "
         << medianRange2(c.end_error) << " | " << medianRange2(c.epd) << " | "
         << medianRange2(c.vibration) << " | " << medianRange3(c.peak_vx) << " | " << c.falls
         << " in " << c.runs << " runs |\n";
    }
    md << "\nExperiences stored per training run:";
    for (const auto& [mode, v] : stored) md << " " << mode << " " << medianRange(v) << ";";
    md << "\n\nGait after " << trainN
       << " training runs (fig 7.4), median over the seeds per command interval:\n\n"
       << "| command (m/s) | cbr phase_shift | cbr t_cycle (s) | model phase_shift | model "
          "t_cycle (s) | cbr vx | model vx |\n|---|---|---|---|---|---|---|\n";
    const auto c = conds.find({"cbr", trainN}), m = conds.find({"model", trainN});
    const Condition* ref = c != conds.end() ? &c->second : m != conds.end() ? &m->second : nullptr;
    for (size_t i = 0; ref && i < ref->commanded.size(); ++i) {
      auto cell = [&](const auto& it, const std::map<size_t, std::vector<double>> Condition::*f) {
        if (it == conds.end() || !(it->second.*f).count(i)) return std::string("-");
        return fmt2(quantile((it->second.*f).at(i), 0.5));
      };
      md << "| " << formatDouble(ref->commanded[i], 3) << " | " << cell(c, &Condition::phase_shift)
         << " | " << cell(c, &Condition::t_cycle) << " | " << cell(m, &Condition::phase_shift)
         << " | " << cell(m, &Condition::t_cycle) << " | " << cell(c, &Condition::vx) << " | "
         << cell(m, &Condition::vx) << " |\n";
    }
    md << "\nThe step lengths follow the command through eq. 3.9 (`--velocity-source eq39`, "
          "EBBA's default); the configurators choose the gait and the posture.\n\n"
       << "Thesis (figs 7.1, 7.2, 7.4, qualitative): initially the case-based configurator "
          "tracks the commands precisely and the model-based one deviates strongly; after 30 "
          "training runs the model-based one improves greatly in accuracy, epd and vibration, "
          "the case-based one a little in epd and vibration; the case-based gait stays a walk "
          "(phase_shift 1) with hard changes, the model-based one changes finely and trots "
          "(lower phase_shift) at high speed, with a larger spread between repetitions.\n\n"
       << "**Finding (the model-based configurator tracks finer, the case-based one is more "
          "reliable, and the gait moves from a walk towards a trot as the speed rises): "
       << (f.holds ? "holds" : "does not hold") << "** in EBBA: " << f.text << ".\n";
    return md.str();
  }

  static std::string medianRange2(const std::vector<double>& v) {
    if (v.empty()) return "-";
    return fmt2(quantile(v, 0.5)) + " [" + fmt2(quantile(v, 0.0)) + ", " + fmt2(quantile(v, 1.0)) +
           "]";
  }
  static std::string medianRange3(const std::vector<double>& v) {
    if (v.empty()) return "-";
    return formatDouble(quantile(v, 0.5), 3) + " [" + formatDouble(quantile(v, 0.0), 3) + ", " +
           formatDouble(quantile(v, 1.0), 3) + "]";
  }

  // Fig 7.1/7.4 as lines over the command intervals: achieved velocity, position error and
  // phase_shift, the median over the seeds with a min..max band.
  static void charts(ExperimentReport& rep,
                     const std::map<std::pair<std::string, int>, Condition>& conds, int trainN) {
    auto panel = [&](const std::string& title, const std::string& y,
                     const std::map<size_t, std::vector<double>> Condition::*f,
                     const std::vector<int>& afters) {
      ExperimentChart c;
      c.kind = ExperimentChart::Kind::Line;
      c.title = title;
      c.y_label = y;
      c.x_label = "time (s), at the middle of each 10 s command";
      double top = 0.0;
      for (const auto& [key, k] : conds) {
        if (std::find(afters.begin(), afters.end(), key.second) == afters.end()) continue;
        ExperimentChart::Line l;
        l.name =
            key.first + (key.second == 0 ? ", initial" : ", after " + std::to_string(key.second));
        // One colour per configurator and condition in every panel.
        l.color = (key.first == "cbr" ? 0 : 3) + (key.second == 0 ? 0 : key.second == 1 ? 1 : 2);
        for (const auto& [i, v] : k.*f) {
          l.x.push_back(k.at_s[i] + 5.0);
          l.y.push_back(quantile(v, 0.5));
          l.lo.push_back(quantile(v, 0.0));
          l.hi.push_back(quantile(v, 1.0));
          top = std::max(top, quantile(v, 1.0));
        }
        c.lines.push_back(l);
      }
      c.y_max = niceCeil(top * 1.05);
      return c;
    };
    rep.chart = panel("Achieved forward velocity per command (chapter 7, fig 7.1)", "vx (m/s)",
                      &Condition::vx, {0, trainN});
    // The command, dashed.
    for (const auto& [key, k] : conds) {
      ExperimentChart::Line cmd;
      cmd.name = "command";
      cmd.dashed = true;
      cmd.color = 7;
      for (size_t i = 0; i < k.commanded.size(); ++i) {
        cmd.x.push_back(k.at_s[i] + 5.0);
        cmd.y.push_back(k.commanded[i]);
      }
      rep.chart.lines.push_back(cmd);
      rep.chart.y_max = std::max(rep.chart.y_max, niceCeil(0.15 * 1.05));
      break;
    }
    rep.more_panels.push_back(
        panel("Distance to the theoretical position at the end of each "
              "command (fig 7.2)",
              "position error (m)", &Condition::error, {0, trainN}));
    ExperimentChart gait = panel("Gait chosen per command after " + std::to_string(trainN) +
                                     " training runs (fig 7.4): 0.2 trot, 1.0 walk",
                                 "phase_shift", &Condition::phase_shift, {trainN});
    gait.y_min = 0.0;
    gait.y_max = 1.0;
    rep.more_panels.push_back(gait);
  }
};

}  // namespace

const Experiment& cbrVsModelExperiment() {
  static const CbrVsModel e;
  return e;
}

}  // namespace ebba::app::experiment_util
