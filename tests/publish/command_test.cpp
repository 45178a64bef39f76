#include "engine/publish/command.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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
