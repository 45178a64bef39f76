// robust: its flags (magnetic disturbance, rest, bias estimate) and a short real-data check on BROAD.
#include <gtest/gtest.h>

#include <filesystem>

#include "engine/fusion/imu_log.h"
#include "engine/fusion/metric.h"
#include "engine/fusion/registry.h"
#include "tests/fusion/synthetic.h"

namespace hapticd::fusion {
namespace {

double err_deg(const Quat& a, const Quat& b) { return rad_to_deg(quat_angle_between(a, b)); }

TEST(Robust, FlagsAndRejectsMagneticDisturbance) {
  // 25 µT added in the sensor frame from 20 s to 30 s (a motor next to the sensor), slow rotation
  auto f = make_filter("robust", {}, 0.01);
  auto s = test::synth(50, 100, Quat::Identity(), Vec3(0, 0, deg_to_rad(5)), 1, Vec3::Zero(),
                       [](double t) { return (t > 20 && t < 30) ? Vec3(25, 0, 0) : Vec3::Zero(); });
  double worst_during = 0;
  bool flagged = false;
  for (const auto& x : s) {
    f.update(x.gyr, x.acc, &x.mag, 0.01);
    if (x.t > 21 && x.t < 30) {
      flagged = flagged || (f.status().flags & kMagDisturbed);
      worst_during = std::max(worst_during, err_deg(f.q_WS(), x.q_WS));
    }
    if (x.t > 21 && x.t < 29.9) {
      EXPECT_TRUE(f.status().flags & kMagDisturbed) << x.t;
    }
  }
  EXPECT_TRUE(flagged);
  EXPECT_LT(worst_during, 0.5);  // rejected: heading held by the gyroscope
  EXPECT_FALSE(f.status().flags & kMagDisturbed);
  EXPECT_LT(err_deg(f.q_WS(), s.back().q_WS), 0.5);
}

TEST(Robust, EstimatesGyroBiasAtRest) {
  const Vec3 bias = deg_to_rad(1.0) * Vec3(0.5, -0.8, 0.3);
  auto f = make_filter("robust", {}, 0.01);
  auto s = test::synth(30, 100, Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX())), Vec3::Zero(), 1, bias);
  for (const auto& x : s) f.update(x.gyr, x.acc, &x.mag, 0.01);
  EXPECT_TRUE(f.status().flags & kRest);
  EXPECT_LT(rad_to_deg((f.status().gyr_bias_rad_s - bias).norm()), 0.02);  // tolerance 0.02 °/s
}

TEST(Robust, EstimatesGyroBiasInMotion) {
  const Vec3 bias = deg_to_rad(1.0) * Vec3(0.6, -0.5, 0.4);
  auto f = make_filter("robust", {}, 0.01);
  auto s = test::synth(600, 100, Quat(Eigen::AngleAxisd(0.5, Vec3(1, 1, 0).normalized())),
                       Vec3(deg_to_rad(20), deg_to_rad(-15), deg_to_rad(25)), 1, bias);
  for (const auto& x : s) f.update(x.gyr, x.acc, &x.mag, 0.01);
  EXPECT_FALSE(f.status().flags & kRest);
  EXPECT_LT((f.status().gyr_bias_rad_s - bias).norm(), 0.5 * bias.norm());
  EXPECT_LT(err_deg(f.q_WS(), s.back().q_WS), 1.0);
}

TEST(Robust, RejectsSustainedAcceleration) {
  // 5 s of a constant 4 m/s² horizontal acceleration (a turning vehicle, a long push): the low-passed
  // accelerometer leaves the estimated vertical, so the inclination correction pauses instead of tilting
  auto run = [](double reject) {
    auto f = make_filter("robust", {{"acc_reject_deg", reject}}, 0.01);
    auto s = test::synth(30, 100, Quat::Identity(), Vec3::Zero());
    bool flagged = false;
    double worst = 0;
    for (auto& x : s) {
      if (x.t > 10 && x.t < 15) x.acc = x.q_WS.conjugate() * Vec3(4.0, 0, kStandardGravity_m_s2);
      f.update(x.gyr, x.acc, &x.mag, 0.01);
      flagged = flagged || (f.status().flags & kAccRejected);
      worst = std::max(worst, err_deg(f.q_WS(), x.q_WS));
    }
    return std::make_pair(flagged, worst);
  };
  const auto with = run(10.0);
  const auto without = run(0.0);
  EXPECT_TRUE(with.first);
  EXPECT_FALSE(without.first);
  EXPECT_LT(with.second, 0.5 * without.second);
}

// One BROAD trial (02, slow rotation): robust stays under 2.0° total RMSE (it gets about 1.3°).
TEST(Robust, RealDataBroadTrial02) {
  const std::filesystem::path p =
      std::filesystem::path(HAPTICD_SHARED_DIR) / "data/broad/02_undisturbed_slow_rotation_B.csv.gz";
  if (!std::filesystem::exists(p)) GTEST_SKIP() << "no BROAD data at " << p;
  const ImuLog log = read_imu_log(p.string());
  auto f = make_filter("robust", {}, log.t_s[1] - log.t_s[0]);
  RmseAccumulator acc;
  for (std::size_t i = 0; i < log.size(); ++i) {
    f.update(log.gyr_rad_s[i], log.acc_m_s2[i], log.has_mag[i] ? &log.mag_uT[i] : nullptr,
             i == 0 ? 0.0035 : log.t_s[i] - log.t_s[i - 1]);
    if (log.has_ref[i] && log.movement[i]) acc.add(f.q_WS(), log.ref_q_WS[i]);
  }
  EXPECT_GT(acc.samples(), 10000u);
  EXPECT_LT(acc.total_deg(), 2.0);
}

}  // namespace
}  // namespace hapticd::fusion
