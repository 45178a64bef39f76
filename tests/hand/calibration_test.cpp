#include "engine/hand/calibration.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>

#include "engine/core/error.h"

namespace hapticd::hand {
namespace {

Quat random_quat(std::mt19937& rng, double max_angle) {
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> a(-max_angle, max_angle);
  return Quat(Eigen::AngleAxisd(a(rng), Vec3(n(rng), n(rng), n(rng)).normalized()));
}

TEST(Calibration, ZeroPoseCancelsSensorMisplacement) {
  for (HandSide side : {HandSide::kRight, HandSide::kLeft}) {
    HandParams p;
    p.side = side;
    HandModel truth = make_hand_model(p);
    HandModel est = truth;  // nominal mounts
    std::mt19937 rng(2);
    for (int i = 1; i < truth.layout.count; ++i) {
      truth.layout.sensors[static_cast<size_t>(i)].X_GS.linear() =
          (Quat(truth.layout.sensors[static_cast<size_t>(i)].X_GS.linear()) * random_quat(rng, deg_to_rad(15)))
              .toRotationMatrix();
    }
    // palm sensor tilted 6° on the back of the hand
    truth.layout.sensors[0].X_GS.linear() =
        Eigen::AngleAxisd(deg_to_rad(6), Vec3(1, 1, 0).normalized()).toRotationMatrix();
    const Quat q_WP0(Eigen::AngleAxisd(1.1, Vec3::UnitZ()));  // hand flat on a table, any heading
    std::array<Quat, kMaxSensors> q_WS{};
    ideal_sensor_orientations(truth, JointAngles{}, q_WP0, q_WS.data());
    calibrate_zero_pose(est, q_WS.data());
    double worst = 0.0;
    for (int t = 0; t < 50; ++t) {
      JointAngles q;
      for (size_t j = 0; j < kNumJoints; ++j) {
        std::uniform_real_distribution<double> u(truth.limits[j].lo * 0.9, truth.limits[j].hi * 0.9);
        q.rad[j] = u(rng);
      }
      for (int f = 1; f < kNumFingers; ++f)
        q(static_cast<Finger>(f), Dof::kMiddleFlexion) = std::min(q(static_cast<Finger>(f), Dof::kMiddleFlexion), 1.7);
      apply_couplings(truth, q);
      ideal_sensor_orientations(truth, q, random_quat(rng, kPi), q_WS.data());
      JointAngles e;
      Quat q_WP;
      JointDiagnostics d;
      estimate_joints(est, q_WS.data(), e, q_WP, d);
      for (size_t j = 0; j < kNumJoints; ++j) worst = std::max(worst, std::abs(rad_to_deg(e.rad[j] - q.rad[j])));
    }
    EXPECT_LT(worst, 0.01);
  }
}

// Pinch poses on the true hand: finger postures varied, thumb solved to meet each fingertip.
std::vector<PinchSample> pinch_sequence(const HandModel& truth, std::mt19937& rng) {
  std::vector<PinchSample> out;
  std::uniform_real_distribution<double> mcp(0.3, 1.1), pip(0.3, 1.2), abd(-0.2, 0.2);
  for (int f = 1; f < kNumFingers; ++f) {
    const auto F = static_cast<Finger>(f);
    int kept = 0;
    for (int tries = 0; tries < 60 && kept < 8; ++tries) {
      JointAngles q;
      q(F, Dof::kBaseFlexion) = mcp(rng);
      q(F, Dof::kBaseAbduction) = abd(rng);
      q(F, Dof::kMiddleFlexion) = pip(rng);
      apply_couplings(truth, q);
      if (solve_thumb_pinch(truth, F, q) < 1e-7) {
        out.push_back({F, q});
        ++kept;
      }
    }
    EXPECT_GE(kept, 4) << "finger " << f << " unreachable by the thumb";
  }
  return out;
}

TEST(Calibration, LinkLengthsRecoveredFromPinchesWithin1mm) {
  std::mt19937 rng(4);
  HandParams p;
  HandModel start = make_hand_model(p);
  for (size_t f = 0; f < kNumFingers; ++f) {
    for (size_t k = 0; k < kSegmentsPerDigit; ++k) {
      p.length_override_m[f][k] = start.digits[f].length_m[k] * (rng() % 2 ? 1.1 : 0.9);
    }
  }
  const HandModel truth = make_hand_model(p);
  const auto samples = pinch_sequence(truth, rng);
  const LinkLengthResult r = calibrate_link_lengths(start, samples);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_GT(r.residual_rms_before_m, 0.005);
  EXPECT_LT(r.residual_rms_after_m, 1e-4);
  for (size_t f = 0; f < kNumFingers; ++f) {
    for (size_t k = 0; k < kSegmentsPerDigit; ++k) {
      EXPECT_NEAR(r.length_m[f][k], truth.digits[f].length_m[k], 1e-3)
          << segment_name(segment_index(static_cast<Finger>(f), static_cast<int>(k)));
    }
  }
  apply_link_lengths(start, r);
  EXPECT_NEAR(start.digits[1].length_m[0], truth.digits[1].length_m[0], 1e-3);
}

TEST(Calibration, PrototypeGloveFitsTheSensedDigitsAndKeepsTheOthers) {
  // a pinch script for all fingers on the 6-sensor prototype (thumb and index sensed)
  std::mt19937 rng(4);
  HandParams p;
  p.layout = LayoutId::kPrototype6;
  HandModel start = make_hand_model(p);
  for (size_t f = 0; f < kNumFingers; ++f) {
    for (size_t k = 0; k < kSegmentsPerDigit; ++k)
      p.length_override_m[f][k] = start.digits[f].length_m[k] * (rng() % 2 ? 1.1 : 0.9);
  }
  const HandModel truth = make_hand_model(p);
  auto samples = pinch_sequence(truth, rng);
  for (PinchSample& s : samples) {  // what the glove reports for the unsensed fingers: nothing measured
    if (s.finger != Finger::kIndex) s.q = JointAngles{};
  }
  const LinkLengthResult r = calibrate_link_lengths(start, samples);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_LT(r.samples, static_cast<int>(samples.size()));
  for (size_t k = 0; k < kSegmentsPerDigit; ++k) {
    EXPECT_NEAR(r.length_m[0][k], truth.digits[0].length_m[k], 1e-3) << "thumb " << k;
    EXPECT_NEAR(r.length_m[1][k], truth.digits[1].length_m[k], 1e-3) << "index " << k;
    EXPECT_EQ(r.length_m[2][k], start.digits[2].length_m[k]) << "middle " << k;  // not measured: kept
  }
}

// A palm sensor strapped on 3° askew about the palm's normal: the zero pose cannot see it (hand flat);
// the flexed fingers of the pinch samples can. After step 2b the estimated joints match the truth.
TEST(Calibration, PalmHeadingFromFlexedFingers) {
  const HandModel nominal = make_hand_model({});
  HandModel truth = nominal;
  Pose& X = truth.layout.sensors[0].X_GS;
  X.linear() = (Eigen::AngleAxisd(deg_to_rad(3.0), Vec3::UnitZ()).toRotationMatrix() * X.linear()).eval();
  std::array<Quat, kMaxSensors> zero{};
  const Quat q_WP0(Eigen::AngleAxisd(0.4, Vec3::UnitZ()));
  ideal_sensor_orientations(truth, JointAngles{}, q_WP0, zero.data());
  std::mt19937 rng(6);
  const auto pinches = pinch_sequence(truth, rng);
  std::vector<std::array<Quat, kMaxSensors>> q_WS(pinches.size());
  std::vector<Finger> fingers;
  for (size_t k = 0; k < pinches.size(); ++k) {
    ideal_sensor_orientations(truth, pinches[k].q, q_WP0 * Quat(Eigen::AngleAxisd(0.1 * k, Vec3::UnitY())),
                              q_WS[k].data());
    fingers.push_back(pinches[k].finger);
  }
  HandModel est = nominal;
  calibrate_zero_pose(est, zero.data());
  auto worst_abduction_error = [&](const HandModel& m) {
    double worst = 0.0;
    JointAngles q;
    Quat q_WP;
    JointDiagnostics d;
    for (size_t k = 0; k < pinches.size(); ++k) {
      estimate_joints(m, q_WS[k].data(), q, q_WP, d);
      const Finger f = pinches[k].finger;
      worst = std::max(worst, std::abs(q(f, Dof::kBaseAbduction) - pinches[k].q(f, Dof::kBaseAbduction)));
    }
    return rad_to_deg(worst);
  };
  EXPECT_GT(worst_abduction_error(est), 1.0);  // the askew palm shows up as abduction when fingers flex
  const double delta = calibrate_palm_heading(est, zero.data(), q_WS, fingers);
  EXPECT_NEAR(std::abs(rad_to_deg(delta)), 3.0, 0.06);
  EXPECT_LT(worst_abduction_error(est), 0.1);
  // nothing to correct on the true mounts: not applied
  HandModel right = truth;
  calibrate_zero_pose(right, zero.data());
  EXPECT_EQ(calibrate_palm_heading(right, zero.data(), q_WS, fingers), 0.0);
}

TEST(Calibration, DegeneratePinchesAreRefused) {
  const HandModel m = make_hand_model({});
  std::mt19937 rng(4);
  auto samples = pinch_sequence(m, rng);
  std::vector<PinchSample> same(6, samples.front());  // one posture repeated: lengths not determined
  const LinkLengthResult r = calibrate_link_lengths(m, same);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("condition"), std::string::npos);
}

TEST(Calibration, FileRoundTrip) {
  HandParams p;
  p.side = HandSide::kLeft;
  p.layout = LayoutId::kDevices11;
  HandModel m = make_hand_model(p);
  m.layout.sensors[3].X_GS.linear() = Eigen::AngleAxisd(0.2, Vec3::UnitY()).toRotationMatrix();
  HandCalibration c = calibration_from_model(m);
  c.gyro_bias_rad_s[2] = Vec3(0.01, 0.02, -0.03);
  c.gyro_T[2](0, 1) = 0.004;
  c.gyro_T[2](1, 1) = 0.99;
  c.length_m[1][0] = 0.047;
  const std::string path = ::testing::TempDir() + "cal_roundtrip.json";
  write_calibration_json(path, c);
  const HandCalibration back = read_calibration_json(path);
  EXPECT_EQ(back.side, HandSide::kLeft);
  EXPECT_EQ(back.layout, LayoutId::kDevices11);
  EXPECT_EQ(back.sensor_count, 11);
  EXPECT_DOUBLE_EQ(back.length_m[1][0], 0.047);
  EXPECT_LT(quat_angle_between(back.q_GS[3], c.q_GS[3]), 1e-12);
  EXPECT_EQ(back.gyro_bias_rad_s[2], c.gyro_bias_rad_s[2]);
  EXPECT_EQ(back.gyro_T[2], c.gyro_T[2]);
  EXPECT_TRUE(back.gyro_T[0].isIdentity());
  HandModel m2 = make_hand_model(p);
  apply_calibration(m2, back);
  EXPECT_DOUBLE_EQ(m2.digits[1].length_m[0], 0.047);
  HandModel other = make_hand_model({});
  EXPECT_THROW(apply_calibration(other, back), InputError);
  {
    std::ofstream bad(path);
    bad << R"({"format": "hapticd-hand-calibration", "version": 1, "side": "up"})";
  }
  try {
    read_calibration_json(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("side"), std::string::npos);
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace hapticd::hand
