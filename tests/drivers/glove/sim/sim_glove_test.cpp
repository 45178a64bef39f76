#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "drivers/glove/sim/sim_glove.h"
#include "engine/core/error.h"
#include "engine/hand/device_field.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::glove::sim {
namespace {

using hand::Dof;

hand::HandModel model_for(hand::LayoutId layout) {
  hand::HandParams p;
  p.layout = layout;
  return hand::make_hand_model(p);
}

SimGloveOptions ideal(const std::string& motion) {
  SimGloveOptions o;
  o.motion = motion;
  o.noise = false;
  o.imperfections = false;
  o.imu.delay_s = 0.0;  // samples of the motion at their own time (the low-pass delay has its own test)
  return o;
}

std::vector<GloveFrame> run(SimGlove& g, double seconds, std::vector<SimTruth>* truth = nullptr, int batch = 1) {
  std::vector<GloveFrame> frames;
  std::vector<GloveFrame> buf(static_cast<size_t>(batch));
  std::vector<SimTruth> tb(static_cast<size_t>(batch));
  const int n = static_cast<int>(std::llround(seconds * g.options().rate_Hz));
  for (int k = 0; k < n; k += batch) {
    const double t = static_cast<double>(std::min(k + batch - 1, n - 1)) / g.options().rate_Hz;
    const int got = g.read_until(t, buf.data(), tb.data(), batch);
    for (int i = 0; i < got; ++i) {
      frames.push_back(buf[static_cast<size_t>(i)]);
      if (truth) truth->push_back(tb[static_cast<size_t>(i)]);
    }
  }
  return frames;
}

Vec3 counts(const std::array<int16_t, 3>& c) { return Vec3(c[0], c[1], c[2]); }

// ---- at rest --------------------------------------------------------------------------------------

TEST(SimGlove, AtRestReadsGravityAndEarthFieldInCounts) {
  for (auto layout : {hand::LayoutId::kPaper12, hand::LayoutId::kPrototype6}) {
    const hand::HandModel m = model_for(layout);
    SimGlove g(m, ideal("still"));
    g.start();
    std::vector<SimTruth> truth;
    const auto frames = run(g, 0.2, &truth);
    ASSERT_EQ(frames.size(), 200u);
    const GloveFrame& f = frames.back();
    const SimTruth& tr = truth.back();
    ASSERT_EQ(f.sensor_count, m.layout.count);
    const Vec3 B_W = EarthField{}.field_W_uT();
    for (int i = 0; i < f.sensor_count; ++i) {
      const RawSensorSample& s = f.sensors[static_cast<size_t>(i)];
      const Mat3 R_SW = tr.q_WS[static_cast<size_t>(i)].toRotationMatrix().transpose();
      // +1 g up: 16384 counts at ±2 g, in the sensor's axes
      const Vec3 acc_expect = R_SW * Vec3(0, 0, 16384.0);
      EXPECT_LE((counts(s.acc) - acc_expect).cwiseAbs().maxCoeff(), 0.5 + 1e-6) << "sensor " << i;
      EXPECT_EQ(counts(s.gyr), Vec3::Zero()) << "sensor " << i;
      // 47 µT at 1.3 Ga (10.9 counts/µT) = 512 counts, in the sensor's axes
      const Vec3 mag_expect = R_SW * B_W * 10.9;
      EXPECT_LE((counts(s.mag) - mag_expect).cwiseAbs().maxCoeff(), 0.5 + 1e-6) << "sensor " << i;
      EXPECT_NEAR(counts(s.mag).norm(), 47.0 * 10.9, 1.0);
      EXPECT_EQ(s.status & (kSensorPresent | kImuFresh), kSensorPresent | kImuFresh);
      EXPECT_EQ(s.temp, -2220);
    }
    // the palm lies level: its z axis is up, fingers along the heading (30° from east)
    EXPECT_EQ(f.sensors[0].acc, (std::array<int16_t, 3>{0, 0, 16384}));
    const Vec3 palm_mag = Eigen::AngleAxisd(deg_to_rad(-30.0), Vec3::UnitZ()) * B_W * 10.9;
    EXPECT_EQ(counts(f.sensors[0].mag), palm_mag.array().round().matrix());
  }
}

TEST(SimGlove, ImperfectSensorsAtRestStillReadOneG) {
  // with biases and scale errors the norm moves by their size, not more: ±(20–30 mg + 1 %)
  SimGloveOptions o = ideal("still");
  o.imperfections = true;
  SimGlove g(model_for(hand::LayoutId::kPaper12), o);
  g.start();
  const auto frames = run(g, 0.05);
  for (int i = 0; i < frames.back().sensor_count; ++i) {
    const double n = counts(frames.back().sensors[static_cast<size_t>(i)].acc).norm() / 16384.0;
    EXPECT_NEAR(n, 1.0, 0.1) << "sensor " << i;
    const Vec3 w = counts(frames.back().sensors[static_cast<size_t>(i)].gyr) / 131.0;  // °/s: the bias
    EXPECT_LT(w.norm(), 20.0);
    // the gyroscope at rest reads its bias, quantised
    const Vec3 bias_counts = g.sensor_errors(i).gyr_bias_rad_s / SensorRanges{}.gyr_rad_s_per_count();
    EXPECT_EQ(counts(frames.back().sensors[static_cast<size_t>(i)].gyr), bias_counts.array().round().matrix());
  }
}

// ---- gyroscope integration ------------------------------------------------------------------------

// Integrates gyroscope rates (rad/s, sensor axes) from the true initial orientation, midpoint rule.
double worst_integration_error_deg(const std::vector<GloveFrame>& frames, const std::vector<SimTruth>& truth,
                                   double rad_s_per_count, bool use_truth_rates) {
  double worst = 0.0;
  const int n = truth.front().sensor_count;
  const double dt = truth[1].t_s - truth[0].t_s;
  for (int i = 0; i < n; ++i) {
    const size_t s = static_cast<size_t>(i);
    Quat q = truth.front().q_WS[s];
    auto rate = [&](size_t k) {
      return use_truth_rates ? truth[k].w_S_rad_s[s] : Vec3(counts(frames[k].sensors[s].gyr) * rad_s_per_count);
    };
    for (size_t k = 0; k + 1 < truth.size(); ++k) {
      const Vec3 w = 0.5 * (rate(k) + rate(k + 1));
      const double a = w.norm() * dt;
      if (a > 0) q = (q * Quat(Eigen::AngleAxisd(a, w.normalized()))).normalized();
      worst = std::max(worst, rad_to_deg(quat_angle_between(q, truth[k + 1].q_WS[s])));
    }
  }
  return worst;
}

TEST(SimGlove, IntegratedGyroscopeMatchesTruthOrientation) {
  SimGloveOptions o = ideal("random");
  o.ranges.gyro = GyroRange::k2000dps;  // random motion of the fingers exceeds ±250 °/s
  o.motion_params.duration_s = 10.0;
  SimGlove g(model_for(hand::LayoutId::kPaper12), o);
  g.start();
  std::vector<SimTruth> truth;
  const auto frames = run(g, 10.0, &truth);
  const double exact = worst_integration_error_deg(frames, truth, 0, true);
  const double from_counts = worst_integration_error_deg(frames, truth, o.ranges.gyr_rad_s_per_count(), false);
  std::printf(
      "[ figure ] integrated gyro vs truth over 10 s of random motion, 12 sensors: worst %.4f deg (SI rates), %.4f deg "
      "(counts, ±2000 dps)\n",
      exact, from_counts);
  EXPECT_LT(exact, 0.01);
  EXPECT_LT(from_counts, 0.1);
  // the motion really rotates the segments
  double max_rate = 0;
  for (const auto& t : truth)
    for (int i = 0; i < t.sensor_count; ++i) max_rate = std::max(max_rate, t.w_S_rad_s[static_cast<size_t>(i)].norm());
  EXPECT_GT(rad_to_deg(max_rate), 100.0);
}

TEST(SimGlove, ExperimentOneGyroIntegrationAtPaperRange) {
  // at the paper's ±250 °/s, Exp. 1 with the palm following the path never saturates
  SimGlove g(model_for(hand::LayoutId::kPaper12), ideal("eight_follow"));
  g.start();
  std::vector<SimTruth> truth;
  const auto frames = run(g, g.motion_duration_s(), &truth);
  const double err = worst_integration_error_deg(frames, truth, SensorRanges{}.gyr_rad_s_per_count(), false);
  std::printf("[ figure ] eight_follow (%.1f s): integrated gyro counts vs truth, worst %.4f deg\n",
              g.motion_duration_s(), err);
  EXPECT_LT(err, 0.1);
}

TEST(SimGlove, ImuSamplesReadTheMotionOfTheLowPassDelayBefore) {
  // the MPU6050's low-pass filter (DLPF_CFG 3, the firmware's) delays its samples by 4.8 ms
  for (const double rate_hz : {100.0, 1000.0}) {
    SimGloveOptions o = ideal("random");
    o.imu.delay_s = kMpu6050Dlpf3Delay_s;
    o.rate_Hz = rate_hz;
    o.ranges.gyro = GyroRange::k2000dps;
    o.ranges.acc = AccRange::k16g;
    o.motion_params.duration_s = 4.0;
    SimGlove g(model_for(hand::LayoutId::kPaper12), o);
    g.start();
    std::vector<SimTruth> truth;
    const auto frames = run(g, 4.0, &truth);
    double worst_delayed = 0.0, worst_undelayed = 0.0, worst_acc = 0.0;
    SimTruth then;
    for (size_t k = static_cast<size_t>(rate_hz); k < frames.size(); ++k) {
      g.truth_at(truth[k].t_s - o.imu.delay_s, then);
      for (int i = 0; i < truth[k].sensor_count; ++i) {
        const auto s = static_cast<size_t>(i);
        const Vec3 w = counts(frames[k].sensors[s].gyr) * o.ranges.gyr_rad_s_per_count();
        const Vec3 f = counts(frames[k].sensors[s].acc) * o.ranges.acc_m_s2_per_count();
        worst_delayed = std::max(worst_delayed, (w - then.w_S_rad_s[s]).norm());
        worst_undelayed = std::max(worst_undelayed, (w - truth[k].w_S_rad_s[s]).norm());
        worst_acc = std::max(worst_acc, (f - then.f_S_m_s2[s]).norm());
      }
    }
    std::printf(
        "[ figure ] %.0f frames/s: gyroscope vs the rate 4.8 ms before, worst %.4f rad/s (vs the rate at the "
        "sample's time %.3f rad/s); accelerometer %.4f m/s^2\n",
        rate_hz, worst_delayed, worst_undelayed, worst_acc);
    EXPECT_LT(worst_delayed, 0.02) << rate_hz;  // linear between samples, plus quantisation
    EXPECT_GT(worst_undelayed, 10.0 * worst_delayed) << rate_hz;
    EXPECT_LT(worst_acc, 0.2) << rate_hz;
  }
}

// The stream reuses the kinematics stencil points it computed for earlier frames (sim_glove.h
// kinematics_at); what it reports must be what a fresh computation at the same time gives, on the sample
// grid (where four of five points are reused), off it, and across the wrap of a repeating motion.
TEST(SimGlove, StreamedTruthIsTheTruthComputedAfresh) {
  struct Case {
    double rate_hz, stencil_step_s;
    bool repeat;
  };
  for (const Case c : {Case{1000.0, 1e-3, false}, Case{1000.0, 0.7e-3, false}, Case{250.0, 4e-3, true}}) {
    SimGloveOptions o = ideal("random");
    o.rate_Hz = c.rate_hz;
    o.stencil_step_s = c.stencil_step_s;
    o.repeat = c.repeat;
    o.motion_params.duration_s = 1.5;
    SimGlove g(model_for(hand::LayoutId::kPaper12), o);
    g.start();
    std::vector<SimTruth> truth;
    run(g, 3.0, &truth);
    ASSERT_EQ(truth.size(), static_cast<size_t>(3.0 * c.rate_hz));
    double worst_w = 0.0, worst_f = 0.0, worst_q = 0.0, worst_tip = 0.0;
    SimTruth fresh;
    for (const SimTruth& streamed : truth) {
      g.truth_at(streamed.t_s, fresh);
      for (int i = 0; i < streamed.sensor_count; ++i) {
        const auto s = static_cast<size_t>(i);
        worst_w = std::max(worst_w, (streamed.w_S_rad_s[s] - fresh.w_S_rad_s[s]).norm());
        worst_f = std::max(worst_f, (streamed.f_S_m_s2[s] - fresh.f_S_m_s2[s]).norm());
        worst_q = std::max(worst_q, streamed.q_WS[s].angularDistance(fresh.q_WS[s]));
      }
      for (size_t f = 0; f < kNumFingers; ++f)
        worst_tip = std::max(worst_tip, (streamed.p_W_tip[f] - fresh.p_W_tip[f]).norm());
    }
    // the grid's times differ from t + (k − 2)·h by rounding only; a wrong point reused would be 1e-2 off
    EXPECT_LT(worst_w, 1e-7) << c.rate_hz << " Hz, step " << c.stencil_step_s;
    EXPECT_LT(worst_f, 1e-5) << c.rate_hz << " Hz, step " << c.stencil_step_s;
    EXPECT_LT(worst_q, 1e-12) << c.rate_hz << " Hz, step " << c.stencil_step_s;
    EXPECT_LT(worst_tip, 1e-12) << c.rate_hz << " Hz, step " << c.stencil_step_s;
  }
}

TEST(SimGlove, ARefusedImuDelayNamesTheOption) {
  SimGloveOptions o = ideal("still");
  o.imu.delay_s = 0.05;
  o.rate_Hz = 8000.0;  // 400 samples back: more than it keeps
  try {
    SimGlove g(model_for(hand::LayoutId::kPaper12), o);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("imu_delay_s"), std::string::npos) << e.what();
  }
}

// ---- accelerometer on a circle --------------------------------------------------------------------

class CircleMotion final : public Motion {
 public:
  CircleMotion(double radius, double rate, bool turn) : r_(radius), w_(rate), turn_(turn) {}
  double duration_s() const noexcept override { return 5.0; }
  void sample(double t, MotionSample& out) const noexcept override {
    out.q = grasp_pose();
    out.X_WP = Pose::Identity();
    if (turn_) {
      // a turntable: the palm rides at radius r, facing along its motion
      out.X_WP.linear() = Eigen::AngleAxisd(w_ * t, Vec3::UnitZ()).toRotationMatrix();
      out.X_WP.translation() = Vec3(0, 0, 1) + out.X_WP.linear() * Vec3(r_, 0, 0);
    } else {
      out.X_WP.translation() = Vec3(r_ * std::cos(w_ * t), r_ * std::sin(w_ * t), 1.0);
    }
  }

 private:
  double r_, w_;
  bool turn_;
};

TEST(SimGlove, AccelerometerReadsCentripetalAccelerationOnACircle) {
  const double r = 0.25, w = 2.0 * kPi * 1.0;  // |a| = w²r = 9.87 m/s² ≈ 1 g
  for (bool turn : {false, true}) {
    SimGloveOptions o = ideal("circle");
    o.ranges.acc = AccRange::k4g;
    SimGlove g(model_for(hand::LayoutId::kPaper12), o, std::make_shared<CircleMotion>(r, w, turn));
    g.start();
    std::vector<SimTruth> truth;
    const auto frames = run(g, 2.0, &truth);
    double worst_counts = 0.0, worst_si = 0.0;
    for (size_t k = 100; k < frames.size(); k += 37) {
      const SimTruth& tr = truth[k];
      for (int i = 0; i < tr.sensor_count; ++i) {
        const size_t s = static_cast<size_t>(i);
        // turntable: every point circles the axis (x = y = 0); translating: every point moves as the palm
        const Vec3 p = turn ? tr.p_W_sensor[s] : Vec3(tr.X_WP.translation());
        // centripetal toward the circle's centre: −w²·(p_x, p_y, 0); the accelerometer adds +g up
        const Vec3 a_W(-w * w * p.x(), -w * w * p.y(), 0.0);
        const Mat3 R_SW = tr.q_WS[s].toRotationMatrix().transpose();
        const Vec3 f_expect = R_SW * (a_W + Vec3(0, 0, kStandardGravity_m_s2));
        worst_si = std::max(worst_si, (tr.f_S_m_s2[s] - f_expect).norm());
        const Vec3 c_expect = f_expect / o.ranges.acc_m_s2_per_count();
        worst_counts = std::max(worst_counts, (counts(frames[k].sensors[s].acc) - c_expect).cwiseAbs().maxCoeff());
        if (turn) {
          const Vec3 w_S = R_SW * Vec3(0, 0, w);
          EXPECT_LT((tr.w_S_rad_s[s] - w_S).norm(), 1e-7);
        } else {
          EXPECT_LT(tr.w_S_rad_s[s].norm(), 1e-9);
        }
      }
    }
    std::printf(
        "[ figure ] circle r=%.2f m at 1 Hz (%s): accelerometer vs analytic centripetal + g: worst %.2e m/s^2, %.2f "
        "counts\n",
        r, turn ? "turntable" : "translating", worst_si, worst_counts);
    EXPECT_LT(worst_si, 1e-5);
    EXPECT_LE(worst_counts, 0.5 + 1e-3);
  }
}

// ---- magnetic field: dipoles ----------------------------------------------------------------------

TEST(SimGlove, DeviceDipoleIsCarriedByItsSegmentAndMatchesTheBroadsideFormula) {
  // devices-11: every finger's intermediate sensor rides on its device; the device's magnet sits 20 mm
  // further along the bone, moment 0.005 A·m² dorsal (segment z): the sensor is broadside to it
  SimGloveOptions o = ideal("index_flexion");
  o.room.earth.magnitude_uT = 0.0;  // the index device alone
  o.devices = "index";
  SimGlove g(model_for(hand::LayoutId::kDevices11), o);
  g.start();
  std::vector<SimTruth> truth;
  run(g, 4.0, &truth);
  const hand::HandModel& m = g.true_model();
  const int on_dev = m.layout.sensor_of_segment[static_cast<size_t>(hand::segment_index(Finger::kIndex, 1))];
  const int prox = m.layout.sensor_of_segment[static_cast<size_t>(hand::segment_index(Finger::kIndex, 0))];
  ASSERT_GE(on_dev, 0);
  ASSERT_TRUE(m.layout.sensors[static_cast<size_t>(on_dev)].on_device);
  ASSERT_TRUE(g.device(Finger::kIndex).present);
  EXPECT_EQ(g.device(Finger::kIndex).segment, hand::segment_index(Finger::kIndex, 1));
  const double broadside = -1e-7 * 0.005 / std::pow(0.020, 3) * 1e6;  // −62.5 µT along the moment
  double min_prox = 1e9, max_prox = 0;
  for (const SimTruth& t : truth) {
    // own device: carried with the sensor, constant in the sensor frame
    const Vec3 b = t.B_S_uT[static_cast<size_t>(on_dev)];
    EXPECT_NEAR(b.z(), broadside, 1e-9);
    EXPECT_NEAR(b.x(), 0.0, 1e-9);
    EXPECT_NEAR(b.y(), 0.0, 1e-9);
    const double bp = t.B_S_uT[static_cast<size_t>(prox)].norm();
    min_prox = std::min(min_prox, bp);
    max_prox = std::max(max_prox, bp);
  }
  std::printf(
      "[ figure ] devices-11, 0.005 A·m^2: index device sensor %.1f µT (analytic broadside %.1f); index proximal "
      "sensor sees %.1f…%.1f µT while flexing\n",
      truth.back().B_S_uT[static_cast<size_t>(on_dev)].z(), broadside, min_prox, max_prox);
  // the proximal sensor, 4 cm away, sees the device move as the PIP flexes
  EXPECT_GT(max_prox - min_prox, 0.3);
}

TEST(SimGlove, DipoleAgainstAnalyticFieldSeenFromEverySensor) {
  SimGloveOptions o = ideal("random");
  o.motion_params.duration_s = 3.0;
  o.devices = "thumb,index";
  SimGlove g(model_for(hand::LayoutId::kPaper12), o);
  g.start();
  std::vector<SimTruth> truth;
  run(g, 2.0, &truth);
  const SimTruth& t = truth.back();
  hand::HandPose P;
  hand::forward_kinematics(g.true_model(), t.q, t.X_WP, P);
  for (int i = 0; i < t.sensor_count; ++i) {
    const size_t s = static_cast<size_t>(i);
    Vec3 B = EarthField{}.field_W_uT();
    for (Finger f : {Finger::kThumb, Finger::kIndex}) {
      const SimDevice& d = g.device(f);
      const Pose& X = P.X_WG[static_cast<size_t>(d.segment)];
      B += dipole_field_W_uT(X.linear() * d.m_G_Am2, X * d.p_G_m, t.p_W_sensor[s]);
    }
    EXPECT_LT((t.B_S_uT[s] - t.q_WS[s].toRotationMatrix().transpose() * B).norm(), 1e-9);
  }
}

// The engine's prediction of the devices' field (engine/hand/device_field.h) is the field the simulated
// glove makes, when it is given the true hand, mounts and magnets.
TEST(SimGlove, EnginePredictsTheDevicesFieldAtEverySensor) {
  SimGloveOptions o = ideal("random");
  o.motion_params.duration_s = 3.0;
  o.room.earth.magnitude_uT = 0.0;
  o.misplacement_mm = 3.0;
  SimGlove g(model_for(hand::LayoutId::kDevices11), o);
  g.start();
  std::vector<SimTruth> truth;
  run(g, 2.0, &truth);
  const SimTruth& t = truth.back();
  hand::HandModel m = g.true_model();
  for (int i = 0; i < m.layout.count; ++i) m.layout.sensors[static_cast<size_t>(i)].X_GS = g.true_X_GS(i);
  hand::DeviceFieldModel field;
  for (int f = 0; f < kNumFingers; ++f) {
    const SimDevice& d = g.device(static_cast<Finger>(f));
    ASSERT_TRUE(d.present);
    field.magnets[static_cast<size_t>(f)] = {d.segment, d.p_G_m, d.m_G_Am2};
    ++field.magnet_count;
  }
  hand::HandPose P;
  hand::forward_kinematics(m, t.q, P);
  std::array<Vec3, kMaxSensors> B{};
  hand::device_field_S_uT(m, field, P, nullptr, B.data());
  double largest = 0.0;
  for (int i = 0; i < t.sensor_count; ++i) {
    const size_t s = static_cast<size_t>(i);
    EXPECT_LT((t.B_S_uT[s] - B[s]).norm(), 1e-9) << "sensor " << i;
    largest = std::max(largest, B[s].norm());
  }
  EXPECT_GT(largest, 10.0);  // the devices do disturb the glove
}

TEST(SimGlove, MotorActivityScalesTheMoment) {
  SimGloveOptions o = ideal("still");
  o.room.earth.magnitude_uT = 0.0;
  SimGlove g(model_for(hand::LayoutId::kDevices11), o);
  g.start();
  SimTruth a, b;
  g.truth_at(0.5, a);
  g.set_motor_activity(Finger::kIndex, 1.0);
  g.truth_at(0.5, b);
  const int prox = g.true_model().layout.sensor_of_segment[static_cast<size_t>(hand::segment_index(Finger::kIndex, 0))];
  // the index proximal sensor sees mostly the index device: its share grows by 1 + gain
  EXPECT_GT(b.B_S_uT[static_cast<size_t>(prox)].norm(), a.B_S_uT[static_cast<size_t>(prox)].norm() * 1.05);
}

TEST(SimGlove, StrongDeviceOverflowsTheMagnetometer) {
  SimGloveOptions o = ideal("still");
  o.dipole_moment_Am2 = 0.03;  // −375 µT on the device's sensor: beyond ±1.3 Ga (188 µT)
  SimGlove g(model_for(hand::LayoutId::kDevices11), o);
  g.start();
  const auto frames = run(g, 0.1);
  const int on_dev =
      g.true_model().layout.sensor_of_segment[static_cast<size_t>(hand::segment_index(Finger::kIndex, 1))];
  const RawSensorSample& s = frames.back().sensors[static_cast<size_t>(on_dev)];
  EXPECT_TRUE(s.status & kMagOverflow);
  EXPECT_EQ(s.mag[2], kMagOverflowCounts);
  EXPECT_FALSE(frames.back().sensors[0].status & kMagOverflow);  // the palm is far enough
  // at ±8.1 Ga it reads again
  o.ranges.mag = MagGain::k8_1Ga;
  SimGlove g2(model_for(hand::LayoutId::kDevices11), o);
  g2.start();
  const auto f2 = run(g2, 0.1);
  EXPECT_FALSE(f2.back().sensors[static_cast<size_t>(on_dev)].status & kMagOverflow);
}

// ---- magnetometer rate ----------------------------------------------------------------------------

TEST(SimGlove, MagnetometerSamplesAt75HzAndHoldsInBetween) {
  SimGloveOptions o;  // noise and imperfections on: the phase differs per sensor
  o.motion = "random";
  SimGlove g(model_for(hand::LayoutId::kPaper12), o);
  g.start();
  const auto frames = run(g, 2.0);
  for (int i = 0; i < frames[0].sensor_count; ++i) {
    const size_t s = static_cast<size_t>(i);
    int fresh = 0;
    for (size_t k = 0; k < frames.size(); ++k) {
      const bool f = frames[k].sensors[s].status & kMagFresh;
      fresh += f;
      if (!f && k > 0) {
        EXPECT_EQ(frames[k].sensors[s].mag, frames[k - 1].sensors[s].mag);
      }
      EXPECT_TRUE(frames[k].sensors[s].status & kImuFresh);
    }
    EXPECT_NEAR(fresh, 150, 1) << "sensor " << i;  // 75 Hz over 2 s
  }
}

// ---- determinism ----------------------------------------------------------------------------------

bool same(const GloveFrame& a, const GloveFrame& b) {
  if (a.glove_time_us != b.glove_time_us || a.sequence != b.sequence || a.sensor_count != b.sensor_count) return false;
  for (int i = 0; i < a.sensor_count; ++i) {
    const auto& x = a.sensors[static_cast<size_t>(i)];
    const auto& y = b.sensors[static_cast<size_t>(i)];
    if (x.acc != y.acc || x.gyr != y.gyr || x.mag != y.mag || x.status != y.status || x.temp != y.temp) return false;
  }
  return true;
}

TEST(SimGlove, SameSeedSameFramesDifferentSeedDifferentNoise) {
  SimGloveOptions o;
  o.motion = "random";
  o.seed = 7;
  const hand::HandModel m = model_for(hand::LayoutId::kPaper12);
  SimGlove a(m, o), b(m, o);
  a.start();
  b.start();
  const auto fa = run(a, 1.0, nullptr, 1);
  const auto fb = run(b, 1.0, nullptr, 7);  // a different batching of the same clock
  ASSERT_EQ(fa.size(), fb.size());
  for (size_t k = 0; k < fa.size(); ++k) ASSERT_TRUE(same(fa[k], fb[k])) << "frame " << k;
  o.seed = 8;
  SimGlove c(m, o);
  c.start();
  const auto fc = run(c, 1.0);
  size_t differ = 0;
  for (size_t k = 0; k < fa.size(); ++k) differ += !same(fa[k], fc[k]);
  EXPECT_GT(differ, fa.size() * 9 / 10);
  // restarting replays the run
  a.start();
  const auto fa2 = run(a, 0.2);
  for (size_t k = 0; k < fa2.size(); ++k) ASSERT_TRUE(same(fa[k], fa2[k]));
}

TEST(SimGlove, ReadFollowsItsClockAndKeepsTheNewest) {
  SimGloveOptions o = ideal("still");
  SimGlove g(model_for(hand::LayoutId::kPrototype5), o);
  double now = 0.0;
  g.set_clock([&] { return now; });
  g.start();
  std::array<GloveFrame, 4> buf{};
  EXPECT_EQ(g.read(buf.data(), 4), 1);  // sample 0 at t = 0
  EXPECT_EQ(g.read(buf.data(), 4), 0);  // nothing new
  now = 0.0105;                         // samples 1…10 due; the newest 4 returned, oldest first
  EXPECT_EQ(g.read(buf.data(), 4), 4);
  EXPECT_EQ(buf[0].sequence, 7u);
  EXPECT_EQ(buf[3].sequence, 10u);
  EXPECT_EQ(buf[3].glove_time_us, 10000u);
  EXPECT_EQ(g.health().frames_overrun, 6u);
  EXPECT_EQ(g.health().frames_received, 11u);
  EXPECT_TRUE(g.health().connected);
  EXPECT_EQ(g.health().sensor_count, 5);
  EXPECT_EQ(g.last_truth().sample_index, 10u);
}

TEST(SimGlove, ReadAllocatesNothing) {
  SimGloveOptions o;
  o.motion = "calib_flat+eight_follow";
  o.devices = "all";
  SimGlove g(model_for(hand::LayoutId::kPaper12), o);
  double now = 0.0;
  g.set_clock([&] { return now; });
  g.start();
  std::array<GloveFrame, 8> buf{};
  g.read(buf.data(), 8);
  test::AllocCounter counter;
  int total = 0;
  for (int k = 1; k <= 2000; ++k) {
    now = k * 1e-3;
    total += g.read(buf.data(), 8);
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(total, 2000);
}

// ---- options --------------------------------------------------------------------------------------

// `hapticd run --seed N` documents 0 <= N <= 2^63-1 and hands N to the simulated glove: every such seed
// reaches it exactly (a double would round seeds above 2^53), and none above is taken.
TEST(SimGloveOptions, EverySeedOfTheDocumentedRangeIsExact) {
  EXPECT_EQ(parse_sim_glove_options({{"seed", "9223372036854775807"}}).seed, 9223372036854775807ULL);
  EXPECT_EQ(parse_sim_glove_options({{"seed", "9007199254740993"}}).seed, 9007199254740993ULL);  // 2^53 + 1
  EXPECT_THROW(parse_sim_glove_options({{"seed", "9223372036854775808"}}), InputError);
  EXPECT_THROW(parse_sim_glove_options({{"seed", "-1"}}), InputError);
}

TEST(SimGloveOptions, ParsesAndRejects) {
  const SimGloveOptions o = parse_sim_glove_options({{"seed", "42"},
                                                     {"motion", "calib_flat+random"},
                                                     {"rate_hz", "500"},
                                                     {"noise", "off"},
                                                     {"distortion_uT", "[1, -2, 3.5]"},
                                                     {"dipole_moment_Am2", "0.01"},
                                                     {"gyro_range_dps", "2000"},
                                                     {"mag_gain_Ga", "4.7"},
                                                     {"inclination_deg", "60"}});
  EXPECT_EQ(o.seed, 42u);
  EXPECT_EQ(o.motion, "calib_flat+random");
  EXPECT_EQ(o.rate_Hz, 500.0);
  EXPECT_FALSE(o.noise);
  EXPECT_TRUE(o.imperfections);
  EXPECT_EQ(o.room.offset_W_uT, Vec3(1, -2, 3.5));
  EXPECT_EQ(o.dipole_moment_Am2, 0.01);
  EXPECT_EQ(o.ranges.gyro, GyroRange::k2000dps);
  EXPECT_EQ(o.ranges.mag, MagGain::k4_7Ga);
  EXPECT_EQ(o.room.earth.inclination_deg, 60.0);
  EXPECT_THROW(parse_sim_glove_options({{"sede", "1"}}), InputError);
  EXPECT_THROW(parse_sim_glove_options({{"rate_hz", "fast"}}), InputError);
  EXPECT_THROW(parse_sim_glove_options({{"rate_hz", "-5"}}), InputError);
  EXPECT_THROW(parse_sim_glove_options({{"distortion_uT", "1,2"}}), InputError);
  EXPECT_THROW(parse_sim_glove_options({{"gyro_range_dps", "300"}}), InputError);
  EXPECT_THROW(parse_sim_glove_options({{"noise", "maybe"}}), InputError);
  const hand::HandModel m = model_for(hand::LayoutId::kPaper12);
  SimGloveOptions bad;
  bad.motion = "moonwalk";
  EXPECT_THROW(SimGlove(m, bad), InputError);
  bad.motion = "still";
  bad.devices = "thumb,toe";
  EXPECT_THROW(SimGlove(m, bad), InputError);
}

TEST(SimGloveOptions, DeviceFingers) {
  const hand::HandModel d11 = model_for(hand::LayoutId::kDevices11);
  const hand::HandModel p12 = model_for(hand::LayoutId::kPaper12);
  const hand::HandModel p5 = model_for(hand::LayoutId::kPrototype5);
  EXPECT_EQ(parse_device_fingers("auto", d11.layout), (std::array<bool, 5>{true, true, true, true, true}));
  EXPECT_EQ(parse_device_fingers("auto", p12.layout), (std::array<bool, 5>{}));
  EXPECT_EQ(parse_device_fingers("auto", p5.layout), (std::array<bool, 5>{true, true, false, false, false}));
  EXPECT_EQ(parse_device_fingers("index, ring", p12.layout), (std::array<bool, 5>{false, true, false, true, false}));
  SimGloveOptions o = ideal("still");
  o.devices = "index";
  SimGlove g(p12, o);
  EXPECT_EQ(g.device(Finger::kIndex).segment, hand::segment_index(Finger::kIndex, 2));  // no sensor on it: distal
}

TEST(SimGlove, LengthErrorAndMisplacementAreSeeded) {
  SimGloveOptions o;
  o.length_error = 0.05;
  const hand::HandModel m = model_for(hand::LayoutId::kPaper12);
  SimGlove a(m, o), b(m, o);
  EXPECT_EQ(a.true_model().digits[1].length_m, b.true_model().digits[1].length_m);
  EXPECT_NE(a.true_model().digits[1].length_m, m.digits[1].length_m);
  EXPECT_TRUE(a.true_X_GS(3).isApprox(b.true_X_GS(3)));
  EXPECT_FALSE(a.true_X_GS(3).isApprox(m.layout.sensors[3].X_GS));
}

}  // namespace
}  // namespace hapticd::glove::sim
