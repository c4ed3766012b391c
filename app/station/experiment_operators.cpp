// `ebba experiment run operators` (thesis 5.3.1, figs 5.4, 5.5): five scripted operators of
// distinct styles (resources/schedules/{indoor,outdoor}_{cautious,fast,balanced,wave,ripple}
// .yaml) record on `indoor` and `outdoor`, each into its own knowledge base; then autonomous
// case-based traversals of `outdoor` with each operator's outdoor base alone (SSM_OutOp1-5),
// the outdoor ones merged (SSM_Out), the indoor ones merged (SSM_In) and all merged (SSM_Full),
// repeated over seeds, scored as 5.3.1; the scores per knowledge base as box plots and the
// overall score along the course.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "adaptation/knowledge_base.h"
#include "app/station/experiment_util.h"
#include "app/station/scripted_recording.h"
#include "core/input_error.h"
#include "core/number_text.h"
#include "core/resources.h"

namespace ebba::app::experiment_util {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string>& styles() {
  static const std::vector<std::string> s{"cautious", "fast", "balanced", "wave", "ripple"};
  return s;
}

// One recording: the operator's schedule on its course into a new library (made as OUT.tmp,
// renamed when the recording is over).
nlohmann::json runRecording(const nlohmann::json& in) {
  const std::string out = in.at("library_out");
  const std::string tmp = out + ".tmp";
  removeLibraryFiles(tmp);
  RecordingResult r;
  {
    SessionOptions so;
    so.library = tmp;
    so.create_library = true;
    so.store_runs = false;
    so.station.sim.seed = in.at("seed").get<std::uint64_t>();
    so.recorder.operator_name = in.at("operator");
    so.recorder.setup = "sim";
    r = recordScripted(loadScenario(in.at("robot"), in.at("track")), in.at("schedule"), so,
                       in.at("max_time_s").get<double>());
  }
  if (r.diverged) {
    removeLibraryFiles(tmp);
    return {{"error", "the physics diverged at t = " + formatDouble(r.time_s) + " s"}};
  }
  removeLibraryFiles(out);
  fs::rename(tmp, out);
  return {{"stored", r.stored},
          {"behaviors", r.behaviors},
          {"falls", r.falls},
          {"time_s", r.time_s},
          {"scores", r.scores.json()}};
}

std::string recordingSummary(const nlohmann::json& r) {
  return std::to_string(r.at("stored").get<long long>()) + " experiences of " +
         std::to_string(r.at("behaviors").get<long long>()) + " behaviors, overall " +
         fmt1(r.at("scores").at("overall").get<double>()) + " %";
}

// A knowledge base of the study: its name and the recordings merged into it.
struct KnowledgeBase {
  std::string name;
  std::vector<std::string> sources;
};

// Merges `sources` into a new library at `path` (replacing one there: a merge is cheap and
// deterministic, so it is made again rather than trusted).
void mergeInto(const std::string& path, const std::vector<std::string>& sources) {
  removeLibraryFiles(path);
  const adaptation::LibraryConfig config =
      adaptation::BehaviorLibrary::open(sources.at(0)).config();
  adaptation::BehaviorLibrary lib = adaptation::BehaviorLibrary::create(path, config);
  lib.mergeFrom(sources);
}

class OperatorsStudy : public Experiment {
 public:
  const char* name() const override { return "operators"; }
  const char* section() const override { return "5.3.1, figs 5.4, 5.5"; }
  const char* summary() const override {
    return "five scripted operators record on indoor and outdoor; autonomous runs on outdoor "
           "with each operator's knowledge base and the merged ones (5.3.1, figs 5.4, 5.5)";
  }
  bool needsLibrary() const override { return false; }

  ExperimentReport run(const ExperimentRequest& r, ExperimentHarness& h) const override {
    if (r.out.empty()) throw InputError("experiment run operators: --out is required");
    const std::string robot = r.robot.empty() ? "hexapod" : r.robot;
    const std::string track = r.track.empty() ? "outdoor" : r.track;
    const int seeds = seedsFor(r, 2, 5);  // 5.3.1: "utilized and evaluated five times"
    const std::string libs = (fs::path(r.out) / "operators.libs").string();
    fs::create_directories(libs);
    const fs::path schedules = fs::path(resourceRoot()) / "schedules";
    // 1. The recordings.
    std::vector<ExperimentJob> rec;
    std::map<std::string, std::string> libOf;  // "outdoor-cautious" -> its library
    for (const char* course : {"indoor", "outdoor"}) {
      for (const std::string& st : styles()) {
        const std::string key = std::string(course) + "-" + st;
        libOf[key] = libs + "/" + key + ".ebba";
        nlohmann::json in = {
            {"robot", robot},
            {"track", course},
            {"operator", st},
            {"schedule",
             (schedules / (key.substr(0, key.find('-')) + "_" + st + ".yaml")).string()},
            {"seed", 1},
            {"max_time_s", r.max_time_s},  // 0: the schedule's duration
            {"library_out", libOf[key]}};
        addWalkingController(in);
        rec.push_back({"record-" + key, in, "record " + key});
      }
    }
    const auto recorded = h.run(rec, runRecording, recordingSummary);
    if (h.interrupted()) return interruptedReport();
    for (const auto& j : rec) {
      if (recorded.at(j.key).contains("error") ||
          !fs::exists(j.input.at("library_out").get<std::string>())) {
        throw InputError(j.input.at("library_out").get<std::string>(), 0,
                         "the recording " + j.key +
                             " failed or its library is missing: " + recorded.at(j.key).dump() +
                             " (remove its run file to record it again)");
      }
    }
    // 2. The knowledge bases of fig 5.4.
    std::vector<KnowledgeBase> kbs;
    for (size_t i = 0; i < styles().size(); ++i)
      kbs.push_back({"OutOp" + std::to_string(i + 1) + " (" + styles()[i] + ")",
                     {libOf["outdoor-" + styles()[i]]}});
    KnowledgeBase out{"Out", {}}, in{"In", {}}, full{"Full", {}};
    for (const std::string& st : styles()) {
      out.sources.push_back(libOf["outdoor-" + st]);
      in.sources.push_back(libOf["indoor-" + st]);
    }
    full.sources = out.sources;
    full.sources.insert(full.sources.end(), in.sources.begin(), in.sources.end());
    kbs.insert(kbs.end(), {out, in, full});
    std::map<std::string, std::string> kbFile;
    for (size_t i = 0; i < kbs.size(); ++i) {
      const std::string file =
          kbs[i].sources.size() == 1 ? kbs[i].sources[0] : libs + "/kb-" + kbs[i].name + ".ebba";
      if (kbs[i].sources.size() > 1) mergeInto(file, kbs[i].sources);
      kbFile[kbs[i].name] = file;
    }
    // 3. The autonomous runs.
    std::vector<ExperimentJob> jobs;
    for (size_t i = 0; i < kbs.size(); ++i) {
      for (int s = 1; s <= seeds; ++s) {
        AutonomousSpec a;
        a.robot = robot;
        a.track = track;
        a.library = kbFile[kbs[i].name];
        a.seed = s;
        a.max_time_s = maxTime(r, 900.0);
        nlohmann::json input = a.json();
        input["knowledge_base"] = kbs[i].name;
        std::string key = kbs[i].name.substr(0, kbs[i].name.find(' '));
        jobs.push_back({"run-" + key + "-seed" + std::to_string(s), input,
                        kbs[i].name + " seed " + std::to_string(s)});
      }
    }
    const auto results = h.run(jobs, runAutonomous, autonomousSummary);
    if (h.interrupted()) return interruptedReport();
    return report(r, robot, track, seeds, rec, recorded, kbs, jobs, results);
  }

 private:
  ExperimentReport report(const ExperimentRequest& r, const std::string& robot,
                          const std::string& track, int seeds,
                          const std::vector<ExperimentJob>& rec,
                          const std::map<std::string, nlohmann::json>& recorded,
                          const std::vector<KnowledgeBase>& kbs,
                          const std::vector<ExperimentJob>& jobs,
                          const std::map<std::string, nlohmann::json>& results) const {
    ExperimentReport rep;
    std::map<std::string, ScoreSet> sets;
    std::map<std::string, std::map<double, std::vector<double>>> trace;  // kb -> path m -> overall
    nlohmann::json runs = nlohmann::json::array();
    rep.csv_header = {"knowledge_base", "seed",     "ok",         "completed", "failures",
                      "time_s",         "accuracy", "efficiency", "stability", "overall"};
    for (const ExperimentJob& j : jobs) {
      const nlohmann::json& res = results.at(j.key);
      const std::string kb = j.input.at("knowledge_base");
      const int seed = j.input.at("seed").get<int>();
      runs.push_back({{"knowledge_base", kb}, {"seed", seed}, {"input", j.input}, {"result", res}});
      std::vector<std::string> row = {kb, std::to_string(seed)};
      if (const std::optional<RunScores> s = resultCells(res, row, rep)) {
        sets[kb].add(*s);
        for (const auto& t : res.value("score_trace", nlohmann::json::array())) {
          trace[kb][std::round(t.at("s_m").get<double>() * 2.0) / 2.0].push_back(
              t.at("overall").get<double>());
        }
      }
      rep.csv_rows.push_back(row);
    }
    nlohmann::json recordings = nlohmann::json::array();
    for (const ExperimentJob& j : rec) {
      recordings.push_back(
          {{"recording", j.key}, {"input", j.input}, {"result", recorded.at(j.key)}});
    }
    // The finding: Full at least as good as the best single operator base, and completing.
    std::string bestSingle;
    double bestV = -1.0;
    for (size_t i = 0; i < styles().size(); ++i) {
      const double v = quantile(sets[kbs[i].name].overall, 0.5);
      if (std::isfinite(v) && v > bestV) {
        bestV = v;
        bestSingle = kbs[i].name;
      }
    }
    const ScoreSet& full = sets["Full"];
    const double fullV = quantile(full.overall, 0.5);
    const bool completes = full.runs > 0 && full.completed == full.runs;
    const bool holds = std::isfinite(fullV) && fullV >= bestV - 0.05 && completes;
    rep.json = {{"experiment", name()},     {"section", section()}, {"scale", scaleName(r.scale)},
                {"robot", robot},           {"track", track},       {"seeds", seeds},
                {"recordings", recordings}, {"runs", runs},         {"best_single", bestSingle},
                {"finding_holds", holds}};
    std::ostringstream md;
    md << "# operators: knowledge bases of scripted operators, " << robot << " on "
       << trackTitle(track) << " (thesis " << section() << ")\n\n"
       << "Five scripted operators (" << joinStyles()
       << ") recorded once each on `indoor` and `outdoor` (resources/schedules/COURSE_STYLE.yaml, "
          "seed 1):\n\n| recording | experiences | behaviors | operator's overall score | "
          "falls |\n|---|---|---|---|---|\n";
    for (const ExperimentJob& j : rec) {
      const nlohmann::json& v = recorded.at(j.key);
      md << "| " << j.key.substr(7) << " | " << v.at("stored") << " | " << v.at("behaviors")
         << " | " << fmt1(v.at("scores").at("overall").get<double>()) << " % | " << v.at("falls")
         << " |\n";
    }
    md << "\nAutonomous case-based runs on " << trackTitle(track) << " (K = 3, seeds 1.." << seeds
       << ", nothing stored), median [min, max] in %:\n\n"
       << "| knowledge base | accuracy | efficiency | stability | overall | completed | failures "
          "|\n|---|---|---|---|---|---|---|\n";
    for (const KnowledgeBase& kb : kbs) {
      const ScoreSet& s = sets[kb.name];
      md << "| " << kb.name << " | " << medianRange(s.accuracy) << " | "
         << medianRange(s.efficiency) << " | " << medianRange(s.stability) << " | "
         << medianRange(s.overall) << " | " << s.completed << "/" << s.runs << " | " << s.failures
         << " |\n";
    }
    md << "\nThesis (fig 5.4, qualitative): no single outdoor operator's base completes the "
          "course (they lack point turns and turning on slopes); SSM_Out completes 60 % of the "
          "runs and beats every single base; SSM_In does not complete; SSM_Full completes "
          "reliably and is best overall.\n\n"
       << "**Finding (the merged knowledge base is at least as good as the best single one and "
          "completes the course): "
       << (holds ? "holds" : "does not hold") << "** in EBBA: Full median overall " << fmt1(fullV)
       << " % (" << full.completed << "/" << full.runs
       << " completed) against the best single base, " << bestSingle << ", " << fmt1(bestV)
       << " %.\n";
    rep.markdown = md.str();
    rep.chart.title =
        "Scores per knowledge base: " + robot + " on " + trackTitle(track) + " (5.3.1, fig 5.4)";
    rep.chart.x_label = "knowledge base";
    for (const KnowledgeBase& kb : kbs) addScores(rep.chart, kb.name, sets[kb.name]);
    ExperimentChart along;
    along.kind = ExperimentChart::Kind::Line;
    along.title = "Overall score along the course (fig 5.5): median over the seeds, band min - max";
    along.x_label = "path covered (m)";
    along.y_label = "overall score so far (%)";
    for (const char* kb : {"Full", "Out", "In"}) {
      ExperimentChart::Line l;
      l.name = kb;
      for (const auto& [m, v] : trace[kb]) {
        l.x.push_back(m);
        l.y.push_back(quantile(v, 0.5));
        l.lo.push_back(quantile(v, 0.0));
        l.hi.push_back(quantile(v, 1.0));
      }
      along.lines.push_back(l);
    }
    rep.more_panels.push_back(along);
    return rep;
  }

  static std::string joinStyles() {
    std::string s;
    for (const std::string& st : styles()) s += (s.empty() ? "" : ", ") + st;
    return s;
  }
};

}  // namespace

const Experiment& operatorsExperiment() {
  static const OperatorsStudy e;
  return e;
}

}  // namespace ebba::app::experiment_util
