#include "adaptation/run_trace.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ebba::adaptation {

const char* traceScoreName(TraceScore score) {
  return kTraceScores[static_cast<size_t>(score)].name;
}

double scoreOf(const RunTracePoint& p, TraceScore score) {
  switch (score) {
    case TraceScore::Overall:
      return p.overall;
    case TraceScore::Accuracy:
      return p.accuracy;
    case TraceScore::Efficiency:
      return p.efficiency;
    case TraceScore::Stability:
      return p.stability;
  }
  return p.overall;
}

std::optional<RunTracePoint> traceAt(const std::vector<RunTracePoint>& trace, double s_m) {
  if (trace.empty() || !std::isfinite(s_m) || s_m < trace.front().s_m || s_m > trace.back().s_m)
    return std::nullopt;
  // The first point at or beyond s_m (traces are s_m ascending).
  const auto hi = std::lower_bound(trace.begin(), trace.end(), s_m,
                                   [](const RunTracePoint& p, double s) { return p.s_m < s; });
  if (hi == trace.begin() || hi->s_m == s_m) return *hi;
  const RunTracePoint& p0 = *(hi - 1);
  const RunTracePoint& p1 = *hi;
  const double w = (s_m - p0.s_m) / (p1.s_m - p0.s_m);
  const auto lerp = [w](double x0, double x1) { return x0 + w * (x1 - x0); };
  RunTracePoint p = p0;
  p.s_m = s_m;
  p.t_s = lerp(p0.t_s, p1.t_s);
  p.accuracy = lerp(p0.accuracy, p1.accuracy);
  p.efficiency = lerp(p0.efficiency, p1.efficiency);
  p.stability = lerp(p0.stability, p1.stability);
  p.overall = lerp(p0.overall, p1.overall);
  return p;
}

TraceComparison compareTraces(const std::vector<RunTracePoint>& a,
                              const std::vector<RunTracePoint>& b, double step_m,
                              TraceScore score) {
  if (!(step_m > 0.0) || !std::isfinite(step_m))
    throw std::invalid_argument("compareTraces: the step must be a positive distance");
  TraceComparison c;
  c.mean_difference = c.end_difference = std::numeric_limits<double>::quiet_NaN();
  if (a.empty() || b.empty()) return c;
  const double from = std::max(a.front().s_m, b.front().s_m);
  const double to = std::min(a.back().s_m, b.back().s_m);
  if (to < from) return c;
  c.common_m = to - from;
  const auto add = [&](double s) {
    const auto pa = traceAt(a, s), pb = traceAt(b, s);
    if (pa && pb) c.rows.push_back({s, *pa, *pb});
  };
  const double first = std::ceil(from / step_m) * step_m;
  if (first > from) add(from);
  for (long k = 0;; ++k) {
    const double s = first + k * step_m;
    if (s > to) break;
    add(s);
  }
  if (c.rows.empty() || c.rows.back().s_m < to) add(to);
  // The mean lead and its changes from the traces themselves, not the rows: the difference of
  // two piecewise-linear traces is linear between the union of their points, so the trapezoid
  // rule over that union is exact whatever step the rows are printed at.
  std::vector<double> knots = {from, to};
  for (const auto* t : {&a, &b}) {
    for (const RunTracePoint& p : *t) {
      if (p.s_m > from && p.s_m < to) knots.push_back(p.s_m);
    }
  }
  std::sort(knots.begin(), knots.end());
  knots.erase(std::unique(knots.begin(), knots.end()), knots.end());
  const auto diff = [&](double s) {
    return scoreOf(*traceAt(b, s), score) - scoreOf(*traceAt(a, s), score);
  };
  if (knots.size() == 1) {
    c.mean_difference = diff(knots.front());
  } else {
    double area = 0.0;
    for (size_t i = 1; i < knots.size(); ++i)
      area += 0.5 * (diff(knots[i - 1]) + diff(knots[i])) * (knots[i] - knots[i - 1]);
    c.mean_difference = area / c.common_m;
  }
  c.end_difference = diff(to);
  // Where the lead changes hands: the zero of the (linear) difference between two knots, or
  // the first knot where the runs drew level before the other one led.
  int sign = 0;
  double last_s = from, last_d = 0.0;
  double level_at = std::numeric_limits<double>::quiet_NaN();
  for (double s : knots) {
    const double d = diff(s);
    const int now = d > 0.0 ? 1 : d < 0.0 ? -1 : 0;
    if (now == 0) {
      if (sign != 0 && std::isnan(level_at)) level_at = s;
    } else {
      if (sign != 0 && now != sign) {
        c.lead_changes_m.push_back(
            std::isnan(level_at) ? last_s + last_d / (last_d - d) * (s - last_s) : level_at);
      }
      sign = now;
      level_at = std::numeric_limits<double>::quiet_NaN();
    }
    last_s = s;
    last_d = d;
  }
  return c;
}

}  // namespace ebba::adaptation
