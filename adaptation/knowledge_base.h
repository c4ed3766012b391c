// BehaviorLibrary: one robot's behavior library (thesis 4.2, Figure 4.2) as ONE SQLite file: its
// configuration and the experiences of all its knowledge bases, written so that a crash never
// loses or corrupts an experience whose store() returned, with queries and Table 4.1 statistics.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adaptation/experience.h"
#include "adaptation/library_config.h"
#include "adaptation/library_schema.h"
#include "core/input_error.h"

namespace ebba::adaptation {

// A knowledge base (thesis 4.2, Table 4.1): the experiences of one motion controller for one
// action and setup, further split by how behaviors were selected and a label ("op1").
struct KnowledgeBaseKey {
  std::string setup, action, motion_controller;
  Selection selection = Selection::Manual;
  std::string label;
  bool operator<(const KnowledgeBaseKey& o) const;
  bool operator==(const KnowledgeBaseKey& o) const;
};

// The thesis-style identifier (Table 4.1): robot letter, setup letter, selection letter (M/A)
// and the capitalized label, e.g. "SSM_Op1", "CSA_Walk"; "SSM" without a label.
std::string knowledgeBaseId(const LibraryConfig& config, const KnowledgeBaseKey& key);

// Which experiences a query returns. Setups never mix (thesis 4.2): `setup` is required unless
// `all_setups` is set. Empty strings match everything.
struct ExperienceFilter {
  std::string setup;
  bool all_setups = false;
  std::string action, motion_controller, operator_name, session, track, label;
  std::optional<Selection> selection;
  std::int64_t limit = 0;  // 0: all; otherwise the first `limit` in storage order
};

// The columns of Table 4.1 for a set of experiences.
struct KnowledgeBaseStats {
  std::string id;        // knowledgeBaseId, or "total" for a sum row
  KnowledgeBaseKey key;  // for a total: only the fields common to all its experiences
  int B = 0;             // behavior parameters that vary (min < max over the experiences)
  int Z = 0;             // context features that vary
  int A = 0;             // performance features recorded (finite in at least one experience)
  std::int64_t experiences = 0;
  std::int64_t behaviors = 0;    // distinct behaviors
  double avg_evaluations = 0.0;  // experiences / behaviors
  double hours = 0.0;            // sum of evaluation cycle durations / 3600
};

// The scores of a run where it had covered s_m of its path (percent, as RunEntry).
struct RunTracePoint {
  double s_m = 0.0;  // path covered
  double t_s = 0.0;  // simulated time since the start of the run
  double accuracy = 0.0, efficiency = 0.0, stability = 0.0, overall = 0.0;
  int failures = 0;
  bool operator==(const RunTracePoint& o) const {
    return s_m == o.s_m && t_s == o.t_s && accuracy == o.accuracy && efficiency == o.efficiency &&
           stability == o.stability && overall == o.overall && failures == o.failures;
  }
};

// A scored run (thesis 5.3.1) kept in the library beside the knowledge it scored (table runs).
struct RunEntry {
  std::int64_t id = 0;
  std::string started;  // ISO 8601 UTC
  std::string robot, track, operator_name, mode;
  double duration_s = 0.0;                                   // simulated
  double accuracy = 0.0, efficiency = 0.0, stability = 0.0;  // percent
  int failures = 0;
  bool completed = false;
  double progress = 0.0;             // share of the path, 0..1
  double overall = 0.0;              // percent
  std::string settings = "{}";       // JSON object: what the run was started with
  std::vector<RunTracePoint> trace;  // along the path, s_m ascending (runs(): not loaded)
};

// The content that makes two experiences the same piece of knowledge, whatever file or row id
// they have: behavior b, context z, performance p, setup, robot, operator, session and time
// (wall time and simulated time), as exact bits (-0 = 0, every NaN alike). Merge and import skip
// an experience whose identity is already in the library (resources/libraries/README.md).
std::string experienceIdentity(const Experience& e, const std::string& robot);

// Opening another robot's library: its own type, so a front end can offer what to do.
class WrongRobotError : public InputError {
 public:
  WrongRobotError(const std::string& file, const std::string& library_robot,
                  const std::string& expected_robot);
  const std::string& libraryRobot() const { return library_robot_; }
  const std::string& expectedRobot() const { return expected_robot_; }

 private:
  std::string library_robot_, expected_robot_;
};

class BehaviorLibrary {
 public:
  // Bumped when the table layout changes; a file with a newer version is refused, an older one
  // is migrated when opened (library_schema.h).
  static constexpr int kSchemaVersion = kLibrarySchemaVersion;

  // A new library file from a configuration; an existing file is an error. The configuration
  // (its complete YAML, LibraryConfig::toYaml) is stored inside, so the file is self-contained.
  static BehaviorLibrary create(const std::string& path, const LibraryConfig& config,
                                const std::string& config_source = "");
  // Opens an existing file. Errors (InputError naming the file): missing file, not SQLite, not
  // an EBBA library (a table missing), damaged pages (PRAGMA quick_check), a malformed or newer
  // schema version, or another robot than `expected_robot` (if given: WrongRobotError).
  static BehaviorLibrary open(const std::string& path, const std::string& expected_robot = "");

  BehaviorLibrary(BehaviorLibrary&&) noexcept;
  BehaviorLibrary& operator=(BehaviorLibrary&&) noexcept;
  ~BehaviorLibrary();

  const std::string& path() const;
  const LibraryConfig& config() const;
  const std::string& robot() const { return config().robot; }

  // Throws InputError(reason) if the experience cannot be stored here: another robot, a setup,
  // action or motion controller the configuration does not declare, a non-finite behavior
  // value or time, a malformed label, name or wall time.
  void validate(const Experience& e) const;
  // validate() and, for data that comes from elsewhere (CSV import, merge), every behavior value
  // inside the library's behavior limits (the robot's, unless the configuration narrows them).
  void validateImported(const Experience& e) const;
  // Stores one experience in its own transaction and returns its id. Repeated evaluations of
  // one behavior share its behavior row. An empty robot or wall time is filled in (now).
  std::int64_t store(const Experience& e);
  // Stores all in one transaction: all or nothing. Throws InputError naming the first invalid
  // one (its index in `es`) before anything is written.
  void storeAll(const std::vector<Experience>& es);

  std::vector<Experience> experiences(const ExperienceFilter& f) const;
  std::int64_t experienceCount(const ExperienceFilter& f) const;
  // The knowledge bases that hold experiences matching `f`, sorted.
  std::vector<KnowledgeBaseKey> knowledgeBases(const ExperienceFilter& f) const;
  // The setups that hold experiences, sorted.
  std::vector<std::string> setupsInUse() const;

  // Table 4.1 columns over all experiences matching `f` (id "total").
  KnowledgeBaseStats stats(const ExperienceFilter& f) const;
  // One row per knowledge base matching `f`.
  std::vector<KnowledgeBaseStats> statsPerKnowledgeBase(const ExperienceFilter& f) const;

  // Adds every experience of other library files of the same robot (thesis 4.4.2: operator
  // knowledge bases merged into SSM_In, SSM_Full), all sources in ONE transaction: every source
  // is opened and every experience validated before anything is written, so a bad source leaves
  // this library as it was. Idempotent: an experience already present (same
  // experienceIdentity, here or earlier in the sources) is not stored again, so a retried merge
  // adds nothing. Behaviors are deduplicated; operator, session and knowledge base of each
  // experience are kept.
  struct MergeCounts {
    std::vector<std::int64_t> added, skipped;  // per source, in order
    std::int64_t total_added = 0, total_skipped = 0;
  };
  MergeCounts mergeFrom(const std::vector<std::string>& other_paths);
  // One source; returns the number of experiences added.
  std::int64_t mergeFrom(const std::string& other_path);
  // Stores the experiences that are not present yet (by experienceIdentity) in one transaction
  // after validateImported() on all; returns how many were added.
  std::int64_t storeNew(const std::vector<Experience>& es);

  // The run history: stores one run in its own transaction (InputError for non-finite scores,
  // an empty robot, track or mode); all runs, oldest first.
  // The run's trace is stored with it (s_m ascending, every value finite).
  std::int64_t storeRun(const RunEntry& r);
  // Without their traces (a history may hold thousands of runs): runTrace(id) reads one.
  std::vector<RunEntry> runs() const;
  // The score trace of run `id` (empty for a run stored before schema version 3); InputError
  // naming the library for an unknown id or a malformed row.
  std::vector<RunTracePoint> runTrace(std::int64_t id) const;

  // "ok" or SQLite's description of the damage.
  std::string integrityCheck() const;
  std::string metaValue(const std::string& key) const;
  void setMetaValue(const std::string& key, const std::string& value);

  // The case-based configurator's context exponent measured for this knowledge (meta key
  // context_exponent: s_c = s_a s_z^G, CaseQuery::context_exponent), written by `ebba kb
  // standard` from its recipe; none when not set (then eq. 5.2's G = 1). InputError naming the
  // library for a stored value that is not a number in [1, 1000].
  std::optional<double> contextExponent() const;
  double effectiveContextExponent() const;  // contextExponent(), else eq. 5.2's 1
  void setContextExponent(double g);        // InputError outside [1, 1000]
  void clearContextExponent();              // back to eq. 5.2

 private:
  struct Impl;
  explicit BehaviorLibrary(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace ebba::adaptation
