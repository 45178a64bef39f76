// VR tracker fusion (engine/hand/tracker_fusion.h): a tracker's delayed 90 Hz poses remove the palm
// sensor's heading error without adding the latency's lag (the error is taken at the tracker's own
// instant), follow a heading drift, place the palm at its present position by extrapolation, hold when
// the tracker goes quiet, and step without allocating.
#include "engine/hand/tracker_fusion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/hand/joints.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::hand {
namespace {

constexpr double kDt = 1e-3;  // tick, s
constexpr double kTrackerDt = 1.0 / 90.0;

Quat about(const Vec3& axis, double a) { return Quat(Eigen::AngleAxisd(a, axis.normalized())); }

// The palm's true pose: turning about a tilted axis at 1 rad/s, moving at 0.2 m/s along x.
Quat true_q_WP(double t) { return about(Vec3(0.2, 0.3, 1.0), 1.0 * t) * about(Vec3::UnitX(), 0.3); }
Vec3 true_p_W(double t) { return Vec3(0.2 * t, 0.0, 0.9); }

// A tracker mounted off the palm: X_TP, so that X_WT = X_WP · X_TP⁻¹.
Pose mount() {
  Pose X_TP = Pose::Identity();
  X_TP.linear() = about(Vec3(1, -1, 0.5), 0.7).toRotationMatrix();
  X_TP.translation() = Vec3(0.01, -0.03, -0.02);
  return X_TP;
}

Pose true_X_WT(double t, const Pose& X_TP) {
  Pose X_WP = Pose::Identity();
  X_WP.linear() = true_q_WP(t).toRotationMatrix();
  X_WP.translation() = true_p_W(t);
  return X_WP * X_TP.inverse();
}

double angle_deg(const Quat& a, const Quat& b) {
  return rad_to_deg(2.0 * std::acos(std::min(1.0, std::abs(a.dot(b)))));
}

struct RunErrors {
  double max_orientation_error_deg = 0;  // over the last half of the run
  double max_position_error_mm = 0;
};

// Runs `seconds` of ticks. The palm sensor's heading is off by heading_error(t); the tracker's poses are
// measured `actual_latency_s` before they arrive, every 1/90 s. The fusion is told `m.latency_s`.
template <class HeadingError>
RunErrors run(const TrackerFusionModel& m, TrackerFusionState& s, double seconds, double actual_latency_s,
              HeadingError heading_error) {
  RunErrors r;
  double next_sample_t = actual_latency_s;  // the first pose arrives after the latency
  const int ticks = static_cast<int>(std::lround(seconds / kDt));
  for (int k = 0; k < ticks; ++k) {
    const double t = k * kDt;
    if (t + 1e-12 >= next_sample_t) {
      tracker_sample(m, s, t, true_X_WT(t - actual_latency_s, m.X_TP));
      next_sample_t += kTrackerDt;
    }
    const Quat q_imu = about(Vec3::UnitZ(), heading_error(t)) * true_q_WP(t);
    tracker_push_palm(s, t, q_imu);
    if (k < ticks / 2) continue;
    r.max_orientation_error_deg =
        std::max(r.max_orientation_error_deg, angle_deg(tracker_fused_q_WP(s, q_imu), true_q_WP(t)));
    r.max_position_error_mm =
        std::max(r.max_position_error_mm, 1e3 * (tracker_palm_position(m, s, t) - true_p_W(t)).norm());
  }
  return r;
}

TrackerFusionModel model() {
  TrackerFusionModel m;
  m.enabled = true;
  m.X_TP = mount();
  m.latency_s = 0.020;
  return m;
}

TEST(TrackerFusion, RemovesTheHeadingErrorWithoutTheLatencysLag) {
  const TrackerFusionModel m = model();
  TrackerFusionState s;
  const RunErrors r = run(m, s, 2.0, 0.020, [](double) { return deg_to_rad(5.0); });
  EXPECT_LT(r.max_orientation_error_deg, 0.01);  // the palm turns at 57 °/s: 20 ms of lag would be 1.1°
  EXPECT_NEAR(angle_deg(s.q_correction, Quat::Identity()), 5.0, 0.01);
  EXPECT_GT(s.samples, 170);

  // told no latency, the same poses are compared with the wrong instant: the lag shows
  TrackerFusionModel wrong = m;
  wrong.latency_s = 0.0;
  TrackerFusionState s2;
  const RunErrors r2 = run(wrong, s2, 2.0, 0.020, [](double) { return deg_to_rad(5.0); });
  EXPECT_GT(r2.max_orientation_error_deg, 0.5);
}

TEST(TrackerFusion, FollowsAHeadingDrift) {
  const TrackerFusionModel m = model();  // tau 0.25 s
  TrackerFusionState s;
  const double drift_rad_s = deg_to_rad(1.0);
  const RunErrors r = run(m, s, 4.0, 0.020, [&](double t) { return drift_rad_s * t; });
  // a first-order follower lags a ramp by rate × tau (0.25°); without the tracker it would be 4°
  EXPECT_LT(r.max_orientation_error_deg, 0.35);
  EXPECT_GT(r.max_orientation_error_deg, 0.1);
}

TEST(TrackerFusion, PlacesThePalmWhereItIsNowNotWhereTheTrackerSawIt) {
  const TrackerFusionModel m = model();
  TrackerFusionState s;
  const RunErrors r = run(m, s, 2.0, 0.020, [](double) { return 0.0; });
  // at 0.2 m/s, the tracker's pose alone is 4–6 mm behind (20 ms latency + up to 11 ms since the sample)
  EXPECT_LT(r.max_position_error_mm, 0.3);
}

TEST(TrackerFusion, HoldsWhenTheTrackerGoesQuiet) {
  const TrackerFusionModel m = model();
  TrackerFusionState s;
  (void)run(m, s, 1.0, 0.020, [](double) { return deg_to_rad(5.0); });
  ASSERT_TRUE(tracker_fresh(m, s, 1.0));
  const Quat c = s.q_correction;
  const Vec3 p_last = s.p_W_palm_m;
  EXPECT_FALSE(tracker_fresh(m, s, 1.0 + m.timeout_s + m.latency_s + 0.01));
  // stale: the position is held (not extrapolated on and on), the correction kept
  EXPECT_EQ(tracker_palm_position(m, s, 5.0), p_last);
  const Quat q_imu = true_q_WP(5.0);
  EXPECT_LT(angle_deg(tracker_fused_q_WP(s, q_imu), c * q_imu), 1e-9);
  // an old or repeated pose is ignored
  const int n = s.samples;
  tracker_sample(m, s, 0.5, true_X_WT(0.3, m.X_TP));
  EXPECT_EQ(s.samples, n);
}

TEST(TrackerFusion, IgnoresNonFiniteInput) {
  const TrackerFusionModel m = model();
  TrackerFusionState s;
  tracker_push_palm(s, 0.0, Quat::Identity());
  tracker_push_palm(s, 0.001, Quat(NAN, 0, 0, 0));
  EXPECT_EQ(s.size, 1);
  Pose bad = Pose::Identity();
  bad.translation() = Vec3(NAN, 0, 0);
  tracker_sample(m, s, 0.05, bad);
  EXPECT_EQ(s.samples, 0);
}

TEST(TrackerFusion, TheHistoryInterpolatesAndWraps) {
  TrackerFusionState s;
  EXPECT_EQ(tracker_palm_at(s, 0.0).w(), 1.0);  // empty: identity
  for (int k = 0; k < 2 * TrackerFusionState::kHistory; ++k)
    tracker_push_palm(s, k * kDt, about(Vec3::UnitZ(), k * kDt));
  EXPECT_EQ(s.size, TrackerFusionState::kHistory);
  const double newest = (2 * TrackerFusionState::kHistory - 1) * kDt;
  EXPECT_NEAR(angle_deg(tracker_palm_at(s, newest - 0.1005), about(Vec3::UnitZ(), newest - 0.1005)), 0.0,
              1e-5);  // acos near 1: ~1e-6° of rounding
  // outside the history: the nearest end
  EXPECT_NEAR(angle_deg(tracker_palm_at(s, newest + 1.0), about(Vec3::UnitZ(), newest)), 0.0,
              1e-5);  // acos near 1: ~1e-6° of rounding
  const double oldest = newest - (TrackerFusionState::kHistory - 1) * kDt;
  EXPECT_NEAR(angle_deg(tracker_palm_at(s, 0.0), about(Vec3::UnitZ(), oldest)), 0.0,
              1e-5);  // acos near 1: ~1e-6° of rounding
}

TEST(TrackerFusion, TheHandStepFusesTheTrackerAndAllocatesNothing) {
  HandParams p;
  const HandModel hm = make_hand_model(p);
  const TrackerFusionModel m = model();
  HandData d;
  JointAngles q{};
  Quat q_WS[kMaxSensors];
  const Quat heading_error = about(Vec3::UnitZ(), deg_to_rad(4.0));
  const test::AllocCounter counter;
  for (int k = 0; k < 500; ++k) {
    const double t = k * kDt;
    if (k % 11 == 0 && t >= 0.02) {
      Pose X_WT = true_X_WT(t - m.latency_s, m.X_TP);
      tracker_sample(m, d.tracker, t, X_WT);
    }
    ideal_sensor_orientations(hm, q, heading_error * true_q_WP(t), q_WS);
    std::copy(q_WS, q_WS + hm.layout.count, d.q_WS.begin());
    hand_step(hm, m, t, d);
  }
  EXPECT_EQ(counter.allocations(), 0u);
  const double t = 499 * kDt;
  EXPECT_LT(angle_deg(d.q_WP, true_q_WP(t)), 0.01);
  EXPECT_NEAR(angle_deg(d.q_WP_imu, true_q_WP(t)), 4.0, 0.01);
  EXPECT_LT((d.pose.X_WP.translation() - true_p_W(t)).norm(), 1e-3);
  EXPECT_TRUE(d.tracker.fresh);
}

}  // namespace
}  // namespace hapticd::hand
