// Experience: the record of one evaluation cycle (thesis 1.2, 4.1): the behavior b that was
// applied, the state context z and the performance p it produced, and where it came from.
#pragma once

#include <cstdint>
#include <string>

#include "adaptation/features.h"
#include "control/behavior.h"

namespace ebba::adaptation {

// How the behaviors of a knowledge base were chosen (thesis 4.4.2): by an operator or by the
// automated behavior evaluation / the behavior configurator.
enum class Selection { Manual, Auto };
const char* selectionName(Selection s);  // "manual", "auto"
bool parseSelection(const std::string& s, Selection* out);

struct Experience {
  control::Behavior b;
  Context z{};
  Performance p{};
  // Which knowledge base it belongs to (thesis 4.2, Table 4.1): robot, setup, action and motion
  // controller, plus the kind of behavior selection and a label ("op1", "exp", "walk").
  std::string robot, setup, action, motion_controller;
  Selection selection = Selection::Manual;
  std::string label;
  std::string operator_name, session, track;
  std::string wall_time;        // ISO-8601 UTC, "2024-05-01T12:00:00.000Z"; empty: now, on store
  double sim_time = 0.0;        // simulated time at the end of the cycle (s)
  double cycle_duration = 0.0;  // the evaluation cycle's duration (s)
  // Set when read from a library.
  std::int64_t id = 0, behavior_id = 0;
};

// The current time as ISO-8601 UTC with milliseconds.
std::string isoUtcNow();
// True for "YYYY-MM-DDTHH:MM:SS[.fraction]Z".
bool isIsoUtc(const std::string& s);

}  // namespace ebba::adaptation
