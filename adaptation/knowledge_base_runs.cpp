// The run history of a behavior library (table runs, schema version 2).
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
  SqliteStatement s(impl_->db,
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
  return sqlite3_last_insert_rowid(impl_->db);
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

}  // namespace ebba::adaptation
