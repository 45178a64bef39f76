#include "engine/core/math.h"

#include <gtest/gtest.h>

namespace hapticd {
namespace {

TEST(Math, QuatAngleBetweenIsSignInvariant) {
  const Quat a = Quat::Identity();
  const Quat b(Eigen::AngleAxisd(deg_to_rad(30.0), Vec3::UnitZ()));
  EXPECT_NEAR(rad_to_deg(quat_angle_between(a, b)), 30.0, 1e-9);
  const Quat minus_b(-b.w(), -b.x(), -b.y(), -b.z());
  EXPECT_NEAR(rad_to_deg(quat_angle_between(a, minus_b)), 30.0, 1e-9);
}

TEST(Math, ScalarFirstConstruction) {
  const Quat q = quat_wxyz(0.5, 0.5, 0.5, 0.5);
  EXPECT_DOUBLE_EQ(q.w(), 0.5);
  EXPECT_DOUBLE_EQ(q.x(), 0.5);
}

}  // namespace
}  // namespace hapticd
