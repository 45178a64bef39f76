#include <gtest/gtest.h>

#include "drivers/glove/sim/field.h"

namespace hapticd::glove::sim {
namespace {

TEST(EarthField, MagnitudeInclinationDeclination) {
  const EarthField e;  // Siena defaults
  const Vec3 b = e.field_W_uT();
  EXPECT_NEAR(b.norm(), 47.0, 1e-12);
  const double h = std::hypot(b.x(), b.y());
  EXPECT_NEAR(rad_to_deg(std::atan2(-b.z(), h)), 59.0, 1e-12);    // dips below the horizon
  EXPECT_NEAR(rad_to_deg(std::atan2(b.x(), b.y())), 3.0, 1e-12);  // east of north
  EXPECT_GT(b.y(), 0.0);
  EXPECT_NEAR(h, 47.0 * std::cos(deg_to_rad(59.0)), 1e-12);  // ≈ 24 µT, notes §4
}

TEST(DipoleField, OnAxisAndBroadsideMatchAnalytic) {
  // B_axis = 2·(µ0/4π)·m/r³, B_broadside = −(µ0/4π)·m/r³ (antiparallel to m)
  const Vec3 m(0, 0, 0.01);
  const Vec3 src(0.1, -0.2, 0.3);
  for (double r : {0.01, 0.02, 0.03, 0.05, 0.08}) {
    const Vec3 axis = dipole_field_W_uT(m, src, src + Vec3(0, 0, r));
    EXPECT_NEAR(axis.z(), 2e-7 * 0.01 / (r * r * r) * 1e6, 1e-9 * axis.norm());
    EXPECT_NEAR(axis.x(), 0.0, 1e-12 * axis.norm());
    const Vec3 side = dipole_field_W_uT(m, src, src + Vec3(r, 0, 0));
    EXPECT_NEAR(side.z(), -1e-7 * 0.01 / (r * r * r) * 1e6, 1e-9 * side.norm());
    EXPECT_NEAR(side.x(), 0.0, 1e-12 * side.norm());
  }
  // notes §4 table: m = 0.01 A·m², 1 cm on axis → 2000 µT; 5 cm → 16 µT
  EXPECT_NEAR(dipole_field_W_uT(m, Vec3::Zero(), Vec3(0, 0, 0.01)).norm(), 2000.0, 1e-6);
  EXPECT_NEAR(dipole_field_W_uT(m, Vec3::Zero(), Vec3(0, 0, 0.05)).norm(), 16.0, 1e-9);
}

TEST(DipoleField, GeneralDirectionIsCurlFreeAndDivergenceFree) {
  // outside the source B = −∇ψ with ∇²ψ = 0: check div and curl by central differences
  const Vec3 m(0.003, -0.007, 0.012);
  const Vec3 p(0.021, 0.013, -0.017);
  const double h = 1e-6;
  Mat3 J;
  for (int k = 0; k < 3; ++k) {
    const Vec3 d = Vec3::Unit(k) * h;
    J.col(k) = (dipole_field_W_uT(m, Vec3::Zero(), p + d) - dipole_field_W_uT(m, Vec3::Zero(), p - d)) / (2 * h);
  }
  const double scale = J.norm();
  EXPECT_LT(std::abs(J.trace()), 1e-6 * scale);
  EXPECT_LT((J - J.transpose()).norm(), 1e-6 * scale);
}

TEST(DipoleField, ClampedNearTheSource) {
  const Vec3 m(0, 0, 0.01);
  const Vec3 b = dipole_field_W_uT(m, Vec3::Zero(), Vec3(0, 0, 1e-9));
  EXPECT_TRUE(b.allFinite());
  EXPECT_NEAR(b.z(), 2e-7 * 0.01 / 8e-9 * 1e6, 1e-6);  // as at r_min = 2 mm
  EXPECT_TRUE(dipole_field_W_uT(m, Vec3::Zero(), Vec3::Zero()).allFinite());
}

TEST(RoomField, EarthPlusOffsetPlusWorldDipoles) {
  RoomField room;
  room.offset_W_uT = Vec3(1, 2, 3);
  room.dipoles[0] = {Vec3(1, 0, 0), Vec3(0, 0, 0.5)};
  room.dipole_count = 1;
  const Vec3 p(1, 0, 0.5);
  const Vec3 expect = room.earth.field_W_uT() + Vec3(1, 2, 3) + dipole_field_W_uT(Vec3(0, 0, 0.5), Vec3(1, 0, 0), p);
  EXPECT_LT((room.field_W_uT(p) - expect).norm(), 1e-12);
}

}  // namespace
}  // namespace hapticd::glove::sim
