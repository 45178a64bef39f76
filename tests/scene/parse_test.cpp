#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/scene/scene.h"
#include "tests/scene/test_util.h"

namespace hapticd::scene {
namespace {

using test::parse;

TEST(SceneParse, MinimalSceneTakesDefaults) {
  const SceneSpec s = parse("format: hapticd-scene/1\n");
  EXPECT_TRUE(s.entities.empty());
  EXPECT_EQ(s.hand.side, HandSide::kRight);
  EXPECT_DOUBLE_EQ(s.hand.hand_length_m, 0.190);
  EXPECT_DOUBLE_EQ(s.hand.hand_breadth_m, 0.085);
  EXPECT_EQ(s.hand.sensor_layout, SensorLayout::kPaper12);
  EXPECT_EQ(s.glove.driver.kind, "sim");
  EXPECT_EQ(s.filter.name, "gn-cf");
  EXPECT_DOUBLE_EQ(s.loop.rate_hz, 1000.0);
  EXPECT_EQ(s.loop.clock, ClockKind::kRealtime);
  EXPECT_EQ(s.loop.seed, 1u);
  EXPECT_FALSE(s.outputs.dds.enabled);
  EXPECT_FALSE(s.script.has_value());
}

TEST(SceneParse, EntitiesWithEveryCollider) {
  const SceneSpec s = parse(R"(
format: hapticd-scene/1
materials:
  wood: {stiffness: 800, damping: 1.5, static_friction: 0.5, dynamic_friction: 0.4}
entities:
  - name: table
    transform: {position: [0.1, 0.2, 0.73], rpy_deg: [0, 0, 90]}
    collider: {type: box, half_extents: [0.4, 0.3, 0.02]}
    material: wood
  - name: ball
    transform: {position: [0, 0, 1], orientation: [0, 1, 0, 0]}
    collider: {type: sphere, radius: 0.04}
    rigid_body: {type: dynamic, mass: 0.2}
    material: {stiffness: 300, static_friction: 0.9}
  - name: pill
    collider: {type: capsule, radius: 0.01, height: 0.05}
    rigid_body: {type: kinematic}
  - name: can
    collider: {type: cylinder, radius: 0.03, height: 0.08}
  - name: floor
    collider: {type: plane, normal: [0, 0, 2], offset: -0.5}
  - name: marker
)");
  ASSERT_EQ(s.entities.size(), 6u);
  const Entity& table = s.entities[0];
  EXPECT_EQ(table.name, "table");
  EXPECT_TRUE(table.X_WE.p_m.isApprox(Vec3(0.1, 0.2, 0.73)));
  // rpy_deg [0, 0, 90] is a quarter turn about z: x maps to y.
  EXPECT_TRUE((table.X_WE.q * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-12));
  EXPECT_EQ(table.collider->type, ColliderType::kBox);
  EXPECT_TRUE(table.collider->half_extents_m.isApprox(Vec3(0.4, 0.3, 0.02)));
  EXPECT_EQ(table.material.name, "wood");
  EXPECT_DOUBLE_EQ(table.material.stiffness_N_m, 800.0);
  EXPECT_DOUBLE_EQ(table.material.damping_Ns_m, 1.5);
  EXPECT_EQ(table.body.type, BodyType::kStatic);

  const Entity& ball = s.entities[1];
  EXPECT_DOUBLE_EQ(ball.X_WE.q.x(), 1.0);
  EXPECT_DOUBLE_EQ(ball.collider->radius_m, 0.04);
  EXPECT_EQ(ball.body.type, BodyType::kDynamic);
  EXPECT_DOUBLE_EQ(ball.body.mass_kg, 0.2);
  EXPECT_EQ(ball.material.name, "");
  EXPECT_DOUBLE_EQ(ball.material.stiffness_N_m, 300.0);
  EXPECT_DOUBLE_EQ(ball.material.dynamic_friction, 0.9);  // defaults to static when absent

  EXPECT_EQ(s.entities[2].collider->type, ColliderType::kCapsule);
  EXPECT_DOUBLE_EQ(s.entities[2].collider->height_m, 0.05);
  EXPECT_EQ(s.entities[2].body.type, BodyType::kKinematic);
  EXPECT_EQ(s.entities[3].collider->type, ColliderType::kCylinder);
  const Collider& floor = *s.entities[4].collider;
  EXPECT_TRUE(floor.normal.isApprox(Vec3::UnitZ()));  // normalised
  EXPECT_DOUBLE_EQ(floor.offset_m, -0.5);
  EXPECT_FALSE(s.entities[5].collider.has_value());
  EXPECT_EQ(s.entities[5].material.name, "default");
  EXPECT_EQ(s.find_entity("can"), &s.entities[3]);
  EXPECT_EQ(s.find_entity("nope"), nullptr);
}

TEST(SceneParse, SectionsConvertUnits) {
  const SceneSpec s = parse(R"(
format: hapticd-scene/1
hand:
  side: left
  hand_length_m: 0.2
  link_lengths: {index: [0.07, 0.05, 0.03, 0.02], thumb: [0.05, 0.04, 0.03]}
  sensor_layout: devices-11
  joint_heading_tau_s: 0.5
  wrist: {position: [0, 0, 1], rpy_deg: [90, 0, 0]}
glove:
  driver: sim
  options: {seed: 42, motion: random, inclination_deg: 60, palm_position_m: [0, 0.5, 1], noise: false}
filter: {name: madgwick, params: {beta: 0.05}}
devices:
  - {finger: thumb}
  - {finger: middle, driver: "serial:/dev/ttyUSB1@115200", max_force_n: 1.0, geometry: {base_radius_m: 0.02}}
loop: {rate_hz: 500, clock: offline, duration_s: 10, seed: 9}
outputs: {record: runs/x, plots: true, dds: {enabled: true, domain_id: 7, rates: {hand: 100}}}
script:
  index:
    waypoints:
      - {t_s: 0, position: [0, 0, 0.1]}
      - {t_s: 2, position: [0, 0, 0.0]}
  thumb: {motion: press, start: [0.1, 0, 0.2], depth_m: 0.02, period_s: 1}
)");
  EXPECT_EQ(s.hand.side, HandSide::kLeft);
  EXPECT_DOUBLE_EQ(s.hand.hand_length_m, 0.2);
  EXPECT_EQ(s.hand.link_lengths_m[1].size(), 4u);
  EXPECT_EQ(s.hand.link_lengths_m[0].size(), 3u);
  EXPECT_TRUE(s.hand.link_lengths_m[2].empty());
  EXPECT_EQ(s.hand.sensor_layout, SensorLayout::kDevices11);
  ASSERT_TRUE(s.hand.joint_heading_tau_s.has_value());
  EXPECT_DOUBLE_EQ(*s.hand.joint_heading_tau_s, 0.5);
  EXPECT_TRUE((s.hand.X_WA.q * Vec3::UnitY()).isApprox(Vec3::UnitZ(), 1e-12));  // degrees → radians
  EXPECT_EQ(s.glove.options.integer("seed", 0), 42);
  EXPECT_EQ(s.glove.options.string("motion", ""), "random");
  EXPECT_DOUBLE_EQ(s.glove.options.number("inclination_deg", 0), 60.0);  // driver options keep their file units
  EXPECT_FALSE(s.glove.options.boolean("noise", true));
  EXPECT_EQ(s.glove.options.numbers("palm_position_m", {}).size(), 3u);
  EXPECT_DOUBLE_EQ(s.glove.options.number("magnitude_uT", 48.0), 48.0);
  const auto text = s.glove.options.as_strings();
  EXPECT_EQ(text.at("seed"), "42");
  EXPECT_EQ(text.at("noise"), "false");
  EXPECT_EQ(text.at("palm_position_m"), "0,0.5,1");
  EXPECT_EQ(text.at("inclination_deg"), "60");
  EXPECT_EQ(s.glove.options.entries.at("seed").where.line, 12);
  EXPECT_EQ(s.filter.name, "madgwick");
  EXPECT_DOUBLE_EQ(s.filter.params.get("beta", 0), 0.05);
  ASSERT_EQ(s.devices.size(), 2u);
  EXPECT_EQ(s.devices[0].finger, Finger::kThumb);
  EXPECT_EQ(s.devices[0].driver.kind, "sim");
  EXPECT_DOUBLE_EQ(s.devices[0].max_force_N, 1.5);
  EXPECT_EQ(s.devices[1].driver.kind, "serial");
  EXPECT_EQ(s.devices[1].driver.argument, "/dev/ttyUSB1@115200");
  EXPECT_DOUBLE_EQ(s.devices[1].geometry.get("base_radius_m", 0), 0.02);
  EXPECT_DOUBLE_EQ(s.loop.rate_hz, 500.0);
  EXPECT_EQ(s.loop.clock, ClockKind::kOffline);
  EXPECT_DOUBLE_EQ(s.loop.duration_s, 10.0);
  EXPECT_EQ(s.loop.seed, 9u);
  EXPECT_EQ(s.outputs.record_dir, "runs/x");
  EXPECT_TRUE(s.outputs.plots);
  EXPECT_TRUE(s.outputs.dds.enabled);
  EXPECT_EQ(s.outputs.dds.domain_id, 7);
  EXPECT_DOUBLE_EQ(s.outputs.dds.topic_rates_hz.get("hand", 0), 100.0);
  ASSERT_TRUE(s.script.has_value());
  const FingerScript& index = *s.script->fingers[1];
  EXPECT_TRUE(script_position(index, 1.0).isApprox(Vec3(0, 0, 0.05)));
  EXPECT_TRUE(script_position(index, -1.0).isApprox(Vec3(0, 0, 0.1)));
  EXPECT_TRUE(script_position(index, 5.0).isApprox(Vec3(0, 0, 0.0)));
  const FingerScript& thumb = *s.script->fingers[0];
  EXPECT_EQ(thumb.motion, ScriptMotion::kPress);
  EXPECT_TRUE(script_position(thumb, 0.0).isApprox(Vec3(0.1, 0, 0.2)));
  EXPECT_TRUE(script_position(thumb, 0.5).isApprox(Vec3(0.1, 0, 0.18)));  // deepest at half period
}

TEST(SceneParse, LateValidationNamesTheFile) {
  const SceneSpec s = parse("format: hapticd-scene/1\noutputs:\n  dds:\n    rates: {hand: 100, fingres: 50}\n");
  try {
    s.outputs.dds.topic_rates_hz.check_keys({"hand", "fingers"}, "outputs.dds.rates");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 4);
    EXPECT_EQ(e.where().column, 33);
    EXPECT_THAT(e.what(), testing::HasSubstr("did you mean 'fingers'?"));
  }
}

TEST(SceneParse, DemoSceneLoadsItsMesh) {
  const std::string dir = std::getenv("HAPTICD_SOURCE_DIR") ? std::getenv("HAPTICD_SOURCE_DIR") : ".";
  const SceneSpec s = load_scene(dir + "/scenes/demo.yaml", test::with_drivers());
  const Entity* blob = s.find_entity("blob");
  ASSERT_NE(blob, nullptr);
  EXPECT_GE(blob->collider->mesh.triangles.size(), 5000u);
  EXPECT_EQ(s.devices.size(), 3u);
  EXPECT_NE(summarize(s).find("5120 triangles"), std::string::npos);
}

}  // namespace
}  // namespace hapticd::scene
