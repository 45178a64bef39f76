// The scene limits (engine/scene/README.md "Limits"): a file over one is refused by the streaming pass,
// at the first node over it, with the limit named; a file at the limits parses.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "engine/scene/limits.h"
#include "engine/scene/scene.h"
#include "tests/scene/test_util.h"

namespace hapticd::scene {
namespace {

using test::errors_of;
using testing::HasSubstr;

constexpr const char* kHead = "format: hapticd-scene/1\n";

// `n` spheres, one per line from line 3 on (entity i on line 3 + i).
std::string entities(std::size_t n) {
  std::string s = std::string(kHead) + "entities:\n";
  for (std::size_t i = 0; i < n; ++i)
    s += "  - {name: e" + std::to_string(i) + ", collider: {type: sphere, radius: 0.01}}\n";
  return s;
}

TEST(SceneLimits, EntitiesOverTheLimitAreRefusedAtTheFirstOneOver) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto errs = errors_of(entities(kMaxSceneEntities + 5));
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(errs[0].key, "entities");
  EXPECT_EQ(errs[0].where.line, static_cast<int>(3 + kMaxSceneEntities)) << errs[0].str();
  EXPECT_THAT(errs[0].message, HasSubstr("entity 10001 is over the limit of 10000 entities"));
  EXPECT_THAT(errs[0].message, HasSubstr("engine/scene/README.md, Limits"));
  EXPECT_LT(elapsed_s, 10.0);  // the pass alone (~0.1 s): no node tree, no entity read
}

TEST(SceneLimits, EntitiesAtTheLimitParse) {
  const SceneSpec s = test::parse(entities(kMaxSceneEntities));
  EXPECT_EQ(s.entities.size(), kMaxSceneEntities);
}

TEST(SceneLimits, MaterialsOverTheLimit) {
  std::string s = std::string(kHead) + "materials:\n";
  for (std::size_t i = 0; i <= kMaxSceneMaterials; ++i) s += "  m" + std::to_string(i) + ": {stiffness: 100}\n";
  const auto errs = errors_of(s);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(errs[0].key, "materials");
  EXPECT_EQ(errs[0].where.line, static_cast<int>(3 + kMaxSceneMaterials)) << errs[0].str();
  EXPECT_THAT(errs[0].message, HasSubstr("material 1001 is over the limit of 1000 materials"));
}

TEST(SceneLimits, YamlNodesOverTheLimit) {
  // one list of numbers: each is a node; the list, the root and its keys are 4 more
  std::string s = std::string(kHead) + "description: [";
  for (std::size_t i = 0; i < kMaxSceneYamlNodes; ++i) s += "0,";
  s += "0]\n";
  const auto errs = errors_of(s);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(errs[0].where.line, 2) << errs[0].str();
  EXPECT_THAT(errs[0].message, HasSubstr("over the limit of 1000000 YAML nodes"));
}

TEST(SceneLimits, NestingOverTheLimit) {
  const std::size_t depth = kMaxSceneDepth + 10;
  const std::string s = std::string(kHead) + "description: " + std::string(depth, '[') + std::string(depth, ']') + "\n";
  const auto errs = errors_of(s);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_THAT(errs[0].message, HasSubstr("nested over the limit of 64 levels deep"));
  // yaml-cpp's own guard (2000 levels) is not reached: this pass refuses first, with our message
  const auto deep = errors_of(std::string(kHead) + "description: " + std::string(5000, '['));
  ASSERT_FALSE(deep.empty());
  EXPECT_THAT(deep[0].message, HasSubstr("levels deep"));
}

TEST(SceneLimits, AnEntityNamedEntitiesDeeperDownIsNotCounted) {
  // only the top-level `entities:` list counts: a map or list deeper down with that key is other data
  std::string s = std::string(kHead) + "description: {entities: [";
  for (std::size_t i = 0; i <= kMaxSceneEntities; ++i) s += "1,";
  s += "1]}\n";
  const auto errs = errors_of(s);  // `description` must be a string: one type error, no limit error
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_THAT(errs[0].message, testing::Not(HasSubstr("limit")));
}

TEST(SceneLimits, ManyErrorsKeepAtMostTheCap) {
  // 3000 entities with an unknown key each: the first 100 are kept, and reading stops there
  std::string s = std::string(kHead) + "entities:\n";
  for (int i = 0; i < 3000; ++i) s += "  - {name: e" + std::to_string(i) + ", colider: 1}\n";
  const auto errs = errors_of(s);
  ASSERT_EQ(errs.size(), 100u);
  EXPECT_EQ(errs.front().where.line, 3);
  EXPECT_EQ(errs.back().where.line, 102);
  // errors of other sections after the cap are counted, not kept
  const auto more = errors_of(s + "loop: {rate_hz: fast, clock: slow}\n");
  ASSERT_EQ(more.size(), 101u);
  EXPECT_THAT(more.back().message, HasSubstr("and 2 more errors (not shown)"));
}

}  // namespace
}  // namespace hapticd::scene
