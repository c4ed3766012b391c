// The run history of a behavior library (table runs, schema version 2, and the score trace of
// each run, table run_trace, version 3).
#include <cmath>

#include "adaptation/knowledge_base.h"
#include "adaptation/knowledge_base_impl.h"

namespace ebba::adaptation {

std::int64_t BehaviorLibrary::storeRun(const RunEntry& r) {
  const std::string& path = impl_->path;
  for (const auto& [name, v] : {std::pair<const char*, double>{"duration_s", r.duration_s},
                                {"accuracy", r.accuracy},
                                {"efficiency", r.efficiency},
                                {"stability", r.stability},
                                {"progress", r.progress},
                                {"overall", r.overall}}) {
    if (!std::isfinite(v))
      throw InputError(path, 0, std::string("run: ") + name + " is not finite");
  }
  for (const auto& [name, v] : {std::pair<const char*, const std::string&>{"robot", r.robot},
                                {"track", r.track},
                                {"mode", r.mode}}) {
    if (v.empty() || hasControlChar(v)) {
      throw InputError(path, 0, std::string("run: ") + name + " is empty or malformed");
    }
  }
  if (hasControlChar(r.operator_name)) throw InputError(path, 0, "run: malformed operator");
  for (size_t i = 0; i < r.trace.size(); ++i) {
    const RunTracePoint& p = r.trace[i];
    const std::string at = "run: trace point " + std::to_string(i + 1) + ": ";
    for (const auto& [name, v] : {std::pair<const char*, double>{"s_m", p.s_m},
                                  {"t_s", p.t_s},
                                  {"accuracy", p.accuracy},
                                  {"efficiency", p.efficiency},
                                  {"stability", p.stability},
                                  {"overall", p.overall}}) {
      if (!std::isfinite(v)) throw InputError(path, 0, at + name + " is not finite");
    }
    if (p.failures < 0) throw InputError(path, 0, at + "failures is negative");
    if (i > 0 && p.s_m < r.trace[i - 1].s_m)
      throw InputError(path, 0, at + "s_m goes backwards along the path");
  }
  std::int64_t id = 0;
  impl_->transaction([&] {
    SqliteStatement s(
        impl_->db,
        "INSERT INTO runs(started, robot, track, operator, mode, duration_s, accuracy, "
        "efficiency, stability, failures, completed, progress, overall, settings) "
        "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
        path);
    s.bind(1, r.started.empty() ? isoUtcNow() : r.started)
        .bind(2, r.robot)
        .bind(3, r.track)
        .bind(4, r.operator_name)
        .bind(5, r.mode)
        .bind(6, r.duration_s)
        .bind(7, r.accuracy)
        .bind(8, r.efficiency)
        .bind(9, r.stability)
        .bind(10, static_cast<std::int64_t>(r.failures))
        .bind(11, static_cast<std::int64_t>(r.completed ? 1 : 0))
        .bind(12, r.progress)
        .bind(13, r.overall)
        .bind(14, r.settings.empty() ? std::string("{}") : r.settings)
        .run();
    id = sqlite3_last_insert_rowid(impl_->db);
    SqliteStatement t(impl_->db,
                      "INSERT INTO run_trace(run_id, s_m, t_s, accuracy, efficiency, stability, "
                      "overall, failures) VALUES(?, ?, ?, ?, ?, ?, ?, ?)",
                      path);
    for (const RunTracePoint& p : r.trace) {
      t.reset();
      t.bind(1, id)
          .bind(2, p.s_m)
          .bind(3, p.t_s)
          .bind(4, p.accuracy)
          .bind(5, p.efficiency)
          .bind(6, p.stability)
          .bind(7, p.overall)
          .bind(8, static_cast<std::int64_t>(p.failures))
          .run();
    }
  });
  return id;
}

std::vector<RunEntry> BehaviorLibrary::runs() const {
  SqliteStatement s(impl_->db,
                    "SELECT id, started, robot, track, operator, mode, duration_s, accuracy, "
                    "efficiency, stability, failures, completed, progress, overall, settings "
                    "FROM runs ORDER BY id",
                    impl_->path);
  std::vector<RunEntry> out;
  while (s.step()) {
    RunEntry r;
    r.id = s.getInt(0);
    r.started = s.getText(1);
    r.robot = s.getText(2);
    r.track = s.getText(3);
    r.operator_name = s.getText(4);
    r.mode = s.getText(5);
    r.duration_s = s.getDouble(6);
    r.accuracy = s.getDouble(7);
    r.efficiency = s.getDouble(8);
    r.stability = s.getDouble(9);
    r.failures = static_cast<int>(s.getInt(10));
    r.completed = s.getInt(11) != 0;
    r.progress = s.getDouble(12);
    r.overall = s.getDouble(13);
    r.settings = s.getText(14);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<RunTracePoint> BehaviorLibrary::runTrace(std::int64_t id) const {
  const std::string& path = impl_->path;
  {
    SqliteStatement run(impl_->db, "SELECT 1 FROM runs WHERE id = ?", path);
    run.bind(1, id);
    if (!run.step()) throw InputError(path, 0, "no run " + std::to_string(id) + " in the library");
  }
  SqliteStatement s(impl_->db,
                    "SELECT s_m, t_s, accuracy, efficiency, stability, overall, failures "
                    "FROM run_trace WHERE run_id = ? ORDER BY s_m, rowid",
                    path);
  s.bind(1, id);
  std::vector<RunTracePoint> out;
  while (s.step()) {
    RunTracePoint p;
    p.s_m = s.getDouble(0);
    p.t_s = s.getDouble(1);
    p.accuracy = s.getDouble(2);
    p.efficiency = s.getDouble(3);
    p.stability = s.getDouble(4);
    p.overall = s.getDouble(5);
    p.failures = static_cast<int>(s.getInt(6));
    if (!std::isfinite(p.s_m) || !std::isfinite(p.t_s))
      throw InputError(path, 0, "run " + std::to_string(id) + ": a trace point without s_m or t_s");
    out.push_back(p);
  }
  return out;
}

}  // namespace ebba::adaptation
