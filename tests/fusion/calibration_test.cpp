// Calibration fits recover known parameters from synthetic data; degenerate data gets clear errors.
#include <gtest/gtest.h>

#include <random>

#include "engine/core/error.h"
#include "engine/fusion/calibration.h"

namespace hapticd::fusion {
namespace {

Quat integrate_gyro_exact(const Quat& q, const Vec3& w, double dt) {
  const double a = w.norm() * dt;
  return a > 0.0 ? Quat((q * Quat(Eigen::AngleAxisd(a, w.normalized()))).normalized()) : q;
}

std::vector<Vec3> sphere_points(int n, std::mt19937& rng) {
  std::normal_distribution<double> nd;
  std::vector<Vec3> v;
  for (int i = 0; i < n; ++i) v.push_back(Vec3(nd(rng), nd(rng), nd(rng)).normalized());
  return v;
}

TEST(GyroBias, MeanOfStillWindow) {
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.002);
  const Vec3 bias(0.01, -0.02, 0.005);
  std::vector<Vec3> g, a;
  for (int i = 0; i < 400; ++i) {
    g.push_back(bias + Vec3(noise(rng), noise(rng), noise(rng)));
    a.push_back(Vec3(0, 0, 9.81) + Vec3(noise(rng), noise(rng), noise(rng)));
  }
  EXPECT_LT((fit_gyro_bias(g, a) - bias).norm(), 5e-4);  // tolerance 0.03 °/s
}

TEST(GyroBias, RefusesMovingOrShortWindow) {
  std::vector<Vec3> g(150, Vec3::Zero());
  EXPECT_THROW(fit_gyro_bias(g, {}), InputError);
  g.clear();
  for (int i = 0; i < 300; ++i) g.push_back(Vec3(0, 0, 0.5 * std::sin(i * 0.1)));  // hand turning
  try {
    fit_gyro_bias(g, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not still"), std::string::npos);
  }
}

TEST(Accelerometer, RecoversBiasScaleMisalignment) {
  std::mt19937 rng(2);
  Mat3 T;
  T << 1.02, 0, 0, 0.01, 0.98, 0, -0.015, 0.02, 1.01;
  const Vec3 b(0.2, -0.15, 0.3);
  std::vector<Vec3> poses;
  // six faces + 12 tilted poses
  std::vector<Vec3> dirs = {Vec3::UnitX(),  -Vec3::UnitX(), Vec3::UnitY(),
                            -Vec3::UnitY(), Vec3::UnitZ(),  -Vec3::UnitZ()};
  for (const Vec3& d : sphere_points(12, rng)) dirs.push_back(d);
  std::normal_distribution<double> noise(0.0, 0.002);
  for (const Vec3& d : dirs)
    poses.push_back(T.inverse() * (kStandardGravity_m_s2 * d) + b + Vec3(noise(rng), noise(rng), noise(rng)));
  const AccFitResult r = fit_accelerometer(poses);
  EXPECT_LT((r.bias_m_s2 - b).norm(), 0.01);  // tolerance 0.01 m/s²
  EXPECT_LT((r.T - T).norm(), 2e-3);          // tolerance 0.2 % scale/misalignment
  EXPECT_LT(r.rms_error_m_s2, 0.01);
}

TEST(Accelerometer, RefusesTooFewOrOneSidedPoses) {
  EXPECT_THROW(fit_accelerometer(std::vector<Vec3>(5, Vec3(0, 0, 9.8))), InputError);
  EXPECT_THROW(fit_accelerometer(std::vector<Vec3>(12, Vec3(0, 0, 9.8))), InputError);
}

TEST(Magnetometer, RecoversHardAndSoftIron) {
  std::mt19937 rng(3);
  Mat3 S_true;  // soft iron (symmetric) to undo
  S_true << 1.1, 0.05, -0.02, 0.05, 0.9, 0.03, -0.02, 0.03, 1.05;
  const Vec3 h(12.0, -30.0, 7.5);
  const double F = 48.0;
  std::normal_distribution<double> noise(0.0, 0.1);
  std::vector<Vec3> raw;
  for (const Vec3& d : sphere_points(400, rng))
    raw.push_back(S_true.inverse() * (F * d) + h + Vec3(noise(rng), noise(rng), noise(rng)));
  const MagFitResult r = fit_magnetometer(raw);
  EXPECT_LT((r.hard_iron_uT - h).norm(), 0.2);  // tolerance 0.2 µT
  // S is determined up to the field scale: compare normalised
  const Mat3 A = r.S / std::cbrt(r.S.determinant()), B = S_true / std::cbrt(S_true.determinant());
  EXPECT_LT((A - B).norm(), 0.005);  // tolerance 0.5 % on the shape of the soft-iron matrix
  EXPECT_LT(r.fit_error, 0.01);
  for (const Vec3& x : raw) EXPECT_NEAR((r.S * (x - r.hard_iron_uT)).norm(), r.field_uT, 0.02 * r.field_uT);
}

TEST(Magnetometer, DegenerateDataGetsClearErrors) {
  std::mt19937 rng(4);
  auto msg = [](const std::vector<Vec3>& v) {
    try {
      fit_magnetometer(v);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::vector<Vec3> few(50, Vec3(1, 2, 3));
  EXPECT_NE(msg(few).find("at least 100"), std::string::npos);
  std::vector<Vec3> plane;  // rotation about z only: a circle in a plane
  for (int i = 0; i < 300; ++i) plane.push_back(Vec3(40 * std::cos(i * 0.05), 40 * std::sin(i * 0.05), -20));
  EXPECT_NE(msg(plane).find("plane"), std::string::npos);
  std::vector<Vec3> same(300, Vec3(1, 2, 3));
  EXPECT_NE(msg(same).find("did not rotate"), std::string::npos);
}

// A sensor turned in a steady field (about all axes, or about z only), its gyroscope off by scale and
// cross-axis T⁻¹, the magnetometer at 75 Hz with 0.2 µT noise.
std::vector<GyroRotationSample> turning(const Mat3& T, double seconds, bool all_axes, std::mt19937& rng) {
  std::vector<GyroRotationSample> out;
  std::normal_distribution<double> noise(0.0, 0.2);  // µT
  const Vec3 B_W(0.0, 24.0, -40.0);
  const double dt = 1e-3;
  Quat q = Quat::Identity();
  const Mat3 T_inv = T.inverse();
  for (int k = 0; k * dt < seconds; ++k) {
    const double t = k * dt;
    const Vec3 w = all_axes
                       ? Vec3(1.2 * std::sin(1.3 * t), 0.9 * std::sin(0.8 * t + 1.0), 1.0 * std::sin(0.55 * t + 2.0))
                       : Vec3(0.0, 0.0, 1.5 * std::sin(0.9 * t));
    GyroRotationSample s;
    s.gyr_rad_s = T_inv * w;
    s.dt_s = dt;
    s.mag_fresh = k % 13 == 0;
    s.mag_uT = q.conjugate() * B_W + Vec3(noise(rng), noise(rng), noise(rng));
    out.push_back(s);
    q = integrate_gyro_exact(q, w, dt);
  }
  return out;
}

TEST(GyroMatrix, RecoversScaleAndCrossAxisFromARotation) {
  std::mt19937 rng(2);
  Mat3 T;
  T << 1.02, 0.006, -0.004,  //
      -0.003, 0.985, 0.005,  //
      0.002, -0.006, 1.01;
  const GyroMatrixResult r = fit_gyro_matrix(turning(T, 20.0, true, rng));
  ASSERT_TRUE(r.ok) << r.reason;
  // from 2 % to a few tenths of a percent (the field's noise sets the limit; noise-free it is < 1e-3)
  EXPECT_LT((r.T - T).cwiseAbs().maxCoeff(), 2.5e-3) << r.T;
  EXPECT_LT((r.T - T).cwiseAbs().maxCoeff(), 0.15 * (T - Mat3::Identity()).cwiseAbs().maxCoeff());
  EXPECT_GT(r.rotation_deg, 360.0);
  EXPECT_LT(r.condition, 50.0);
}

TEST(GyroMatrix, RefusesARotationAboutOneAxisOrTooLittle) {
  std::mt19937 rng(3);
  const GyroMatrixResult one = fit_gyro_matrix(turning(Mat3::Identity(), 20.0, false, rng));
  EXPECT_FALSE(one.ok);
  EXPECT_NE(one.reason.find("three axes"), std::string::npos) << one.reason;
  const GyroMatrixResult little = fit_gyro_matrix(turning(Mat3::Identity(), 1.0, true, rng));
  EXPECT_FALSE(little.ok);
  EXPECT_NE(little.reason.find("turned"), std::string::npos) << little.reason;
  EXPECT_TRUE(little.T.isIdentity());
}

TEST(CalibrationFile, RoundTripAndErrors) {
  GloveCalibration c;
  c.glove = "left-1";
  SensorCalibration s;
  s.gyr_bias_rad_s = Vec3(0.01, 0.02, 0.03);
  s.mag_S(0, 1) = 0.05;
  s.mag_in_place = true;
  s.gyr_T(1, 0) = 0.004;
  s.gyr_T(2, 2) = 1.01;
  c.sensors = {s, SensorCalibration{}};
  const std::string p = ::testing::TempDir() + "/cal.json";
  save_calibration(p, c);
  const GloveCalibration l = load_calibration(p);
  ASSERT_EQ(l.sensors.size(), 2u);
  EXPECT_EQ(l.glove, "left-1");
  EXPECT_DOUBLE_EQ(l.sensors[0].gyr_bias_rad_s.y(), 0.02);
  EXPECT_DOUBLE_EQ(l.sensors[0].mag_S(0, 1), 0.05);
  EXPECT_TRUE(l.sensors[0].mag_in_place);
  EXPECT_DOUBLE_EQ(l.sensors[0].gyr_T(1, 0), 0.004);
  EXPECT_DOUBLE_EQ(l.sensors[0].gyr_T(2, 2), 1.01);
  EXPECT_TRUE(l.sensors[1].gyr_T.isIdentity());
  EXPECT_THROW(load_calibration(::testing::TempDir() + "/nope.json"), InputError);
}

}  // namespace
}  // namespace hapticd::fusion
