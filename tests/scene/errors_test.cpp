// Each class of error: message, key and exact line:column (1-based).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/scene/scene.h"
#include "tests/scene/test_util.h"

namespace hapticd::scene {
namespace {

using test::errors_of;
using testing::HasSubstr;

// Exactly one error; checks where it is and what it says.
void expect_one(const std::string& yaml, int line, int column, const std::string& key,
                const std::string& message_part) {
  const auto errs = errors_of(yaml);
  ASSERT_EQ(errs.size(), 1u) << (errs.empty() ? "" : SceneError(errs).what());
  EXPECT_EQ(errs[0].where.file, "inline.yaml");
  EXPECT_EQ(errs[0].where.line, line) << errs[0].str();
  EXPECT_EQ(errs[0].where.column, column) << errs[0].str();
  EXPECT_EQ(errs[0].key, key) << errs[0].str();
  EXPECT_THAT(errs[0].message, HasSubstr(message_part));
}

constexpr const char* kHead = "format: hapticd-scene/1\n";

TEST(SceneErrors, UnknownKeySuggestsTheClosest) {
  expect_one(std::string(kHead) + "materials:\n  soft: {stifness: 100}\n", 3, 10, "stifness",
             "did you mean 'stiffness'?");
  expect_one(std::string(kHead) + "lop: {rate_hz: 100}\n", 2, 1, "lop", "did you mean 'loop'?");
  // Nothing close: no suggestion.
  const auto errs = errors_of(std::string(kHead) + "zzzzzz: 1\n");
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_THAT(errs[0].message, testing::Not(HasSubstr("did you mean")));
}

TEST(SceneErrors, WrongType) {
  expect_one(std::string(kHead) + "loop:\n  rate_hz: fast\n", 3, 12, "rate_hz",
             "expected a number in (0, 100000] (Hz), got 'fast'");
  expect_one(std::string(kHead) + "outputs: {plots: maybe}\n", 2, 18, "plots", "expected true or false");
  expect_one(std::string(kHead) + "entities: {name: a}\n", 2, 11, "entities", "expected a list of entities");
  expect_one(std::string(kHead) + "hand: [1, 2]\n", 2, 7, "hand", "expected a map");
  expect_one(std::string(kHead) + "entities:\n  - name: a\n    transform: {position: [0, 0]}\n", 4, 27, "position",
             "expected a list of 3 numbers");
}

TEST(SceneErrors, NegativeValues) {
  expect_one(std::string(kHead) +
                 "entities:\n  - name: box\n    collider: {type: box, half_extents: [0.1, 0.1, 0.1]}\n    rigid_body: "
                 "{type: dynamic, mass: -1}\n",
             5, 39, "mass", "expected a number > 0 (kg), got '-1'");
  expect_one(std::string(kHead) + "materials:\n  m: {stiffness: -5}\n", 3, 18, "stiffness", "> 0 (N/m)");
  expect_one(std::string(kHead) + "entities:\n  - name: s\n    collider: {type: sphere, radius: -0.1}\n", 4, 38,
             "radius", "in (0, 1000] (m)");
  expect_one(std::string(kHead) + "entities:\n  - name: s\n    collider: {type: box, half_extents: [0.1, -0.1, 0.1]}\n",
             4, 47, "half_extents", "in (0, 1000] (m)");
}

TEST(SceneErrors, MissingRequiredKeys) {
  expect_one(
      std::string(kHead) +
          "entities:\n  - name: b\n    collider: {type: sphere, radius: 1}\n    rigid_body:\n      type: dynamic\n",
      6, 7, "mass", "missing required key");
  expect_one(std::string(kHead) + "entities:\n  - collider: {type: sphere, radius: 1}\n", 3, 5, "name",
             "missing required key");
  expect_one(std::string(kHead) + "entities:\n  - name: s\n    collider: {radius: 1}\n", 4, 15, "type",
             "missing required key");
  expect_one("loop: {rate_hz: 100}\n", 1, 1, "format", "missing required key");
}

TEST(SceneErrors, FormatVersion) {
  expect_one("format: hapticd-scene/2\nloop: {rate_hz: -1}\n", 1, 9, "format",
             "unsupported scene format 'hapticd-scene/2': this hapticd reads 'hapticd-scene/1'");
}

TEST(SceneErrors, BadEnumValues) {
  expect_one(std::string(kHead) + "hand: {sensor_layout: paper-13}\n", 2, 23, "sensor_layout",
             "did you mean 'paper-12'?");
  expect_one(std::string(kHead) + "filter: {name: madgwik}\n", 2, 16, "name", "did you mean 'madgwick'?");
  expect_one(std::string(kHead) + "entities:\n  - name: b\n    rigid_body: {type: dinamic}\n", 4, 24, "type",
             "did you mean 'dynamic'?");
  expect_one(std::string(kHead) + "glove: {driver: seriall}\n", 2, 17, "driver", "did you mean 'serial'?");
}

TEST(SceneErrors, DuplicatesAndReferences) {
  expect_one(std::string(kHead) + "entities:\n  - name: a\n  - name: a\n", 4, 5, "name",
             "duplicate entity name 'a' (first defined at line 3)");
  expect_one(std::string(kHead) + "loop: {rate_hz: 1, rate_hz: 2}\n", 2, 20, "rate_hz", "duplicate key");
  expect_one(std::string(kHead) + "materials: {wood: {stiffness: 1}}\nentities:\n  - {name: a, material: wod}\n", 4, 25,
             "material", "did you mean 'wood'?");
  expect_one(std::string(kHead) + "devices:\n  - {finger: index}\n  - {finger: index}\n", 4, 14, "finger",
             "a second device on the index finger");
}

TEST(SceneErrors, DriverOptionsAreTyped) {
  expect_one(std::string(kHead) + "glove:\n  options: {seed: 1.5}\n", 3, 19, "seed", "expected an integer");
  expect_one(std::string(kHead) + "glove:\n  options: {magnitud_uT: 48}\n", 3, 13, "magnitud_uT",
             "did you mean 'magnitude_uT'?");
  expect_one(std::string(kHead) + "glove:\n  options: {inclination_deg: 100}\n", 3, 30, "inclination_deg",
             "in [-90, 90]");
  expect_one(std::string(kHead) + "glove: {driver: \"serial:/dev/ttyUSB0@fast\"}\n", 2, 17, "driver",
             "baud rate 'fast' is not an integer number of bits/s");
  expect_one(std::string(kHead) + "glove: {driver: \"serial:/dev/ttyUSB0@100\"}\n", 2, 17, "driver",
             "is not an integer number of bits/s in 300");
  expect_one(std::string(kHead) + "devices:\n  - {finger: index, options: {x: 1}}\n", 3, 31, "x",
             "it takes no options");
}

TEST(SceneErrors, PhysicsConsistency) {
  expect_one(std::string(kHead) + "materials:\n  m: {stiffness: 1, static_friction: 0.2, dynamic_friction: 0.5}\n", 3,
             61, "dynamic_friction", "<= static_friction");
  expect_one(std::string(kHead) +
                 "entities:\n  - name: f\n    collider: {type: plane}\n    rigid_body: {type: dynamic, mass: 1}\n",
             5, 17, "rigid_body", "cannot have a plane");
  expect_one(std::string(kHead) + "entities:\n  - name: s\n    collider: {type: sphere, radius: 1, height: 2}\n", 4, 41,
             "height", "not used by a sphere collider");
}

TEST(SceneErrors, YamlSyntax) {
  const auto errs = errors_of(std::string(kHead) + "loop: {rate_hz: 100\n");
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_THAT(errs[0].message, HasSubstr("YAML syntax"));
  EXPECT_GT(errs[0].where.line, 0);
  EXPECT_EQ(errs[0].key, "");
}

TEST(SceneErrors, AllErrorsOfAFileAreCollected) {
  const std::string dir = std::getenv("HAPTICD_SOURCE_DIR") ? std::getenv("HAPTICD_SOURCE_DIR") : ".";
  try {
    load_scene(dir + "/scenes/tests/many_errors.yaml", test::with_drivers());
    FAIL() << "expected SceneError";
  } catch (const SceneError& e) {
    EXPECT_GE(e.diagnostics().size(), 12u);
    for (size_t i = 1; i < e.diagnostics().size(); ++i)
      EXPECT_LE(e.diagnostics()[i - 1].where.line, e.diagnostics()[i].where.line);
    EXPECT_THAT(e.what(), HasSubstr("many_errors.yaml:20:1: error: key 'outptus': unknown key"));
  }
}

TEST(SceneErrors, ErrorCountIsCapped) {
  std::string yaml(kHead);
  for (int i = 0; i < 150; ++i) yaml += "bad" + std::to_string(i) + ": 1\n";
  const auto errs = errors_of(yaml);
  ASSERT_EQ(errs.size(), 101u);
  EXPECT_EQ(errs.back().message, "... and 50 more errors (not shown)");
}

TEST(SceneErrors, MissingMeshFileIsNamed) {
  const auto errs =
      errors_of(std::string(kHead) + "entities:\n  - name: m\n    collider: {type: mesh, file: meshes/nope.obj}\n");
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(errs[0].key, "file");
  EXPECT_EQ(errs[0].where.line, 4);
  EXPECT_THAT(errs[0].message, HasSubstr("meshes/nope.obj"));
}

TEST(SceneErrors, DidYouMean) {
  EXPECT_EQ(did_you_mean("stifness", {"damping", "stiffness"}), " (did you mean 'stiffness'?)");
  EXPECT_EQ(did_you_mean("radius", {"radius"}), "");  // identical is not a typo
  EXPECT_EQ(did_you_mean("x", {"stiffness"}), "");
}

}  // namespace
}  // namespace hapticd::scene
