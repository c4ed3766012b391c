// Comparing two runs where they were: the score traces the library keeps (table run_trace) read
// at the same path distance, for `ebba kb stats --runs --compare` and the station's comparison.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "adaptation/knowledge_base.h"

namespace ebba::adaptation {

enum class TraceScore { Overall, Accuracy, Efficiency, Stability };

// Every score with its name ("overall", "accuracy", "efficiency", "stability"), in enum order:
// the one table the command line, the JSON and the station read.
struct TraceScoreInfo {
  TraceScore score;
  const char* name;
};
constexpr std::array<TraceScoreInfo, 4> kTraceScores = {{{TraceScore::Overall, "overall"},
                                                         {TraceScore::Accuracy, "accuracy"},
                                                         {TraceScore::Efficiency, "efficiency"},
                                                         {TraceScore::Stability, "stability"}}};
const char* traceScoreName(TraceScore score);

double scoreOf(const RunTracePoint& p, TraceScore score);

// The run's scores when it had covered `s_m` of its path: linear between the two points around
// it (failures and time as the earlier point had them, time interpolated); nullopt before the
// first point or beyond the last.
std::optional<RunTracePoint> traceAt(const std::vector<RunTracePoint>& trace, double s_m);

struct TraceComparisonRow {
  double s_m = 0.0;
  RunTracePoint a, b;
};

struct TraceComparison {
  std::vector<TraceComparisonRow> rows;  // every step_m of the path both covered, and its end
  double common_m = 0.0;                 // path covered by both traces
  // Of the score, b - a, in points, averaged by distance over the common path (exact for the
  // piecewise-linear traces, whatever step_m; NaN: no common path).
  double mean_difference = 0.0;
  double end_difference = 0.0;  // b - a at the end of the common path
  // Where b's lead changed sign along the common path (metres, ascending; at trace points).
  std::vector<double> lead_changes_m;
};

// Both traces at 0, step_m, 2 step_m, ... up to the end of the shorter one (which is always a
// row). step_m must be positive.
TraceComparison compareTraces(const std::vector<RunTracePoint>& a,
                              const std::vector<RunTracePoint>& b, double step_m,
                              TraceScore score = TraceScore::Overall);

}  // namespace ebba::adaptation
