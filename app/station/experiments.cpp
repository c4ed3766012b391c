#include "app/station/experiments.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <locale>
#include <map>
#include <optional>
#include <sstream>

#include "adaptation/prioritization.h"
#include "app/station/experiment.h"
#include "app/station/experiment_util.h"
#include "app/station/session.h"
#include "core/input_error.h"
#include "core/number_text.h"
#include "core/resources.h"
#include "core/text.h"

namespace ebba::app {

namespace {

using namespace experiment_util;

// ---- k-sweep (5.3.2, fig 5.6) ----

class KSweep : public Experiment {
 public:
  const char* name() const override { return "k-sweep"; }
  const char* section() const override { return "5.3.2, fig 5.6"; }
  const char* summary() const override {
    return "K = 1..7 for the k-NN merge of the case-based configurator, both normalizations "
           "of the thesis (5.3.2, fig 5.6)";
  }

  ExperimentReport run(const ExperimentRequest& r, ExperimentHarness& h) const override {
    requireLibrary(*this, r);
    const std::string robot = r.robot.empty() ? "hexapod" : r.robot;
    const std::string track = r.track.empty() ? "outdoor" : r.track;
    const int seeds = seedsFor(r, 2, 5);
    std::vector<ExperimentJob> jobs;
    for (int k = 1; k <= 7; ++k) {
      for (int s = 1; s <= seeds; ++s) {
        AutonomousSpec a;
        a.robot = robot;
        a.track = track;
        a.library = r.library;
        a.k = k;
        a.seed = s;
        a.max_time_s = maxTime(r, 900.0);
        jobs.push_back(
            {keyOf("k", k, s), a.json(), "K " + std::to_string(k) + " seed " + std::to_string(s)});
      }
    }
    const auto results = h.run(jobs, runAutonomous, autonomousSummary);
    ExperimentReport rep;
    rep.interrupted = h.interrupted();
    if (rep.interrupted) return rep;

    // 5.3.2: "efficiency ... [0.45, 0.9] Wh/m and stability [22, 11] deg indicating 100 % and 0 %".
    const std::array<double, 2> effT{0.45, 0.9}, stabT{22.0, 11.0};
    std::map<int, ScoreSet> standard, thesis;
    rep.csv_header = {"k",           "seed",      "ok",         "completed",
                      "failures",    "time_s",    "accuracy",   "efficiency",
                      "stability",   "overall",   "accuracy_t", "efficiency_t",
                      "stability_t", "overall_t", "wh_per_m",   "mean_dsa_deg"};
    nlohmann::json runs = nlohmann::json::array();
    for (const auto& job : jobs) {
      const nlohmann::json& res = results.at(job.key);
      const int k = job.input.at("k").get<int>(), seed = job.input.at("seed").get<int>();
      nlohmann::json run = {{"k", k}, {"seed", seed}, {"input", job.input}, {"result", res}};
      std::vector<std::string> row = {std::to_string(k), std::to_string(seed)};
      const std::optional<RunScores> scores = resultCells(res, row, rep);
      if (!scores) {
        runs.push_back(run);
        rep.csv_rows.push_back(row);
        continue;
      }
      const RunScores& s = *scores;
      const RunScores t = rescore(s, effT, stabT);
      run["scores_thesis_normalization"] = t.json();
      runs.push_back(run);
      standard[k].add(s);
      thesis[k].add(t);
      csvScores(row, t);
      row.push_back(formatDouble(s.wh_per_m, 6));
      row.push_back(formatDouble(s.mean_dsa_deg, 6));
      rep.csv_rows.push_back(row);
    }

    // The best K by median overall score under each normalization.
    // Every K whose median overall score is the best (within 0.05 points: a tie).
    auto bestK = [](const std::map<int, ScoreSet>& m) {
      double bestV = -1.0;
      for (const auto& [k, set] : m) {
        const double v = quantile(set.overall, 0.5);
        if (std::isfinite(v)) bestV = std::max(bestV, v);
      }
      std::vector<int> best;
      for (const auto& [k, set] : m) {
        if (quantile(set.overall, 0.5) >= bestV - 0.05) best.push_back(k);
      }
      return best;
    };
    auto list = [](const std::vector<int>& ks) {
      if (ks.empty()) return std::string("none");
      std::string t;
      for (size_t i = 0; i < ks.size(); ++i) t += (i ? ", " : "") + std::to_string(ks[i]);
      return t + (ks.size() > 1 ? " (tied)" : "");
    };
    const std::vector<int> kStd = bestK(standard), kThesis = bestK(thesis);
    // Holds when every best K (standard normalization) lies in 3 .. 5.
    const bool holds = !kStd.empty() && std::all_of(kStd.begin(), kStd.end(),
                                                    [](int k) { return k >= 3 && k <= 5; });
    rep.json = {{"experiment", name()},
                {"section", section()},
                {"scale", scaleName(r.scale)},
                {"robot", robot},
                {"track", track},
                {"library", r.library},
                {"seeds", seeds},
                {"normalizations",
                 {{"standard", "the robot's and the track's limits (5.3.1)"},
                  {"thesis", {{"efficiency_wh_per_m", effT}, {"stability_dsa_deg", stabT}}}}},
                {"runs", runs},
                {"best_k", {{"standard", kStd}, {"thesis", kThesis}}},
                {"finding_holds", holds}};

    std::ostringstream md;
    md << "# k-sweep: " << robot << " on " << trackTitle(track) << " (thesis " << section()
       << ")\n\n"
       << "The case-based configurator merges the K best cases (eq. 5.7); K = 1 .. 7, seeds 1.."
       << seeds << ", library " << r.library << ", scale " << scaleName(r.scale)
       << ". Median [min, max] over the seeds, in %.\n\n"
       << "| K | accuracy | efficiency | stability | overall | completed | failures | overall, "
          "thesis normalization |\n|---|---|---|---|---|---|---|---|\n";
    for (const auto& [k, s] : standard) {
      md << "| " << k << " | " << medianRange(s.accuracy) << " | " << medianRange(s.efficiency)
         << " | " << medianRange(s.stability) << " | " << medianRange(s.overall) << " | "
         << s.completed << "/" << s.runs << " | " << s.failures << " | "
         << medianRange(thesis[k].overall) << " |\n";
    }
    md << "\nThe thesis' normalization (5.3.2): efficiency 100 % at 0.45 Wh/m and 0 % at 0.9, "
          "stability 100 % at a mean dsa of 22 deg and 0 % at 11.\n\n"
       << "Thesis (fig 5.6, qualitative): K = 1 gives the lowest scores and the largest spread; "
          "merging improves stability, efficiency and accuracy up to K = 5; K = 7 degrades the "
          "position accuracy.\n\n"
       << "**Finding (K of 3 to 5 is best): " << (holds ? "holds" : "does not hold")
       << "** in EBBA: the best median overall score is at K = " << list(kStd)
       << " (standard normalization), K = " << list(kThesis) << " (the thesis').\n";
    rep.markdown = md.str();

    rep.chart.title = "Scores per K: " + robot + " on " + trackTitle(track) + " (5.3.2, fig 5.6)";
    rep.chart.x_label = "K (cases merged)";
    for (const auto& [k, s] : standard) addScores(rep.chart, "K = " + std::to_string(k), s);
    return rep;
  }
};

// ---- prioritization (5.3.3 fig 5.7, 7.2 fig 7.6) ----

class PrioritizationStudy : public Experiment {
 public:
  const char* name() const override { return "prioritization"; }
  const char* section() const override { return "5.3.3, fig 5.7; 7.2, fig 7.6"; }
  const char* summary() const override {
    return "the prioritization presets for the case-based and the model-based configurator "
           "(5.3.3 fig 5.7, 7.2 fig 7.6)";
  }

  ExperimentReport run(const ExperimentRequest& r, ExperimentHarness& h) const override {
    requireLibrary(*this, r);
    const std::string robot = r.robot.empty() ? "hexapod" : r.robot;
    // 5.3.3: "only a part of the artificial indoor obstacle course ... the random stepping
    // field and the ramp with an inclination of 35 deg".
    const std::string track =
        r.track.empty()
            ? (std::filesystem::path(resourceRoot()) / "experiments" / "indoor_field_ramp.yaml")
                  .string()
            : r.track;
    const int seeds = seedsFor(r, 2, 5);
    // The thesis' presets (Table 5.2 and its variants of 5.3.3 and 7.2), not EBBA's scores.
    const std::vector<std::string> presets = {"path_following", "efficiency", "stability",
                                              "vibration", "accuracy"};
    std::vector<ExperimentJob> jobs;
    for (const char* mode : {"cbr", "model"}) {
      for (size_t p = 0; p < presets.size(); ++p) {
        for (int s = 1; s <= seeds; ++s) {
          AutonomousSpec a;
          a.robot = robot;
          a.track = track;
          a.library = r.library;
          a.mode = mode;
          a.k = 5;  // 5.3.3: "K was set to five"
          a.prioritization = presets[p];
          a.seed = s;
          a.max_time_s = maxTime(r, 600.0);
          jobs.push_back({std::string(mode) + "-" + presets[p] + "-seed" + std::to_string(s),
                          a.json(),
                          std::string(mode) + " " + presets[p] + " seed " + std::to_string(s)});
        }
      }
    }
    const auto results = h.run(jobs, runAutonomous, autonomousSummary);
    ExperimentReport rep;
    rep.interrupted = h.interrupted();
    if (rep.interrupted) return rep;

    std::map<std::pair<std::string, std::string>, ScoreSet> sets;
    rep.csv_header = {"mode",       "prioritization", "seed",   "ok",
                      "completed",  "failures",       "time_s", "accuracy",
                      "efficiency", "stability",      "overall"};
    nlohmann::json runs = nlohmann::json::array();
    for (const auto& job : jobs) {
      const nlohmann::json& res = results.at(job.key);
      const std::string mode = job.input.at("mode"), prio = job.input.at("prioritization");
      const int seed = job.input.at("seed").get<int>();
      runs.push_back({{"mode", mode},
                      {"prioritization", prio},
                      {"seed", seed},
                      {"input", job.input},
                      {"result", res}});
      std::vector<std::string> row = {mode, prio, std::to_string(seed)};
      if (const std::optional<RunScores> s = resultCells(res, row, rep)) sets[{mode, prio}].add(*s);
      rep.csv_rows.push_back(row);
    }

    // The finding per configurator: the efficiency preset raises the efficiency score and the
    // stability preset the stability score against path_following (the reference).
    // which: 0 accuracy, 1 efficiency, 2 stability (scores), 3 Wh/m, 4 mean dsa (features).
    auto med = [&](const std::string& mode, const std::string& p, int which) {
      const auto it = sets.find({mode, p});
      if (it == sets.end()) return kNaN;
      const ScoreSet& s = it->second;
      const std::vector<double>* v[] = {&s.accuracy, &s.efficiency, &s.stability, &s.wh_per_m,
                                        &s.dsa};
      return quantile(*v[which], 0.5);
    };
    nlohmann::json findings;
    std::ostringstream md;
    md << "# Prioritization: " << robot << " on " << trackTitle(track) << " (thesis " << section()
       << ")\n\n"
       << "Each prioritization preset (`ebba cbr rank --prio`) for both configurators, K = 5, "
          "seeds 1.."
       << seeds << ", library " << r.library << ", scale " << scaleName(r.scale)
       << ". Median [min, max] over the seeds, in %.\n\n"
       << "| configurator | prioritization | accuracy | efficiency | stability | overall | "
          "completed | failures | Wh/m | mean dsa (deg) |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const char* mode : {"cbr", "model"}) {
      for (const auto& p : presets) {
        const auto it = sets.find({mode, p});
        if (it == sets.end()) continue;
        const ScoreSet& s = it->second;
        md << "| " << mode << " | " << p << " | " << medianRange(s.accuracy) << " | "
           << medianRange(s.efficiency) << " | " << medianRange(s.stability) << " | "
           << medianRange(s.overall) << " | " << s.completed << "/" << s.runs << " | " << s.failures
           << " | " << fmt2(quantile(s.wh_per_m, 0.5)) << " | " << fmt1(quantile(s.dsa, 0.5))
           << " |\n";
      }
    }
    md << "\nThesis (5.3.3, against the reference of Table 5.2): the efficiency focus raises the "
          "efficiency score by about 10 % and costs 5 % of accuracy; the stability focus raises "
          "stability by about 10 %, costs about 15 % of efficiency and 45 % of accuracy. A score "
          "held at 0 or 100 % by its limits cannot move, so EBBA judges the finding on the "
          "features behind the scores: against path_following the efficiency preset must lower "
          "the energy per metre and the stability preset raise the mean dsa.\n\n";
    bool allHold = true;
    for (const char* mode : {"cbr", "model"}) {
      const double effRef = med(mode, "path_following", 1), effP = med(mode, "efficiency", 1);
      const double stRef = med(mode, "path_following", 2), stP = med(mode, "stability", 2);
      const double whRef = med(mode, "path_following", 3), whP = med(mode, "efficiency", 3);
      const double dsaRef = med(mode, "path_following", 4), dsaP = med(mode, "stability", 4);
      const double accE = med(mode, "efficiency", 0) - med(mode, "path_following", 0);
      const double accS = med(mode, "stability", 0) - med(mode, "path_following", 0);
      const bool holds = whP < whRef && dsaP > dsaRef;
      allHold = allHold && holds;
      findings[mode] = {{"efficiency_gain", effP - effRef},
                        {"stability_gain", stP - stRef},
                        {"wh_per_m_change", whP - whRef},
                        {"mean_dsa_change_deg", dsaP - dsaRef},
                        {"accuracy_change_efficiency", accE},
                        {"accuracy_change_stability", accS},
                        {"holds", holds}};
      md << "- " << mode << ": the efficiency preset changes the energy per metre by "
         << fmt2(whP - whRef) << " Wh/m (" << fmt1(effP - effRef)
         << " points of efficiency) and the accuracy by " << fmt1(accE)
         << " points; the stability preset the mean dsa by " << fmt1(dsaP - dsaRef) << " deg ("
         << fmt1(stP - stRef) << " points of stability) and the accuracy by " << fmt1(accS)
         << " points: " << (holds ? "holds" : "does not hold") << ".\n";
    }
    md << "\n**Finding (favoring a feature raises its score at the cost of others): "
       << (allHold ? "holds" : "does not hold") << "** in EBBA for "
       << (allHold ? "both configurators" : "at least one configurator") << " (medians above).\n";
    rep.markdown = md.str();
    rep.json = {{"experiment", name()},
                {"section", section()},
                {"scale", scaleName(r.scale)},
                {"robot", robot},
                {"track", track},
                {"library", r.library},
                {"seeds", seeds},
                {"k", 5},
                {"runs", runs},
                {"findings", findings},
                {"finding_holds", allHold}};

    rep.chart.title = "Scores per prioritization: " + robot + " on " + trackTitle(track) +
                      " (5.3.3 fig 5.7, 7.2 fig 7.6)";
    rep.chart.x_label = "configurator and prioritization";
    for (const char* mode : {"cbr", "model"}) {
      for (const auto& p : presets)
        addScores(rep.chart, std::string(mode) + " " + p, sets[{mode, p}]);
    }
    return rep;
  }
};

// ---- fixed-vs-adaptive (chapter 7; the issue on adaptation that pays) ----

class FixedVsAdaptiveExperiment : public Experiment {
 public:
  const char* name() const override { return "fixed-vs-adaptive"; }
  const char* section() const override { return "chapter 7"; }
  const char* summary() const override {
    return "the default, the presets and the library's best behaviors against both "
           "configurators, on drc (quick) or every shipped course (full) (chapter 7)";
  }

  ExperimentReport run(const ExperimentRequest& r, ExperimentHarness& h) const override {
    requireLibrary(*this, r);
    // Quick: drc; full: every shipped course of the hexapod's thesis chapters.
    const std::vector<std::string> tracks =
        !r.track.empty() ? std::vector<std::string>{r.track}
        : r.scale == ExperimentScale::Quick
            ? std::vector<std::string>{"drc"}
            : std::vector<std::string>{"flat", "drc", "indoor", "outdoor"};
    ExperimentReport rep;
    rep.json = {{"experiment", name()},
                {"section", section()},
                {"scale", scaleName(r.scale)},
                {"library", r.library},
                {"tracks", nlohmann::json::object()},
                {"runs", nlohmann::json::array()}};
    rep.csv_header = {"track",    "kind",   "name",     "seed",       "ok",        "completed",
                      "failures", "time_s", "accuracy", "efficiency", "stability", "overall"};
    bool holds = true;
    for (size_t t = 0; t < tracks.size(); ++t) {
      const std::string& track = tracks[t];
      ExperimentOptions o;
      o.robot = r.robot.empty() ? "hexapod" : r.robot;
      o.track = track;
      o.library = r.library;
      o.seeds = seedsFor(r, 3, 5);
      o.max_time_s = maxTime(r, r.scale == ExperimentScale::Quick ? 300.0 : 600.0);
      o.progress = r.progress;
      const FixedVsAdaptive exp(o);
      const ExperimentOutcome out = exp.run(h);
      if (out.interrupted) return interruptedReport();
      rep.failed += out.failed;
      nlohmann::json sum = exp.summary(out);
      const bool here = findingOn(sum);
      holds = holds && here;
      for (nlohmann::json run : sum["runs"]) {
        run["track"] = trackTitle(track);
        rep.json["runs"].push_back(run);
      }
      sum["finding_holds"] = here;
      rep.json["robot"] = o.robot;
      rep.json["tracks"][trackTitle(track)] = sum;
      rep.markdown += (t ? "\n" : "") + exp.markdown(out) +
                      "\n**Finding (the case-based configurator completes every seed and scores "
                      "at least 10 points above the best fixed behavior, or completes where no "
                      "fixed behavior completes every seed): " +
                      std::string(here ? "holds" : "does not hold") + "** in EBBA on " +
                      trackTitle(track) + ".\n";
      csvRows(rep, exp, out, trackTitle(track));
      (t == 0 ? rep.chart : rep.more_panels.emplace_back()) = exp.chart(out);
    }
    rep.json["finding_holds"] = holds;
    if (tracks.size() > 1) {
      rep.markdown += std::string("\n**Finding over every course: ") +
                      (holds ? "holds" : "does not hold") + "**.\n";
    }
    return rep;
  }

 private:
  static bool findingOn(const nlohmann::json& sum) {
    const bool bestCompleted =
        !sum["best_fixed"].is_null() && sum["best_fixed"]["completed_all"].get<bool>();
    const double best =
        sum["best_fixed"].is_null() ? 0.0 : sum["best_fixed"]["overall_median"].get<double>();
    const nlohmann::json& cbr = sum["cbr"];
    return cbr.is_object() && cbr["completed_all"].get<bool>() &&
           (cbr["overall_median"].get<double>() >= best + 10.0 || !bestCompleted);
  }

  static void csvRows(ExperimentReport& rep, const FixedVsAdaptive& exp,
                      const ExperimentOutcome& out, const std::string& track) {
    const auto& entries = exp.entries();
    for (const auto& run : out.runs) {
      std::vector<std::string> row = {track, kindName(entries[run.entry].kind),
                                      entries[run.entry].name, std::to_string(run.seed),
                                      run.ok ? "1" : "0"};
      if (run.ok) {
        row.insert(row.end(), {run.completed ? "1" : "0", std::to_string(run.failures),
                               fmt1(run.traversal_time_s)});
        csvScores(row, run.scores);
      }
      rep.csv_rows.push_back(row);
    }
  }
};

}  // namespace

const std::vector<const Experiment*>& experiments() {
  static const FixedVsAdaptiveExperiment fva;
  static const KSweep ks;
  static const PrioritizationStudy pr;
  // In the thesis' order.
  static const std::vector<const Experiment*> all = {&experiment_util::operatorsExperiment(),
                                                     &ks,
                                                     &pr,
                                                     &experiment_util::learningExperiment(),
                                                     &experiment_util::regressionExperiment(),
                                                     &experiment_util::cbrVsModelExperiment(),
                                                     &fva};
  return all;
}

const Experiment& findExperiment(const std::string& name) {
  std::vector<std::string> names;
  for (const Experiment* e : experiments()) {
    if (name == e->name()) return *e;
    names.push_back(e->name());
  }
  throw InputError("experiment: unknown experiment '" + name + "' (there is: " + joinText(names) +
                   "; ebba experiment list)");
}

std::string reportCsv(const ExperimentReport& report) {
  auto quote = [](const std::string& c) {
    if (c.find_first_of(",\"\n") == std::string::npos) return c;
    std::string q = "\"";
    for (char ch : c) {
      if (ch == '"') q += '"';
      q += ch;
    }
    return q + "\"";
  };
  std::string out;
  auto line = [&](const std::vector<std::string>& cells) {
    for (size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + quote(cells[i]);
    out += "\n";
  };
  line(report.csv_header);
  for (auto r : report.csv_rows) {
    r.resize(std::max(r.size(), report.csv_header.size()));  // a failed run's empty cells
    line(r);
  }
  return out;
}

}  // namespace ebba::app
