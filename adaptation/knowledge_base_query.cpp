// The read side of BehaviorLibrary: filtered experience queries and the Table 4.1 statistics.
#include <set>

#include "adaptation/knowledge_base.h"
#include "adaptation/knowledge_base_impl.h"

namespace ebba::adaptation {

namespace {

// The columns of experience_rows read into an Experience, in this order.
const char* kRowMeta =
    "id, robot, setup, action, motion_controller, selection, label, operator, session, track, "
    "wall_time, sim_time, cycle_duration, behavior_id";
constexpr int kRowMetaCount = 14;

Experience readRow(const SqliteStatement& s) {
  Experience e;
  e.id = s.getInt(0);
  e.robot = s.getText(1);
  e.setup = s.getText(2);
  e.action = s.getText(3);
  e.motion_controller = s.getText(4);
  parseSelection(s.getText(5), &e.selection);
  e.label = s.getText(6);
  e.operator_name = s.getText(7);
  e.session = s.getText(8);
  e.track = s.getText(9);
  e.wall_time = s.getText(10);
  e.sim_time = s.getDouble(11);
  e.cycle_duration = s.getDouble(12);
  e.behavior_id = s.getInt(13);
  int c = kRowMetaCount;
  for (int i = 0; i < kBehaviorSize; ++i) e.b[i] = s.getDouble(c++);
  for (int i = 0; i < kContextSize; ++i) e.z[i] = s.getDouble(c++);
  for (int i = 0; i < kPerformanceSize; ++i) e.p[i] = s.getDouble(c++);
  return e;
}

}  // namespace

std::vector<Experience> BehaviorLibrary::experiences(const ExperienceFilter& f) const {
  std::vector<std::string> binds;
  std::string sql = std::string("SELECT ") + kRowMeta + ", " + behaviorColumns() + ", " +
                    featureColumns() + " FROM experience_rows" + impl_->where(f, &binds) +
                    " ORDER BY id";
  if (f.limit > 0) sql += " LIMIT " + std::to_string(f.limit);
  SqliteStatement s(impl_->db, sql, impl_->path);
  for (size_t i = 0; i < binds.size(); ++i) s.bind(static_cast<int>(i + 1), binds[i]);
  std::vector<Experience> out;
  while (s.step()) {
    try {
      out.push_back(readRow(s));
    } catch (const InputError& err) {
      throw InputError(impl_->path, 0,
                       "experience " + std::to_string(s.getInt(0)) + ": " + err.reason());
    }
  }
  return out;
}

std::int64_t BehaviorLibrary::experienceCount(const ExperienceFilter& f) const {
  std::vector<std::string> binds;
  SqliteStatement s(impl_->db, "SELECT COUNT(*) FROM experience_rows" + impl_->where(f, &binds),
                    impl_->path);
  for (size_t i = 0; i < binds.size(); ++i) s.bind(static_cast<int>(i + 1), binds[i]);
  return s.step() ? s.getInt(0) : 0;
}

std::vector<KnowledgeBaseKey> BehaviorLibrary::knowledgeBases(const ExperienceFilter& f) const {
  std::vector<std::string> binds;
  SqliteStatement s(impl_->db,
                    "SELECT DISTINCT setup, action, motion_controller, selection, label FROM "
                    "experience_rows" +
                        impl_->where(f, &binds),
                    impl_->path);
  for (size_t i = 0; i < binds.size(); ++i) s.bind(static_cast<int>(i + 1), binds[i]);
  std::set<KnowledgeBaseKey> keys;
  while (s.step()) {
    KnowledgeBaseKey k{s.getText(0), s.getText(1), s.getText(2), Selection::Manual, s.getText(4)};
    parseSelection(s.getText(3), &k.selection);
    keys.insert(k);
  }
  return {keys.begin(), keys.end()};
}

std::vector<std::string> BehaviorLibrary::setupsInUse() const {
  SqliteStatement s(impl_->db, "SELECT DISTINCT setup FROM experience_rows ORDER BY setup",
                    impl_->path);
  std::vector<std::string> out;
  while (s.step()) out.push_back(s.getText(0));
  return out;
}

KnowledgeBaseStats BehaviorLibrary::stats(const ExperienceFilter& f) const {
  // Table 4.1: B and Z count the inputs that vary, A the performance features recorded.
  std::string sql = "SELECT COUNT(*), COUNT(DISTINCT behavior_id), TOTAL(cycle_duration)";
  for (const auto& p : paramInfo())
    sql += std::string(", MIN(") + p.name + ") < MAX(" + p.name + ")";
  for (const auto& z : contextInfo())
    sql += std::string(", MIN(") + z.name + ") < MAX(" + z.name + ")";
  for (const auto& p : performanceInfo()) sql += std::string(", COUNT(") + p.name + ") > 0";
  std::vector<std::string> binds;
  sql += " FROM experience_rows" + impl_->where(f, &binds);
  SqliteStatement s(impl_->db, sql, impl_->path);
  for (size_t i = 0; i < binds.size(); ++i) s.bind(static_cast<int>(i + 1), binds[i]);
  KnowledgeBaseStats st;
  st.id = "total";
  st.key = {f.setup, f.action, f.motion_controller, f.selection.value_or(Selection::Manual),
            f.label};
  if (!s.step()) return st;
  st.experiences = s.getInt(0);
  st.behaviors = s.getInt(1);
  st.hours = s.getDouble(2) / 3600.0;
  int c = 3;
  for (int i = 0; i < kBehaviorSize; ++i) st.B += s.getInt(c++) == 1 ? 1 : 0;
  for (int i = 0; i < kContextSize; ++i) st.Z += s.getInt(c++) == 1 ? 1 : 0;
  for (int i = 0; i < kPerformanceSize; ++i) st.A += s.getInt(c++) == 1 ? 1 : 0;
  st.avg_evaluations = st.behaviors > 0
                           ? static_cast<double>(st.experiences) / static_cast<double>(st.behaviors)
                           : 0.0;
  return st;
}

std::vector<KnowledgeBaseStats> BehaviorLibrary::statsPerKnowledgeBase(
    const ExperienceFilter& f) const {
  std::vector<KnowledgeBaseStats> rows;
  for (const auto& key : knowledgeBases(f)) {
    ExperienceFilter g = f;
    g.setup = key.setup;
    g.action = key.action;
    g.motion_controller = key.motion_controller;
    g.selection = key.selection;
    g.label = key.label;
    g.limit = 0;
    KnowledgeBaseStats st = stats(g);
    st.key = key;
    st.id = knowledgeBaseId(impl_->config, key);
    rows.push_back(st);
  }
  return rows;
}

std::string BehaviorLibrary::integrityCheck() const {
  SqliteStatement s(impl_->db, "PRAGMA integrity_check", impl_->path);
  std::string out;
  while (s.step()) out += (out.empty() ? "" : "\n") + s.getText(0);
  return out;
}

}  // namespace ebba::adaptation
