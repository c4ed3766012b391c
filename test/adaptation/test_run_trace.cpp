// Two runs' score traces read at the same path distance (adaptation/run_trace.h).
#include "adaptation/run_trace.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace ebba::adaptation;

namespace {

RunTracePoint at(double s, double t, double overall, int failures = 0) {
  RunTracePoint p;
  p.s_m = s;
  p.t_s = t;
  p.overall = overall;
  p.accuracy = 100.0 - overall;
  p.failures = failures;
  return p;
}

}  // namespace

TEST(RunTrace, ReadsLinearlyBetweenPointsAndNothingOutsideTheTrace) {
  const std::vector<RunTracePoint> t = {at(0.0, 0.0, 20.0), at(2.0, 10.0, 60.0, 1),
                                        at(4.0, 30.0, 40.0, 1)};
  const auto mid = traceAt(t, 1.0);
  ASSERT_TRUE(mid);
  EXPECT_DOUBLE_EQ(mid->overall, 40.0);
  EXPECT_DOUBLE_EQ(mid->accuracy, 60.0);
  EXPECT_DOUBLE_EQ(mid->t_s, 5.0);
  EXPECT_EQ(mid->failures, 0);  // the earlier point's count: the failure happened by 2 m
  EXPECT_DOUBLE_EQ(traceAt(t, 3.5)->overall, 45.0);
  EXPECT_EQ(traceAt(t, 3.5)->failures, 1);
  EXPECT_DOUBLE_EQ(traceAt(t, 4.0)->overall, 40.0);
  EXPECT_FALSE(traceAt(t, 4.01));
  EXPECT_FALSE(traceAt(t, -0.01));
  EXPECT_FALSE(traceAt(t, std::nan("")));
  EXPECT_FALSE(traceAt({}, 0.0));
}

TEST(RunTrace, ComparesOverTheCommonPathWithTheMeanLeadByDistance) {
  // A holds 50; B rises from 40 to 70 over 0..3 m and goes on to 6 m.
  const std::vector<RunTracePoint> a = {at(0.0, 0.0, 50.0), at(3.0, 30.0, 50.0)};
  const std::vector<RunTracePoint> b = {at(0.0, 0.0, 40.0), at(3.0, 20.0, 70.0),
                                        at(6.0, 40.0, 70.0)};
  const TraceComparison c = compareTraces(a, b, 1.0);
  EXPECT_DOUBLE_EQ(c.common_m, 3.0);
  ASSERT_EQ(c.rows.size(), 4u);  // 0, 1, 2, 3 m
  EXPECT_DOUBLE_EQ(c.rows[1].s_m, 1.0);
  EXPECT_DOUBLE_EQ(c.rows[1].b.overall, 50.0);
  EXPECT_DOUBLE_EQ(c.rows[1].a.t_s, 10.0);
  // B - A goes linearly from -10 to +20: mean +5, end +20, one change of the lead, at 1 m.
  EXPECT_NEAR(c.mean_difference, 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.end_difference, 20.0);
  ASSERT_EQ(c.lead_changes_m.size(), 1u);
  EXPECT_NEAR(c.lead_changes_m[0], 1.0, 1e-12);
  // The mean does not depend on the step the rows are printed at.
  const TraceComparison coarse = compareTraces(a, b, 10.0);
  ASSERT_EQ(coarse.rows.size(), 2u);  // 0 and the end, 3 m
  EXPECT_NEAR(coarse.mean_difference, 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(coarse.end_difference, 20.0);
  // Level for a stretch, then the other way: the change is where they drew level.
  const std::vector<RunTracePoint> c1 = {at(0.0, 0.0, 60.0), at(1.0, 1.0, 50.0), at(2.0, 2.0, 50.0),
                                         at(3.0, 3.0, 40.0)};
  const std::vector<RunTracePoint> flat50 = {at(0.0, 0.0, 50.0), at(3.0, 3.0, 50.0)};
  const TraceComparison level = compareTraces(flat50, c1, 1.0);
  ASSERT_EQ(level.lead_changes_m.size(), 1u);
  EXPECT_DOUBLE_EQ(level.lead_changes_m[0], 1.0);
  // The score chosen: accuracy is 100 - overall here, so the lead turns round.
  for (size_t i = 0; i < kTraceScores.size(); ++i)
    EXPECT_EQ(static_cast<size_t>(kTraceScores[i].score), i);  // the table is in enum order
  EXPECT_STREQ(traceScoreName(TraceScore::Efficiency), "efficiency");
  const TraceComparison acc = compareTraces(a, b, 1.0, TraceScore::Accuracy);
  EXPECT_NEAR(acc.mean_difference, -5.0, 1e-12);
}

TEST(RunTrace, TheEndOfTheCommonPathIsAlwaysARowAndNoCommonPathGivesNone) {
  const std::vector<RunTracePoint> a = {at(0.5, 0.0, 50.0), at(2.25, 20.0, 50.0)};
  const std::vector<RunTracePoint> b = {at(0.0, 0.0, 60.0), at(5.0, 20.0, 60.0)};
  const TraceComparison c = compareTraces(a, b, 1.0);
  ASSERT_EQ(c.rows.size(), 4u);  // 0.5 (the start of A), 1, 2, 2.25 (the end of A)
  EXPECT_DOUBLE_EQ(c.rows.front().s_m, 0.5);
  EXPECT_DOUBLE_EQ(c.rows.back().s_m, 2.25);
  EXPECT_DOUBLE_EQ(c.mean_difference, 10.0);
  EXPECT_TRUE(c.lead_changes_m.empty());

  const std::vector<RunTracePoint> later = {at(3.0, 0.0, 50.0), at(4.0, 5.0, 50.0)};
  const TraceComparison none = compareTraces(a, later, 1.0);
  EXPECT_TRUE(none.rows.empty());
  EXPECT_TRUE(std::isnan(none.mean_difference));
  EXPECT_THROW(compareTraces(a, b, 0.0), std::invalid_argument);
  EXPECT_THROW(compareTraces(a, b, std::nan("")), std::invalid_argument);
}
