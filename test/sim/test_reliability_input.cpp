// Hostile or mistaken YAML and track files: a document that ends early (a dedent, a '---'), a
// repeated key, and track sizes that ODE cannot build (it aborts the process on them) are
// InputErrors naming the file, the line and the field.
#include <gtest/gtest.h>

#include <string>

#include "core/input_error.h"
#include "core/yaml_reader.h"
#include "sim/track.h"

using namespace ebba;
using namespace ebba::sim;

namespace {

// The InputError of `f`, or a failure.
template <typename F>
InputError errorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("none");
}

TEST(YamlStructure, ADedentBelowTheFirstLineIsAnErrorNotTheEnd) {
  // A behavior preset whose first line is indented: yaml-cpp would end the document at the
  // dedent and drop 'bogus_param' without a word.
  const InputError e =
      errorOf([] { YamlNode::loadString("  t_cycle: 3.0\nbogus_param: 1\n", "b.yaml"); });
  EXPECT_EQ(e.file(), "b.yaml");
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(std::string(e.what()).find("goes on after its YAML document ends"), std::string::npos)
      << e.what();
}

TEST(YamlStructure, ASecondDocumentIsAnError) {
  // The line of the second document: its '---', or its first line after a '...'.
  const std::vector<std::pair<const char*, int>> cases = {{"a: 1\n---\nb: 2\n", 2},
                                                          {"a: 1\n...\nb: 2\n", 3}};
  for (const auto& c : cases) {
    const InputError e = errorOf([&] { YamlNode::loadString(c.first, "s.yaml"); });
    EXPECT_EQ(e.line(), c.second) << c.first;
  }
  // A text that starts with ',' made yaml-cpp's LoadAll loop forever (found by fuzzing).
  EXPECT_THROW(YamlNode::loadString(",,,\n# x\n", "c.yaml"), InputError);
  // A leading '---' (one document) and comments around it are fine.
  EXPECT_EQ(YamlNode::loadString("# c\n---\na: 1\n# end\n", "ok.yaml")["a"].asInt(), 1);
}

TEST(YamlStructure, ARepeatedKeyIsAnErrorAtTheRepeat) {
  InputError e = errorOf([] { YamlNode::loadString("a: 1\nb: 2\na: 3\n", "d.yaml"); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("field 'a' is given twice"), std::string::npos) << e.what();
  e = errorOf([] { YamlNode::loadString("outer:\n  list:\n    - {x: 1, x: 2}\n", "n.yaml"); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("outer.list[0].x"), std::string::npos) << e.what();
}

TEST(YamlStructure, AListAsAKeyIsAnInputError) {
  // Found by fuzzing the track parser: yaml-cpp's BadConversion escaped as a crash.
  const InputError e =
      errorOf([] { YamlNode::loadString("a: 1\n[x, y]: 2\n", "k.yaml").requireKnownKeys({"a"}); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(std::string(e.what()).find("a map key must be a name"), std::string::npos) << e.what();
}

TEST(YamlStructure, AliasBombsAreBounded) {
  // Each level doubles the nodes a walk would visit: 2^40 without a bound.
  std::string text = "a0: &a0 [1, 1]\n";
  for (int i = 1; i <= 40; ++i) {
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [*a" + std::to_string(i - 1) +
            ", *a" + std::to_string(i - 1) + "]\n";
  }
  const InputError e = errorOf([&] { YamlNode::loadString(text, "bomb.yaml"); });
  EXPECT_NE(std::string(e.what()).find("too many nodes"), std::string::npos) << e.what();
}

std::string trackWith(const std::string& element) {
  return "name: t\nstart: {x: 0, y: 0}\nbounds: {x: [-1, 20], y: [-5, 5]}\n"
         "path: [[0, 0], [10, 0]]\nelements:\n  - " +
         element + "\n";
}

TEST(TrackLimits, SizesOdeCannotBuildAreRefusedWithTheField) {
  struct Case {
    std::string element, field;
  };
  const std::vector<Case> cases = {
      {"{type: ramp, start: [1, 0], angle_deg: 10, length: 1e19, width: 1}", "length"},
      {"{type: ramp, start: [1, 0], angle_deg: 60, length: 900, width: 1}", "length"},
      {"{type: box, center: [1, 0, 0], size: [1, 1e300, 1]}", "size"},
      {"{type: box, center: [1e12, 0, 0], size: [1, 1, 1]}", "center"},
      {"{type: box, center: [1, 0, 0], size: [1, 1, 1], yaw_deg: 1e200}", "yaw_deg"},
      {"{type: step, start: [1, 0], height: 1e10, length: 1, width: 1}", "height"},
      {"{type: stairs, start: [1, 0], count: 5000, rise: 0.5, run: 0.3, width: 1}", "count"},
      {"{type: rails, start: [1, 0], length: 1, count: 9000, spacing: 0.5, height: 0.1}", "count"},
      {"{type: heightfield, kind: hill, center: [5, 0], size: [4, 4], resolution: 1e-9, "
       "amplitude: 0.1}",
       "resolution"},
      {"{type: heightfield, kind: noise, center: [5, 0], size: [4, 4], amplitude: 1e9}",
       "amplitude"},
      {"{type: stepping_field, center: [5, 0], cells: [100, 100], cell_size: 50, height: 0.1}",
       "cells"},
      {"{type: box, center: [1, 0, 0], size: [1, 1, 1], mu: 1e30}", "mu"},
  };
  for (const auto& c : cases) {
    const InputError e =
        errorOf([&] { loadTrack(YamlNode::loadString(trackWith(c.element), "t.yaml")); });
    EXPECT_EQ(e.file(), "t.yaml") << c.element;
    EXPECT_EQ(e.line(), 6) << c.element << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find("'elements[0]." + c.field + "'"), std::string::npos)
        << c.element << ": " << e.what();
  }
  // The largest allowed values still load.
  EXPECT_NO_THROW(loadTrack(YamlNode::loadString(
      trackWith("{type: ramp, start: [1, 0], angle_deg: 5, length: 1000, width: 1000}"),
      "t.yaml")));
}

TEST(TrackLimits, BoundsAndCoordinatesAreBounded) {
  const InputError e = errorOf([] {
    loadTrack(
        YamlNode::loadString("name: t\nstart: {x: 0, y: 0}\nbounds: {x: [-1, 1e15], y: "
                             "[-5, 5]}\npath: [[0, 0], [10, 0]]\n",
                             "b.yaml"));
  });
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("bounds.x"), std::string::npos) << e.what();
}

}  // namespace
