// Track files: the shipped tracks load and match thesis 4.4.1; defaults; bad input gives an
// InputError naming the file, the line and the reason.
#include <gtest/gtest.h>

#include <cmath>

#include "core/resources.h"
#include "sim/track.h"

using namespace ebba;
using namespace ebba::sim;

namespace {

std::string data(const std::string& name) {
  return std::string(EBBA_TEST_DATA_DIR) + "/" + name;
}

// Loads `file` expecting an InputError; returns it.
InputError loadError(const std::string& file) {
  try {
    loadTrack(file);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << file << " loaded without error";
  return InputError(file, 0, "no error");
}

#define EXPECT_CONTAINS(text, part)                          \
  EXPECT_NE(std::string(text).find(part), std::string::npos) \
      << "'" << (text) << "' lacks '" << (part) << "'"

template <typename T>
std::vector<const T*> elementsOf(const TrackSpec& t) {
  std::vector<const T*> v;
  for (const auto& e : t.elements) {
    if (const T* p = std::get_if<T>(&e.shape)) v.push_back(p);
  }
  return v;
}

}  // namespace

TEST(Track, EveryShippedTrackLoads) {
  for (const std::string name : {"flat", "drc", "indoor", "outdoor"}) {
    const TrackSpec t = loadTrack(resolveTrackFile(name));
    EXPECT_FALSE(t.name.empty()) << name;
    EXPECT_GT(t.description.size(), 20u) << name;
    EXPECT_GE(t.path.size(), 2u) << name;
    EXPECT_TRUE(t.bounds.contains(t.start.x, t.start.y)) << name;
    EXPECT_LT((t.path.front() - Eigen::Vector2d(t.start.x, t.start.y)).norm(), 0.5) << name;
  }
}

TEST(Track, FlatHasAnEmptyPlaneAndA90DegreeTurn) {
  const TrackSpec t = loadTrack(resolveTrackFile("flat"));
  EXPECT_TRUE(t.elements.empty());
  ASSERT_GE(t.path.size(), 3u);
  bool turn = false;
  for (size_t i = 2; i < t.path.size(); ++i) {
    const Eigen::Vector2d a = (t.path[i - 1] - t.path[i - 2]).normalized();
    const Eigen::Vector2d b = (t.path[i] - t.path[i - 1]).normalized();
    const double angle = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b)) * 180.0 / M_PI;
    if (std::fabs(angle - 90.0) < 1e-6) turn = true;  // a left turn of 90 deg
  }
  EXPECT_TRUE(turn);
}

TEST(Track, DrcMatchesThesis441) {
  const TrackSpec t = loadTrack(resolveTrackFile("drc"));
  const auto ramps = elementsOf<RampElement>(t);
  ASSERT_FALSE(ramps.empty());
  EXPECT_NEAR(ramps[0]->angle_deg, 15.0, 1e-12);
  const auto steps = elementsOf<StepElement>(t);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_NEAR(steps[0]->height, 0.1, 1e-12);
  const auto fields = elementsOf<SteppingFieldElement>(t);
  ASSERT_GE(fields.size(), 2u);
  int flat = 0, inclined = 0;
  for (const auto* f : fields) {
    EXPECT_NEAR(f->cell_size, 0.39, 1e-12);
    EXPECT_NEAR(f->min_height, 0.1, 1e-12);
    EXPECT_NEAR(f->max_height, 0.1, 1e-12);
    EXPECT_GE(f->ny * f->cell_size, 1.2 - 1e-9);  // a ~0.8 m wide hexapod fits
    if (f->incline_deg == 0.0) ++flat;
    if (std::fabs(f->incline_deg) == 15.0) ++inclined;
  }
  EXPECT_GE(flat, 1);
  EXPECT_GE(inclined, 1);
  EXPECT_GE(t.pathLength(), 10.0);
  EXPECT_LE(t.pathLength(), 14.0);
}

TEST(Track, IndoorAndOutdoorHaveTheirObstacles) {
  const TrackSpec in = loadTrack(resolveTrackFile("indoor"));
  double steepest = 0.0;
  for (const auto* r : elementsOf<RampElement>(in)) {
    steepest = std::max({steepest, r->angle_deg, r->descent_angle_deg});
  }
  EXPECT_NEAR(steepest, 35.0, 1e-12);
  bool pallet = false;
  for (const auto* b : elementsOf<BoxElement>(in)) {
    pallet |= std::fabs(b->size.z() - 0.144) < 1e-12 &&
              std::fabs(b->size.x() * b->size.y() - 1.2 * 0.8) < 1e-9;
  }
  EXPECT_TRUE(pallet);
  bool random_field = false;
  for (const auto* f : elementsOf<SteppingFieldElement>(in)) {
    random_field |= f->max_height > f->min_height;
  }
  EXPECT_TRUE(random_field);

  const TrackSpec out = loadTrack(resolveTrackFile("outdoor"));
  EXPECT_FALSE(elementsOf<RailsElement>(out).empty());
  EXPECT_FALSE(elementsOf<StairsElement>(out).empty());
  for (const auto* s : elementsOf<StairsElement>(out)) EXPECT_LE(s->rise, 0.12);
  std::set<HeightfieldKind> kinds;
  for (const auto* h : elementsOf<HeightfieldElement>(out)) kinds.insert(h->kind);
  EXPECT_TRUE(kinds.count(HeightfieldKind::Gravel));
  EXPECT_TRUE(kinds.count(HeightfieldKind::Hill));
  EXPECT_GE(elementsOf<BoxElement>(out).size(), 5u);  // scattered stones
  EXPECT_EQ(out.scoring.accuracy_m[0], 0.1);
}

TEST(Track, DefaultsAndScoringLimits) {
  const TrackSpec t = loadTrack(YamlNode::loadString(
      "name: d\nstart: {x: 0, y: 0}\nbounds: {x: [-1, 5], y: [-1, 1]}\npath: [[0, 0], [4, 0]]\n"
      "scoring: {accuracy_m: [0.05, 0.4]}\n",
      "defaults.yaml"));
  EXPECT_DOUBLE_EQ(t.ground.mu, 1.0);
  EXPECT_DOUBLE_EQ(t.start.yaw_deg, 0.0);
  EXPECT_DOUBLE_EQ(t.scoring.accuracy_m[0], 0.05);
  EXPECT_DOUBLE_EQ(t.scoring.stability_dsa_deg[0], 30.0);
  EXPECT_DOUBLE_EQ(t.pathLength(), 4.0);
  // Thesis 5.3.1: 100% at <= 0.1 m, 0% at >= 0.5 m; dsa 30 deg = 100%, 0 deg = 0%.
  const ScoringLimits s;
  EXPECT_DOUBLE_EQ(ScoringLimits::normalize(0.05, s.accuracy_m), 1.0);
  EXPECT_DOUBLE_EQ(ScoringLimits::normalize(0.3, s.accuracy_m), 0.5);
  EXPECT_DOUBLE_EQ(ScoringLimits::normalize(0.7, s.accuracy_m), 0.0);
  EXPECT_DOUBLE_EQ(ScoringLimits::normalize(15.0, s.stability_dsa_deg), 0.5);
  EXPECT_DOUBLE_EQ(ScoringLimits::normalize(1.05, {0.7, 1.4}), 0.5);
}

// The efficiency limits moved to the robot (robot.yaml `scoring`): a track that still sets them
// is an error naming the line and where they belong now, not a table silently used.
TEST(Track, EfficiencyLimitsInATrackAreAnErrorNamingTheRobotFile) {
  for (const char* key : {"efficiency_wh_per_m: {hexapod: [0.7, 1.4]}", "power_w: [150, 300]"}) {
    try {
      loadTrack(YamlNode::loadString(
          std::string("name: d\nstart: {x: 0, y: 0}\nbounds: {x: [-1, 5], y: [-1, 1]}\n"
                      "path: [[0, 0], [4, 0]]\nscoring:\n  accuracy_m: [0.1, 0.5]\n  ") +
              key + "\n",
          "old.yaml"));
      ADD_FAILURE() << "no error for " << key;
    } catch (const InputError& e) {
      EXPECT_CONTAINS(e.what(), "old.yaml:7");
      EXPECT_CONTAINS(e.what(), "robot.yaml");
    }
  }
}

TEST(Track, SteppingFieldHeightsAreSeeded) {
  SteppingFieldElement f;
  f.nx = 4;
  f.ny = 5;
  f.min_height = 0.02;
  f.max_height = 0.12;
  f.seed = 9;
  const auto a = f.cellHeights();
  EXPECT_EQ(a, f.cellHeights());
  f.seed = 10;
  EXPECT_NE(a, f.cellHeights());
  for (double h : a) {
    EXPECT_GE(h, 0.02);
    EXPECT_LT(h, 0.12);
  }
}

TEST(TrackErrors, MalformedYamlNamesTheLine) {
  const InputError e = loadError(data("track_malformed.yaml"));
  EXPECT_CONTAINS(e.what(), "track_malformed.yaml");
  EXPECT_CONTAINS(e.what(), "YAML syntax");
  EXPECT_GE(e.line(), 4);  // the unclosed list opens on line 4
  EXPECT_LE(e.line(), 5);
}

TEST(TrackErrors, MissingFile) {
  const InputError e = loadError(data("no_such_track.yaml"));
  EXPECT_CONTAINS(e.what(), "no_such_track.yaml");
  EXPECT_CONTAINS(e.what(), "cannot open");
  EXPECT_THROW(resolveTrackFile("no_such_shipped_track"), InputError);
}

TEST(TrackErrors, UnknownElementTypeIsNamedWithItsLine) {
  const InputError e = loadError(data("track_unknown_type.yaml"));
  EXPECT_CONTAINS(e.what(), "track_unknown_type.yaml:9:");
  EXPECT_CONTAINS(e.what(), "unknown element type 'trampoline'");
  EXPECT_CONTAINS(e.what(), "stepping_field");  // lists the known types
}

TEST(TrackErrors, UnknownFieldIsNamedWithItsLine) {
  const InputError e = loadError(data("track_unknown_field.yaml"));
  EXPECT_CONTAINS(e.what(), "track_unknown_field.yaml:11:");
  EXPECT_CONTAINS(e.what(), "unknown field 'elements[0].hieght_offset'");
}

TEST(TrackErrors, MissingFieldIsNamed) {
  const InputError e = loadError(data("track_missing_field.yaml"));
  EXPECT_CONTAINS(e.what(), "track_missing_field.yaml:6:");
  EXPECT_CONTAINS(e.what(), "missing field 'elements[0].length'");
}

TEST(TrackErrors, StringWhereANumberIsExpected) {
  const InputError e = loadError(data("track_wrong_type.yaml"));
  EXPECT_CONTAINS(e.what(), "track_wrong_type.yaml:9:");
  EXPECT_CONTAINS(e.what(), "elements[0].rise");
  EXPECT_CONTAINS(e.what(), "'high' is not a number");
}

TEST(TrackErrors, PathWithFewerThanTwoPoints) {
  const InputError e = loadError(data("track_short_path.yaml"));
  EXPECT_CONTAINS(e.what(), "track_short_path.yaml:5:");
  EXPECT_CONTAINS(e.what(), "the path needs at least 2 points, got 1");
}

TEST(TrackErrors, NegativeSize) {
  const InputError e = loadError(data("track_negative_size.yaml"));
  EXPECT_CONTAINS(e.what(), "track_negative_size.yaml:8:");
  EXPECT_CONTAINS(e.what(), "elements[0].size");
  EXPECT_CONTAINS(e.what(), "must be positive");
}

TEST(TrackErrors, BadHeightfieldCsvNamesBothFiles) {
  const InputError e = loadError(data("track_bad_csv.yaml"));
  EXPECT_CONTAINS(e.what(), "heights_bad.csv:3:");
  EXPECT_CONTAINS(e.what(), "'abc' is not a number");
  EXPECT_CONTAINS(e.what(), "track_bad_csv.yaml:6");
}

TEST(TrackErrors, InlineValidation) {
  auto reason = [](const std::string& body) -> std::string {
    try {
      loadTrack(
          YamlNode::loadString("name: x\nstart: {x: 0, y: 0}\nbounds: {x: [-1, 5], y: [-1, 1]}\n"
                               "path: [[0, 0], [4, 0]]\n" +
                                   body,
                               "inline.yaml"));
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_CONTAINS(reason("elements:\n  - {type: ramp, start: [0, 0], angle_deg: -5, length: 1, "
                         "width: 1}\n"),
                  "angle_deg': must be positive");
  EXPECT_CONTAINS(reason("elements:\n  - {type: rails, start: [0, 0], length: 1, height: 0.05, "
                         "orientation: diagonal}\n"),
                  "must be 'across' or 'along'");
  EXPECT_CONTAINS(reason("elements:\n  - {type: stepping_field, center: [0, 0], cells: [2, 2]}\n"),
                  "either 'heights");
  EXPECT_CONTAINS(reason("elements:\n  - {type: heightfield, center: [0, 0], size: [1, 1], "
                         "kind: lava}\n"),
                  "unknown heightfield kind 'lava'");
  EXPECT_CONTAINS(reason("elements:\n  - {type: heightfield, center: [0, 0], size: [1, 1], "
                         "kind: hill, amplitude: 0.1, seed: 3}\n"),
                  "unknown field 'elements[0].seed'");
  EXPECT_CONTAINS(reason("elements:\n  - {type: stairs, start: [0, 0], count: 2.5, rise: 0.1, "
                         "run: 0.3, width: 1}\n"),
                  "expected an integer");
  EXPECT_CONTAINS(reason("scoring: {accuracy_m: [0.1, 0.1]}\n"), "must differ");
  EXPECT_CONTAINS(reason("ground: {friction: 0.5}\n"), "unknown field 'ground.friction'");
  EXPECT_CONTAINS(reason("ground: {soft_cfm: 1e-5}\n"), "per-step value; give stiffness");
  EXPECT_CONTAINS(reason("ground: {stiffness: -1}\n"), "ground.stiffness");
  EXPECT_CONTAINS(reason("ground: {damping: -1}\n"), "ground.damping");
  EXPECT_EQ(reason("ground: {mu: 0.8, stiffness: 1e6, damping: 1e3}\n"), "no error");
  EXPECT_CONTAINS(reason("elements:\n  - {type: box, center: [9, 0, 0], size: [1, 1, 1]}\n"
                         "start2: 1\n"),
                  "unknown field 'start2'");
  EXPECT_CONTAINS(reason("elements: {type: box}\n"), "expected a list of elements");
  EXPECT_EQ(reason(""), "no error");
}
