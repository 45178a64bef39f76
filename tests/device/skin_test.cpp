// Fingertip-skin laws: monotonic, invertible, with the documented stiffness.
#include <gtest/gtest.h>

#include "engine/device/skin.h"

namespace hapticd::device {
namespace {

std::vector<SkinParams> laws() {
  SkinParams serina;
  SkinParams linear;
  linear.law = SkinLaw::kLinear;
  SkinParams table;
  table.law = SkinLaw::kTable;
  table.table_points = 4;
  table.table_delta_m = {0.0, 0.0008, 0.0014, 0.0018};
  table.table_force_N = {0.0, 0.3, 0.9, 1.5};
  return {serina, linear, table};
}

TEST(Skin, MonotonicAndInvertible) {
  for (const SkinParams& s : laws()) {
    double prev = -1.0;
    for (double delta = 0.0; delta <= 0.003; delta += 0.00005) {
      const double f = skin_force_N(s, delta);
      EXPECT_GT(f, prev) << static_cast<int>(s.law) << " at " << delta;
      prev = f;
      EXPECT_NEAR(skin_indentation_m(s, f), delta, 1e-12);
      EXPECT_GT(skin_stiffness_N_m(s, delta), 0.0);
    }
    EXPECT_EQ(skin_force_N(s, -0.001), 0.0);
    EXPECT_EQ(skin_indentation_m(s, -1.0), 0.0);
  }
}

TEST(Skin, SerinaStiffnessRisesWithForce) {
  const SkinParams s;  // b = 300 N/m, m = 1000 /m: k = b + m F
  EXPECT_NEAR(skin_stiffness_N_m(s, 0.0), 300.0, 1e-9);
  const double d15 = skin_indentation_m(s, 1.5);
  EXPECT_NEAR(skin_stiffness_N_m(s, d15), 300.0 + 1000.0 * 1.5, 1e-9);
  EXPECT_NEAR(d15, 0.0017918, 1e-7);  // ln 6 / 1000
}

TEST(Skin, TableExtrapolatesWithTheLastSlope) {
  const SkinParams t = laws()[2];
  EXPECT_NEAR(skin_force_N(t, 0.0022), 1.5 + 0.0004 * (0.6 / 0.0004), 1e-12);
}

}  // namespace
}  // namespace hapticd::device
