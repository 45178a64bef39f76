#include <gtest/gtest.h>

#include "drivers/glove/sim/rng.h"
#include "drivers/glove/sim/sensor_model.h"
#include "engine/core/glove_frame.h"

namespace hapticd::glove::sim {
namespace {

TEST(Rng, SameSeedSameStreamDifferentSeedDifferent) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    (void)c;
  }
  Rng d(42), e(43);
  int same = 0;
  for (int i = 0; i < 100; ++i) same += d.normal() == e.normal();
  EXPECT_EQ(same, 0);
  // mt19937_64's stream is fixed by the standard: the 10000th output of the default seed
  std::mt19937_64 ref;
  ref.discard(9999);
  EXPECT_EQ(ref(), 9981545732273789042ull);
}

TEST(Rng, NormalHasUnitMomentsAndUniformIsInRange) {
  Rng r(7);
  double s = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    s += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.01);
  for (int i = 0; i < 1000; ++i) {
    const double u = r.uniform01();
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

TEST(StreamSeed, DistinctStreams) {
  EXPECT_NE(stream_seed(1, 0), stream_seed(1, 1));
  EXPECT_NE(stream_seed(1, 0), stream_seed(2, 0));
  EXPECT_EQ(stream_seed(5, 3), stream_seed(5, 3));
}

TEST(ToCounts, RoundsToNearestAndSaturates) {
  EXPECT_EQ(to_counts(0.49, 1.0, -10, 10), 0);
  EXPECT_EQ(to_counts(0.51, 1.0, -10, 10), 1);
  EXPECT_EQ(to_counts(-0.51, 1.0, -10, 10), -1);
  EXPECT_EQ(to_counts(2.5, 1.0, -10, 10), 3);  // half away from zero
  EXPECT_EQ(to_counts(1e30, 1.0, -10, 10), 10);
  EXPECT_EQ(to_counts(-1e30, 1.0, -10, 10), -10);
  EXPECT_EQ(to_counts(std::nan(""), 1.0, -10, 10), 0);
}

TEST(Mpu6050, IdealSensorAtRestReadsOneGAndZeroRate) {
  const SensorErrors ideal;
  const Mpu6050Params p;
  SensorRanges r;  // ±2 g: 16384 counts/g; ±250 °/s: 131 counts/(°/s)
  SensorChannelState st;
  Rng rng(1);
  const MpuCounts c =
      mpu6050_counts(Vec3(0, 0, kStandardGravity_m_s2), Vec3::Zero(), ideal, p, r, false, 1e-3, st, rng);
  EXPECT_EQ(c.acc[0], 0);
  EXPECT_EQ(c.acc[1], 0);
  EXPECT_EQ(c.acc[2], 16384);
  EXPECT_EQ(c.gyr[0], 0);
  // 100 °/s about x → 13100 counts; range ±4 g → 8192 counts/g
  r.acc = AccRange::k4g;
  const MpuCounts d = mpu6050_counts(Vec3(0, -kStandardGravity_m_s2, 0), Vec3(deg_to_rad(100.0), 0, 0), ideal, p, r,
                                     false, 1e-3, st, rng);
  EXPECT_EQ(d.acc[1], -8192);
  EXPECT_EQ(d.gyr[0], 13100);
  // temperature: 30 °C → (30 − 36.53)·340 = −2220.2
  EXPECT_EQ(d.temp, -2220);
}

TEST(Mpu6050, QuantisationStepAndRangeSaturation) {
  const SensorErrors ideal;
  const Mpu6050Params p;
  const SensorRanges r;
  SensorChannelState st;
  Rng rng(1);
  const double lsb = r.gyr_rad_s_per_count();
  EXPECT_EQ(mpu6050_counts(Vec3::Zero(), Vec3(0.49 * lsb, 0.51 * lsb, -1.49 * lsb), ideal, p, r, false, 0, st, rng).gyr,
            (std::array<int16_t, 3>{0, 1, -1}));
  // 300 °/s exceeds ±250 °/s: clipped at the int16 rails; 3 g exceeds ±2 g
  const MpuCounts c = mpu6050_counts(Vec3(3 * kStandardGravity_m_s2, -3 * kStandardGravity_m_s2, 0),
                                     Vec3(deg_to_rad(300.0), deg_to_rad(-300.0), 0), ideal, p, r, false, 0, st, rng);
  EXPECT_EQ(c.gyr[0], 32767);
  EXPECT_EQ(c.gyr[1], -32768);
  EXPECT_EQ(c.acc[0], 32767);
  EXPECT_EQ(c.acc[1], -32768);
}

TEST(Mpu6050, NoiseMatchesDensityTimesRootBandwidth) {
  const SensorErrors ideal;
  Mpu6050Params p;
  p.gyr_bias_walk_dps_rtS = 0.0;
  SensorRanges r;
  r.gyro = GyroRange::k250dps;
  SensorChannelState st;
  Rng rng(3);
  double s2g = 0, s2a = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const MpuCounts c = mpu6050_counts(Vec3::Zero(), Vec3::Zero(), ideal, p, r, true, 1e-3, st, rng);
    s2g += c.gyr[0] * c.gyr[0];
    s2a += c.acc[1] * c.acc[1];
  }
  // datasheet: 0.005 °/s/√Hz at 100 Hz → 0.05 °/s rms = 6.55 counts; 400 µg/√Hz → 4 mg = 65.5 counts
  EXPECT_NEAR(std::sqrt(s2g / n), 0.05 * 131.0, 0.2);
  EXPECT_NEAR(std::sqrt(s2a / n), 4e-3 * 16384.0, 1.5);
}

TEST(Mpu6050, BiasAndScaleApplied) {
  SensorErrors e;
  e.gyr_bias_rad_s = Vec3(deg_to_rad(2.0), 0, 0);
  e.acc_T = Mat3::Identity() * 1.01;
  const Mpu6050Params p;
  const SensorRanges r;
  SensorChannelState st;
  Rng rng(1);
  const MpuCounts c = mpu6050_counts(Vec3(0, 0, kStandardGravity_m_s2), Vec3::Zero(), e, p, r, false, 0, st, rng);
  EXPECT_EQ(c.gyr[0], 262);
  EXPECT_EQ(c.acc[2], std::lround(16384 * 1.01));
}

TEST(Hmc5883l, CountsAtDefaultGainAndOverflow) {
  const SensorErrors ideal;
  const Hmc5883lParams p;
  SensorRanges r;  // ±1.3 Ga: 1090 counts/Ga = 10.9 counts/µT
  Rng rng(1);
  const MagCounts c = hmc5883l_counts(Vec3(24.2, -10.0, -40.3), ideal, p, r, false, rng);
  EXPECT_FALSE(c.overflow);
  EXPECT_EQ(c.mag[0], std::lround(24.2 * 10.9));
  EXPECT_EQ(c.mag[1], -109);
  EXPECT_EQ(c.mag[2], std::lround(-40.3 * 10.9));
  // 2047 counts = 187.8 µT at 1.3 Ga: a servo 1.5 cm away overflows that axis only
  const MagCounts o = hmc5883l_counts(Vec3(190.0, 5.0, -187.0), ideal, p, r, false, rng);
  EXPECT_TRUE(o.overflow);
  EXPECT_EQ(o.mag[0], kMagOverflowCounts);
  EXPECT_EQ(o.mag[1], std::lround(5.0 * 10.9));
  EXPECT_EQ(o.mag[2], std::lround(-187.0 * 10.9));  // −2038: still inside −2048…2047
  EXPECT_EQ(hmc5883l_counts(Vec3(0, 0, -188.0), ideal, p, r, false, rng).mag[2], kMagOverflowCounts);  // −2049.2
}

TEST(Hmc5883l, WiderGainDoesNotOverflow) {
  const SensorErrors ideal;
  const Hmc5883lParams p;
  SensorRanges r;
  r.mag = MagGain::k8_1Ga;  // 2.3 counts/µT
  Rng rng(1);
  const MagCounts o = hmc5883l_counts(Vec3(190.0, 5.0, -188.0), ideal, p, r, false, rng);
  EXPECT_FALSE(o.overflow);
  EXPECT_EQ(o.mag[0], std::lround(190.0 * 2.3));
}

TEST(DrawSensorErrors, SpreadsAreAsParametrised) {
  Rng rng(11);
  const Mpu6050Params imu;
  const Hmc5883lParams mag;
  double s2 = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) s2 += draw_sensor_errors(imu, mag, rng).gyr_bias_rad_s.squaredNorm();
  EXPECT_NEAR(rad_to_deg(std::sqrt(s2 / (3 * n))), imu.gyr_bias_dps, 0.1);
}

}  // namespace
}  // namespace hapticd::glove::sim
