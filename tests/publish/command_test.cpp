#include "engine/publish/command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "engine/core/error.h"
#include "engine/publish/dds_sink.h"
#include "engine/publish/publisher.h"
#include "engine/scene/scene.h"

namespace hapticd::publish {
namespace {

ValidationContext context() {
  ValidationContext ctx;
  ctx.hand_id = "right";
  ctx.object_names = {"cup", "box", "table"};
  ctx.object_movable = {true, true, false};
  return ctx;
}

RawCommand object_pose(const char* name, double x, double y, double z) {
  RawCommand raw;
  raw.command_id = 7;
  raw.kind = 1;
  raw.object_name = name;
  raw.p[0] = x;
  raw.p[1] = y;
  raw.p[2] = z;
  return raw;
}

TEST(ValidateCommand, AcceptsAKnownObjectPose) {
  ClientCommand out;
  EXPECT_EQ(validate_command(object_pose("box", 0.1, 0.2, 0.3), context(), out), "");
  EXPECT_EQ(out.kind, CommandKind::kSetObjectPose);
  EXPECT_EQ(out.object_index, 1);
  EXPECT_EQ(out.command_id, 7u);
  EXPECT_DOUBLE_EQ(out.p_W.z(), 0.3);
}

TEST(ValidateCommand, RejectsUnknownAndStaticObjectsWithTheirNames) {
  ClientCommand out;
  EXPECT_NE(validate_command(object_pose("chair", 0, 0, 0), context(), out).find("unknown object 'chair'"),
            std::string::npos);
  EXPECT_NE(validate_command(object_pose("table", 0, 0, 0), context(), out).find("'table' is not kinematic"),
            std::string::npos);
}

TEST(ValidateCommand, LongNamesAreMatchedWholeAndClippedInReasonsAtACharacterBoundary) {
  ValidationContext ctx = context();
  const std::string long_name =
      "a_kinematic_object_whose_name_is_much_longer_than_sixty_four_bytes_" + std::string(40, 'x');
  ctx.object_names.push_back(long_name);
  ctx.object_movable.push_back(true);
  ClientCommand out;
  EXPECT_EQ(validate_command(object_pose(long_name.c_str(), 0, 0, 0), ctx, out), "");
  EXPECT_EQ(out.object_index, 3);
  std::string accented;  // 70 x U+00E9, two bytes each: byte 64 is the start of a character, 65 is not
  for (int i = 0; i < 70; ++i) accented += "\xc3\xa9";
  for (const std::string& name : {accented, " " + accented}) {
    const std::string reason = validate_command(object_pose(name.c_str(), 0, 0, 0), ctx, out);
    EXPECT_LT(reason.size(), 256u);
    const size_t open = reason.find('\'');
    const size_t cut = reason.find("...'");
    ASSERT_NE(open, std::string::npos) << reason;
    ASSERT_NE(cut, std::string::npos) << reason;
    EXPECT_LE(cut - open - 1, 64u);
    EXPECT_EQ(name.compare(0, cut - open - 1, reason, open + 1, cut - open - 1), 0) << reason;
    EXPECT_NE(static_cast<unsigned char>(reason[cut - 1]), 0xc3u) << "cut inside a character: " << reason;
  }
}

TEST(ValidateCommand, RejectsNaNAndOutOfRangeAndNonUnitQuaternion) {
  ClientCommand out;
  EXPECT_NE(
      validate_command(object_pose("cup", std::numeric_limits<double>::quiet_NaN(), 0, 0), context(), out).find("NaN"),
      std::string::npos);
  EXPECT_NE(validate_command(object_pose("cup", 100, 0, 0), context(), out).find("workspace"), std::string::npos);
  RawCommand raw = object_pose("cup", 0, 0, 0);
  raw.q_wxyz[0] = 2.0;
  EXPECT_NE(validate_command(raw, context(), out).find("unit quaternion"), std::string::npos);
}

TEST(ValidateCommand, WristPoseMustNameThisHand) {
  RawCommand raw;
  raw.kind = 0;
  raw.hand_id = "left";
  ClientCommand out;
  EXPECT_NE(validate_command(raw, context(), out).find("wrong hand 'left'"), std::string::npos);
  raw.hand_id = "right";
  EXPECT_EQ(validate_command(raw, context(), out), "");
  EXPECT_EQ(out.kind, CommandKind::kSetWristPose);
}

// A two-hand scene's server tracks both sides: each names its hand (loop::Command::hand), any other side is
// wrong, and the reason lists both.
TEST(ValidateCommand, TwoHandsWristPoseAndCalibrationNameTheirHand) {
  ValidationContext ctx = context();
  ctx.other_hand_id = "left";
  RawCommand raw;
  raw.kind = 0;
  ClientCommand out;
  raw.hand_id = "right";
  EXPECT_EQ(validate_command(raw, ctx, out), "");
  EXPECT_EQ(out.hand_index, 0);
  raw.hand_id = "left";
  EXPECT_EQ(validate_command(raw, ctx, out), "");
  EXPECT_EQ(out.hand_index, 1);
  raw.hand_id = "up";
  EXPECT_EQ(validate_command(raw, ctx, out), "wrong hand 'up': this server tracks 'right' and 'left'");
  raw.kind = 2;  // CALIBRATION_STEP
  raw.hand_id = "left";
  raw.calibration_step = "still";
  EXPECT_EQ(validate_command(raw, ctx, out), "");
  EXPECT_EQ(out.hand_index, 1);
  // the scene's hands, as the run builds the context from the scene
  const scene::SceneSpec spec = scene::load_scene("scenes/two_hands.yaml");
  const ValidationContext from_scene = validation_from_scene(spec);
  EXPECT_EQ(from_scene.hand_id, "right");
  EXPECT_EQ(from_scene.other_hand_id, "left");
  EXPECT_EQ(validation_from_scene(scene::load_scene("scenes/demo.yaml")).other_hand_id, "");
}

RawCommand set_material(const char* entity, const char* material) {
  RawCommand raw;
  raw.command_id = 9;
  raw.kind = 5;
  raw.object_name = entity;
  raw.material = material;
  return raw;
}

TEST(ValidateCommand, AMaterialChangeNamesAnEntityWithAColliderAndAMaterialOfTheScene) {
  ValidationContext ctx = context();
  ctx.object_names.push_back("label");  // an entity without a collider
  ctx.object_movable = {true, true, false, false};
  ctx.object_touchable = {true, true, true, false};
  ctx.material_names = {"foam", "metal"};
  ClientCommand out;
  // static entities may change material too: only moving them is for kinematic ones
  EXPECT_EQ(validate_command(set_material("table", "metal"), ctx, out), "");
  EXPECT_EQ(out.kind, CommandKind::kSetMaterial);
  EXPECT_EQ(out.object_index, 2);
  EXPECT_EQ(out.material_index, 1);
  EXPECT_EQ(out.command_id, 9u);
  EXPECT_EQ(validate_command(set_material("table", "glass"), ctx, out),
            "unknown material 'glass' (the scene's materials: foam, metal)");
  EXPECT_EQ(validate_command(set_material("chair", "foam"), ctx, out), "unknown object 'chair'");
  EXPECT_EQ(validate_command(set_material("label", "foam"), ctx, out),
            "object 'label' has no collider: nothing touches it to feel a material");
  ctx.material_names.clear();
  EXPECT_EQ(validate_command(set_material("cup", "foam"), ctx, out),
            "unknown material 'foam' (the scene's materials: none)");
}

// The demo's entities and two spawn slots, as validation_from_scene numbers them.
ValidationContext spawn_context() {
  ValidationContext ctx = context();
  ctx.scene_entities = 3;
  ctx.object_names.resize(5);  // two free spawn slots
  ctx.object_movable.resize(5, false);
  ctx.object_touchable = {true, true, true, false, false};
  ctx.material_names = {"default", "metal"};
  return ctx;
}

RawCommand spawn(const char* name, const char* shape, std::array<double, 3> size) {
  RawCommand raw;
  raw.command_id = 11;
  raw.kind = 6;
  raw.object_name = name;
  raw.shape = shape;
  for (int k = 0; k < 3; ++k) raw.size[k] = size[static_cast<size_t>(k)];
  raw.p[2] = 0.8;
  return raw;
}

TEST(ValidateCommand, ASpawnTakesTheFirstFreeSlotAndItsNameUntilRemoved) {
  ValidationContext ctx = spawn_context();
  ClientCommand out;
  RawCommand paddle = spawn("paddle", "box", {0.05, 0.01, 0.002});
  paddle.kinematic = true;
  ASSERT_EQ(validate_command(paddle, ctx, out), "");
  EXPECT_EQ(out.kind, CommandKind::kSpawnEntity);
  EXPECT_EQ(out.object_index, 3);  // the first spawn slot
  EXPECT_EQ(out.shape, SpawnShape::kBox);
  EXPECT_EQ(out.size_m, (std::array<double, 3>{0.05, 0.01, 0.002}));
  EXPECT_STREQ(out.name.data(), "paddle");
  EXPECT_EQ(out.material_index, 0);  // no material named: the scene's default
  EXPECT_TRUE(out.kinematic);
  commit_command(out, ctx);
  // now an entity like the scene's own: movable (kinematic), its material changeable, its name taken
  EXPECT_EQ(validate_command(object_pose("paddle", 0.1, 0.2, 0.3), ctx, out), "");
  EXPECT_EQ(out.object_index, 3);
  EXPECT_EQ(validate_command(set_material("paddle", "metal"), ctx, out), "");
  EXPECT_EQ(validate_command(paddle, ctx, out), "an entity named 'paddle' exists already");
  RawCommand ball = spawn("ball", "sphere", {0.02, 0, 0});
  ball.material = "metal";
  ASSERT_EQ(validate_command(ball, ctx, out), "");
  EXPECT_EQ(out.object_index, 4);
  EXPECT_EQ(out.material_index, 1);
  EXPECT_EQ(out.size_m, (std::array<double, 3>{0.02, 0, 0}));  // what the shape does not read is zero
  EXPECT_FALSE(out.kinematic);
  commit_command(out, ctx);
  EXPECT_EQ(validate_command(object_pose("ball", 0, 0, 0), ctx, out),
            "object 'ball' is not kinematic: only kinematic objects can be moved by clients");
  EXPECT_EQ(validate_command(spawn("pill", "capsule", {0.01, 0.03, 0}), ctx, out),
            "no free spawn slot: all 2 of the scene's loop.spawn_slots hold an entity (remove one first)");

  RawCommand remove;
  remove.kind = 7;
  remove.object_name = "paddle";
  ASSERT_EQ(validate_command(remove, ctx, out), "");
  EXPECT_EQ(out.kind, CommandKind::kRemoveEntity);
  EXPECT_EQ(out.object_index, 3);
  commit_command(out, ctx);
  EXPECT_EQ(validate_command(remove, ctx, out), "unknown object 'paddle'");  // gone
  ASSERT_EQ(validate_command(spawn("pill", "capsule", {0.01, 0.03, 0}), ctx, out), "");
  EXPECT_EQ(out.object_index, 3);  // its slot is free again
  // a scene entity can be removed too; its name is then unknown
  remove.object_name = "cup";
  ASSERT_EQ(validate_command(remove, ctx, out), "");
  commit_command(out, ctx);
  EXPECT_EQ(validate_command(object_pose("cup", 0, 0, 0), ctx, out), "unknown object 'cup'");
  remove.object_name = "";  // a free slot's empty name is not an entity
  EXPECT_EQ(validate_command(remove, ctx, out), "unknown object ''");
}

TEST(ValidateCommand, AMeshIsAnObjOrStlFileInsideTheScenesDirectory) {
  ValidationContext ctx = spawn_context();
  ClientCommand out;
  RawCommand raw = spawn("rock", "mesh", {0.001, 0, 0});
  raw.mesh_file = "meshes/rock.STL";
  ASSERT_EQ(validate_command(raw, ctx, out), "");
  EXPECT_EQ(out.shape, SpawnShape::kMesh);
  EXPECT_EQ(out.mesh_file, "meshes/rock.STL");
  EXPECT_EQ(out.size_m, (std::array<double, 3>{0.001, 0, 0}));  // the scale, millimetres to metres
  EXPECT_EQ(out.mesh, nullptr);                                 // loaded later, by the prepare hook
  raw.size[0] = 0.0;
  ASSERT_EQ(validate_command(raw, ctx, out), "");
  EXPECT_EQ(out.size_m[0], 1.0);  // 0: the file is in metres
  auto reason = [&](const char* file, double scale = 1.0) {
    RawCommand r = spawn("rock", "mesh", {scale, 0, 0});
    r.mesh_file = file;
    return validate_command(r, ctx, out);
  };
  EXPECT_EQ(reason(""), "a mesh needs its file (mesh_file, relative to the scene's directory)");
  EXPECT_EQ(reason("/etc/passwd.obj"),
            "mesh_file '/etc/passwd.obj' is absolute: give it relative to the scene's directory");
  EXPECT_EQ(reason("meshes/../../secret.obj"),
            "mesh_file 'meshes/../../secret.obj' leaves the scene's directory ('..')");
  EXPECT_EQ(reason("meshes/rock.ply"), "mesh_file 'meshes/rock.ply' is not an .obj or .stl file");
  EXPECT_EQ(reason("rock.obj", -1.0), "a mesh's scale (size_m[0]) is -1.000000, outside (0, 1000.000000]");
  EXPECT_THAT(reason(std::string(300, 'a').append(".obj").c_str()), ::testing::HasSubstr("longer than 255 bytes"));
}

TEST(ValidateCommand, ASpawnIsRejectedWithWhatIsWrongAndTakesNothing) {
  ValidationContext ctx = spawn_context();
  ClientCommand out;
  auto reason = [&](const RawCommand& raw) { return validate_command(raw, ctx, out); };
  EXPECT_EQ(reason(spawn("", "sphere", {0.01, 0, 0})), "a spawned entity needs a name");
  EXPECT_EQ(reason(spawn("cup", "sphere", {0.01, 0, 0})), "an entity named 'cup' exists already");
  EXPECT_THAT(reason(spawn(std::string(64, 'n').c_str(), "sphere", {0.01, 0, 0})),
              ::testing::HasSubstr("longer than 63 bytes"));
  EXPECT_EQ(reason(spawn("x", "cone", {0.01, 0, 0})), "unknown shape 'cone' (sphere, box, capsule or mesh)");
  EXPECT_EQ(reason(spawn("x", "sphere", {0.0, 0, 0})), "size_m[0] is 0.000000 m, outside (0, 1.000000] m");
  EXPECT_EQ(reason(spawn("x", "box", {0.1, 0.1, 1.5})), "size_m[2] is 1.500000 m, outside (0, 1.000000] m");
  EXPECT_EQ(reason(spawn("x", "capsule", {0.01, -0.1, 0})), "size_m[1] is -0.100000 m, outside [0, 2.000000] m");
  EXPECT_EQ(reason(spawn("x", "capsule", {0.01, 0.0, 0})), "");  // height 0: a sphere
  EXPECT_EQ(reason(spawn("x", "sphere", {0.01, std::nan(""), 0})), "size_m has a NaN or Inf");
  RawCommand far = spawn("x", "sphere", {0.01, 0, 0});
  far.p[0] = 50.0;
  EXPECT_THAT(reason(far), ::testing::HasSubstr("beyond the workspace limit"));
  RawCommand glass = spawn("x", "sphere", {0.01, 0, 0});
  glass.material = "glass";
  EXPECT_EQ(reason(glass), "unknown material 'glass' (the scene's materials: default, metal)");
  ctx.material_names = {"metal"};
  EXPECT_EQ(reason(spawn("x", "sphere", {0.01, 0, 0})),
            "name a material: the scene has no 'default' one (the scene's materials: metal)");
  EXPECT_TRUE(ctx.object_names[3].empty() && ctx.object_names[4].empty());  // validation alone takes no slot
}

TEST(ValidateCommand, CalibrationStepsAndUnknownKinds) {
  RawCommand raw;
  raw.kind = 2;
  raw.hand_id = "right";
  raw.calibration_step = "pinch";
  ClientCommand out;
  EXPECT_EQ(validate_command(raw, context(), out), "");
  EXPECT_STREQ(out.calibration_step.data(), "pinch");
  raw.calibration_step = "dance";
  EXPECT_NE(validate_command(raw, context(), out).find("unknown calibration step"), std::string::npos);
  raw.kind = 42;
  EXPECT_NE(validate_command(raw, context(), out).find("unknown command kind 42"), std::string::npos);
}

}  // namespace
}  // namespace hapticd::publish

namespace hapticd::publish {
namespace {

TEST(CommandLedger, RemembersACommandUntilAnsweredThenItsAnswer) {
  CommandLedger ledger(8);
  EXPECT_EQ(ledger.find(1, 0, 5), nullptr);
  ledger.remember(1, 0, 5);
  const CommandLedger::Entry* e = ledger.find(1, 0, 5);
  ASSERT_NE(e, nullptr);
  EXPECT_FALSE(e->answered);  // still pending: a resend gets no answer yet
  EXPECT_TRUE(ledger.answer(0, 5, true, "applied", 42));
  e = ledger.find(1, 0, 5);
  ASSERT_NE(e, nullptr);
  EXPECT_TRUE(e->answered);
  EXPECT_TRUE(e->accepted);
  EXPECT_EQ(e->tick, 42u);
  EXPECT_STREQ(e->reason.data(), "applied");
  EXPECT_FALSE(ledger.answer(0, 5, true, "applied", 43));  // answered once only
  EXPECT_EQ(ledger.find(1, 0, 5)->tick, 42u);
}

TEST(CommandLedger, TellsClientsWritersAndIdsApart) {
  CommandLedger ledger(8);
  ledger.remember(1, 0, 5);
  EXPECT_EQ(ledger.find(1, 1, 5), nullptr);  // another client
  EXPECT_EQ(ledger.find(1, 0, 6), nullptr);  // another command
  EXPECT_EQ(ledger.find(2, 0, 5), nullptr);  // a restarted client reusing its ids: a new command
  EXPECT_FALSE(ledger.answer(1, 5, false, "x", 0));
}

TEST(CommandLedger, ForgetsTheOldestWhenFullAndKeepsLongReasons) {
  CommandLedger ledger(4);
  for (uint32_t id = 1; id <= 6; ++id) ledger.remember(7, 0, id);
  EXPECT_EQ(ledger.size(), 4u);
  EXPECT_EQ(ledger.find(7, 0, 1), nullptr);
  EXPECT_EQ(ledger.find(7, 0, 2), nullptr);
  for (uint32_t id = 3; id <= 6; ++id) EXPECT_NE(ledger.find(7, 0, id), nullptr) << id;
  const std::string long_reason(400, 'r');
  ASSERT_TRUE(ledger.answer(0, 6, false, long_reason.c_str(), 0));
  EXPECT_EQ(std::string(ledger.find(7, 0, 6)->reason.data()), long_reason.substr(0, kReasonCapacity - 1));
}

// A command still queued for the loop is never forgotten, however many answered ones come after it: its
// resend must stay a resend (a flood evicted one under TSan, and its resend was answered "dropped" while
// the loop applied it).
TEST(CommandLedger, KeepsAPendingCommandAndForgetsTheOldestAnsweredInstead) {
  CommandLedger ledger(4);
  ledger.remember(7, 0, 1);  // pending: in the loop
  for (uint32_t id = 2; id <= 8; ++id) {
    ledger.remember(7, 0, id);
    ASSERT_TRUE(ledger.answer(0, id, false, "dropped", 0));
  }
  EXPECT_EQ(ledger.size(), 4u);
  ASSERT_NE(ledger.find(7, 0, 1), nullptr);
  EXPECT_FALSE(ledger.find(7, 0, 1)->answered);
  for (uint32_t id = 2; id <= 5; ++id) EXPECT_EQ(ledger.find(7, 0, id), nullptr) << id;
  for (uint32_t id = 6; id <= 8; ++id) EXPECT_NE(ledger.find(7, 0, id), nullptr) << id;
  ASSERT_TRUE(ledger.answer(0, 1, true, "", 42));
  EXPECT_EQ(ledger.find(7, 0, 1)->tick, 42u);
}

}  // namespace
}  // namespace hapticd::publish

namespace hapticd::publish {
namespace {

scene::SceneSpec scene_with_dds(const std::string& dds) {
  return scene::parse_scene("format: hapticd-scene/1\noutputs:\n  dds: " + dds + "\n", "s.yaml", ".");
}

TEST(PublishConfigFromScene, LeasesAndTheRateLimitComeFromOutputsDdsPublish) {
  const PublishConfig defaults = publish_config_from_scene(scene_with_dds("{enabled: true}"));
  EXPECT_DOUBLE_EQ(defaults.participant_lease_s, 1.0);
  EXPECT_DOUBLE_EQ(defaults.liveliness_lease_s, 0.5);
  EXPECT_DOUBLE_EQ(defaults.command_rate_hz, 1000.0);
  const PublishConfig c = publish_config_from_scene(
      scene_with_dds("{enabled: true, publish: {participant_lease_s: 2.5, liveliness_lease_s: 0.25, deadline_s: 0.05, "
                     "command_rate_hz: 50, command_burst: 8}}"));
  EXPECT_DOUBLE_EQ(c.participant_lease_s, 2.5);
  EXPECT_DOUBLE_EQ(c.liveliness_lease_s, 0.25);
  EXPECT_DOUBLE_EQ(c.deadline_s, 0.05);
  EXPECT_DOUBLE_EQ(c.command_rate_hz, 50.0);
  EXPECT_DOUBLE_EQ(c.command_burst, 8.0);
}

TEST(PublishConfigFromScene, AMisspeltPublishKeyIsAnInputErrorWithItsPlace) {
  try {
    publish_config_from_scene(scene_with_dds("{publish: {participant_lease: 2}}"));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("outputs.dds.publish"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("participant_lease_s"));  // did you mean
    EXPECT_THAT(e.what(), ::testing::HasSubstr("s.yaml:"));
  }
  EXPECT_THROW(publish_config_from_scene(scene_with_dds("{publish: {command_burst: 0.5}}")), InputError);
}

// A real-time loop that slips: each 1 ms tick takes 1.12 ms of wall time. Paced by scene time the ROS
// topics fall to 89 Hz of wall time (the 88–91 Hz); by the wall clock they keep 100 Hz.
TEST(RateGate, TheWallClockKeepsTheRateOfALoopThatSlips) {
  RateGate scene{0.01}, wall{0.01};
  int by_scene = 0, by_wall = 0;
  const int ticks = 1786;  // 2 s of wall time at 1.12 ms per tick
  for (int k = 0; k < ticks; ++k) {
    by_scene += scene.due(1e-3 * k);
    by_wall += wall.due(1.12e-3 * k);
  }
  EXPECT_NEAR(by_scene, 179, 1);  // 1.786 s of scene time
  EXPECT_NEAR(by_wall, 200, 1);   // 2 s of wall time
}

TEST(RateGate, OncePerPeriodAndNoBurstAfterAGap) {
  RateGate g{0.01};
  int n = 0;
  for (int k = 0; k <= 1000; ++k) n += g.due(1e-3 * k);  // 1 s of 1 ms ticks, float error included
  EXPECT_EQ(n, 101);
  EXPECT_TRUE(g.due(2.0));     // after a 1 s gap: once …
  EXPECT_FALSE(g.due(2.001));  // … not the hundred it missed
  EXPECT_FALSE(g.due(2.004));
  EXPECT_TRUE(g.due(2.005));  // then on the period again (half a period after the gap, then every 10 ms)
  EXPECT_TRUE(g.due(2.015));
  EXPECT_TRUE(g.due(1.0));  // the clock set back a second: pacing starts again, not a second of silence
  EXPECT_FALSE(g.due(1.001));
}

}  // namespace
}  // namespace hapticd::publish
