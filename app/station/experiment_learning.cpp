// `ebba experiment run learning` (thesis 5.3.4, fig 5.8): sessions of autonomous case-based
// traversals with learning on, each starting from the knowledge base the previous one left:
// recording on, the session's experiences stored and retained, K = 1 and a new behavior only
// once the running one has been evaluated, as the thesis ran it. Fixed start and goal (the
// rails and the rest of `outdoor`), from a knowledge base that lacks them. Per session: the
// traversal time and the new context evaluations.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include "app/station/experiment_util.h"
#include "app/station/session.h"
#include "core/input_error.h"
#include "core/number_text.h"

namespace ebba::app::experiment_util {
namespace {

namespace fs = std::filesystem;

// One session: from `library` into `library_out` (a copy, committed when the session is over).
nlohmann::json runSession(const nlohmann::json& in) {
  const std::string source = in.at("library"), out = in.at("library_out");
  LibraryCopy copy(source, out);
  nlohmann::json result;
  {
    SessionOptions so;
    so.station.sim.seed = in.at("seed").get<std::uint64_t>();
    so.station.follow_max_velocity_x = 0.1;
    so.library = copy.path();
    so.create_library = false;
    so.store_runs = false;
    so.recording = true;
    so.recorder.operator_name = "learning";
    so.recorder.setup = "sim";
    so.recorder.selection = adaptation::Selection::Auto;
    so.autonomous.learn = true;
    so.autonomous.wait_for_evaluation = true;  // 5.3.4
    so.autonomous.k = 1;                       // 5.3.4: "K = 1"
    so.mode = Mode::CaseBased;
    Session session(loadScenario(in.at("robot"), in.at("track")), so);
    session.apply(command::FollowPath{true});
    const Session::DriveResult res = session.drive(in.at("max_time_s").get<double>(), true);
    if (res.diverged) {
      return {{"error",
               "the physics diverged at t = " + formatDouble(session.station().time()) + " s"}};
    }
    const RunScores s = session.scorer().scores();
    result = {{"completed", s.completed},
              {"failures", s.failures},
              {"traversal_time_s", session.station().time()},
              {"new_context_evaluations", session.autonomous()->newContextEvaluations()},
              {"inferences", session.autonomous()->inferences()},
              {"experiences_recorded", session.view()->recorded},
              {"scores", s.json()}};
  }
  copy.commit();
  return result;
}

std::string sessionSummary(const nlohmann::json& r) {
  return fmt1(r.at("traversal_time_s").get<double>()) + " s, " +
         (r.at("completed").get<bool>() ? "completed" : "not completed") + ", " +
         std::to_string(r.at("new_context_evaluations").get<long long>()) +
         " new context evaluations, " +
         std::to_string(r.at("experiences_recorded").get<long long>()) + " stored";
}

struct SessionStats {
  std::vector<double> time, evaluations, stored, failures;
  int completed = 0;
};

class LearningExperiment : public Experiment {
 public:
  const char* name() const override { return "learning"; }
  const char* section() const override { return "5.3.4, fig 5.8"; }
  const char* summary() const override {
    return "sessions with learning on over a course the knowledge base lacks: traversal time "
           "and new context evaluations per session (5.3.4, fig 5.8)";
  }

  ExperimentReport run(const ExperimentRequest& r, ExperimentHarness& h) const override {
    requireLibrary(*this, r);
    if (r.out.empty()) throw InputError("experiment run learning: --out is required");
    const int chains = seedsFor(r, 2, 5);
    const int sessions = 12;  // 5.3.4: "12 sessions"
    const std::string robot = r.robot.empty() ? "hexapod" : r.robot;
    const std::string track = r.track.empty() ? "outdoor" : r.track;
    const double maxTime = experiment_util::maxTime(r, 600.0);
    const std::string libs = (fs::path(r.out) / "learning.libs").string();
    fs::create_directories(libs);
    auto library = [&](int chain, int session) {
      return session == 0 ? r.library
                          : libs + "/seed" + std::to_string(chain) + "-session-" +
                                std::to_string(session) + ".ebba";
    };
    std::vector<ExperimentJob> all;
    std::map<std::string, nlohmann::json> results;
    std::vector<bool> broken(static_cast<size_t>(chains) + 1, false);
    for (int s = 1; s <= sessions; ++s) {
      std::vector<ExperimentJob> batch;
      for (int c = 1; c <= chains; ++c) {
        if (broken[static_cast<size_t>(c)]) continue;
        nlohmann::json in = {{"robot", robot},
                             {"track", track},
                             {"seed", c},
                             {"session", s},
                             {"max_time_s", maxTime},
                             {"library", library(c, s - 1)},
                             {"library_out", library(c, s)}};
        addWalkingController(in);
        const std::string key = "seed" + std::to_string(c) + "-session-" + std::to_string(s);
        batch.push_back({key, in, key});
      }
      const auto res = h.run(batch, runSession, sessionSummary);
      if (h.interrupted()) return interruptedReport();
      for (const auto& b : batch) {
        // A failed session ends its chain: the next one would find no library.
        if (res.at(b.key).contains("error")) broken[b.input.at("seed").get<size_t>()] = true;
      }
      results.insert(res.begin(), res.end());
      all.insert(all.end(), batch.begin(), batch.end());
    }
    return report(r, robot, track, chains, sessions, all, results);
  }

 private:
  ExperimentReport report(const ExperimentRequest& r, const std::string& robot,
                          const std::string& track, int chains, int sessions,
                          const std::vector<ExperimentJob>& all,
                          const std::map<std::string, nlohmann::json>& results) const {
    ExperimentReport rep;
    std::map<int, SessionStats> per;  // by session
    nlohmann::json runs = nlohmann::json::array();
    rep.csv_header = {"seed",
                      "session",
                      "ok",
                      "completed",
                      "failures",
                      "time_s",
                      "new_context_evaluations",
                      "inferences",
                      "stored",
                      "overall"};
    for (const ExperimentJob& j : all) {
      const nlohmann::json& res = results.at(j.key);
      const int seed = j.input.at("seed").get<int>(), s = j.input.at("session").get<int>();
      runs.push_back({{"seed", seed}, {"session", s}, {"input", j.input}, {"result", res}});
      std::vector<std::string> row = {std::to_string(seed), std::to_string(s)};
      if (res.contains("error")) {
        ++rep.failed;
        row.push_back("0");
        rep.csv_rows.push_back(row);
        continue;
      }
      SessionStats& st = per[s];
      const double t = res.at("traversal_time_s").get<double>();
      const double ev = static_cast<double>(res.at("new_context_evaluations").get<long long>());
      st.time.push_back(t);
      st.evaluations.push_back(ev);
      st.stored.push_back(static_cast<double>(res.at("experiences_recorded").get<long long>()));
      st.failures.push_back(res.at("failures").get<int>());
      st.completed += res.at("completed").get<bool>() ? 1 : 0;
      row.insert(row.end(),
                 {"1", res.at("completed").get<bool>() ? "1" : "0",
                  std::to_string(res.at("failures").get<int>()), fmt1(t), formatDouble(ev),
                  std::to_string(res.at("inferences").get<long long>()),
                  std::to_string(res.at("experiences_recorded").get<long long>()),
                  fmt1(res.at("scores").at("overall").get<double>())});
      rep.csv_rows.push_back(row);
    }
    // 5.3.4: both fall over the sessions. Session 1 against the median of the last third.
    std::vector<double> lateTime, lateEval;
    for (int s = sessions - sessions / 3 + 1; s <= sessions; ++s) {
      if (!per.count(s)) continue;
      for (double v : per[s].time) lateTime.push_back(v);
      for (double v : per[s].evaluations) lateEval.push_back(v);
    }
    const double t1 = per.count(1) ? quantile(per[1].time, 0.5) : kNaN;
    const double e1 = per.count(1) ? quantile(per[1].evaluations, 0.5) : kNaN;
    const double tl = quantile(lateTime, 0.5), el = quantile(lateEval, 0.5);
    // A fall is at least 5 % of session 1's time (a tenth of a second is no learning) and at
    // least one evaluation fewer.
    const bool timeFalls = tl <= 0.95 * t1, evalFalls = el <= e1 - 1.0;
    const bool holds = timeFalls && evalFalls;
    rep.json = {{"experiment", name()},
                {"section", section()},
                {"scale", scaleName(r.scale)},
                {"robot", robot},
                {"track", track},
                {"library", r.library},
                {"seeds", chains},
                {"sessions", sessions},
                {"runs", runs},
                {"findings",
                 {{"traversal_time_s", {{"session_1", t1}, {"last_third", tl}}},
                  {"new_context_evaluations", {{"session_1", e1}, {"last_third", el}}}}},
                {"finding_holds", holds}};
    std::ostringstream md;
    md << "# learning: sessions with learning on, " << robot << " on " << trackTitle(track)
       << " (thesis " << section() << ")\n\n"
       << sessions << " sessions per seed (1.." << chains
       << "), each from the knowledge base the previous one left (the first from " << r.library
       << "): case-based, K = 1, a new behavior only once the running one was evaluated, every "
          "evaluated cycle stored and retained; at most "
       << fmt1(experiment_util::maxTime(r, 600.0))
       << " s each. Median [min, max] over the seeds.\n\n"
       << "| session | traversal time (s) | new context evaluations | experiences stored | "
          "completed | failures |\n|---|---|---|---|---|---|\n";
    for (const auto& [s, st] : per) {
      md << "| " << s << " | " << medianRange(st.time) << " | " << medianRange(st.evaluations)
         << " | " << medianRange(st.stored) << " | " << st.completed << "/" << st.time.size()
         << " | " << medianRange(st.failures) << " |\n";
    }
    md << "\nThesis (fig 5.8, SSM_Exp on the simulated rails, K = 1): session 1 takes about 220 s "
          "and 23 new context evaluations, session 2 about 95 s less with 10; later sessions "
          "fall to about 95 s and the evaluations towards 0 (session 4 rises again: the obstacle "
          "approached differently).\n\n"
       << "**Finding (traversal time and new context evaluations both fall over the sessions, "
          "by at least 5 % and one evaluation): "
       << (holds ? "holds" : "does not hold") << "** in EBBA: median traversal time " << fmt1(t1)
       << " s in session 1, " << fmt1(tl) << " s over the last " << sessions / 3
       << " sessions; new context evaluations " << fmt1(e1) << " -> " << fmt1(el) << ".\n";
    rep.markdown = md.str();
    auto panel = [&](const std::string& title, const std::string& y,
                     std::vector<double> SessionStats::*f) {
      ExperimentChart c;
      c.kind = ExperimentChart::Kind::Line;
      c.title = title;
      c.y_label = y;
      c.x_label = "session";
      c.x_min = 1.0;
      c.x_max = sessions;
      ExperimentChart::Line l;
      l.name = "median over the seeds, band min - max";
      double top = 0.0;
      for (const auto& [s, st] : per) {
        l.x.push_back(s);
        l.y.push_back(quantile(st.*f, 0.5));
        l.lo.push_back(quantile(st.*f, 0.0));
        l.hi.push_back(quantile(st.*f, 1.0));
        top = std::max(top, quantile(st.*f, 1.0));
      }
      c.lines.push_back(l);
      c.y_max = niceCeil(top * 1.05);
      return c;
    };
    rep.chart = panel("Traversal time per learning session (5.3.4, fig 5.8)", "time (s)",
                      &SessionStats::time);
    rep.more_panels.push_back(panel("New context evaluations per session",
                                    "new context evaluations", &SessionStats::evaluations));
    return rep;
  }
};

}  // namespace

const Experiment& learningExperiment() {
  static const LearningExperiment e;
  return e;
}

}  // namespace ebba::app::experiment_util
