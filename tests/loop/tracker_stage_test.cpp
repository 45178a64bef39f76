// The hand stage with `hand.tracker`: wrist pose commands are the tracker's pose, fused with the palm
// sensor (engine/hand/tracker_fusion.h) so the palm's pose in W is the true one although the palm
// sensor's heading is off; without the section a wrist pose sets the position only, as before. The
// scene keys are checked and recorded as columns.
#include <gtest/gtest.h>

#include <string>

#include "engine/core/error.h"
#include "engine/hand/joints.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"
#include "engine/loop/stages.h"
#include "engine/scene/scene.h"

namespace hapticd::loop {
namespace {

Model compile_text(const std::string& yaml) { return compile(scene::parse_scene(yaml, "scene.yaml", ".", {false})); }

const char* kTracked =
    "format: hapticd-scene/1\n"
    "hand:\n"
    "  wrist: {position: [0, 0, 0.8]}\n"
    "  tracker: {offset: {position: [-0.02, 0, -0.03], rpy_deg: [0, 17, 0]}, latency_s: 0.03, tau_s: 0.1}\n";

Quat true_q_WP(double t) { return Quat(Eigen::AngleAxisd(0.8 * t, Vec3(0.1, 0.2, 1.0).normalized())); }
Vec3 true_p_W(double t) { return Vec3(0.1 * t, 0.05, 0.9); }

// Ticks of the hand stage at 1 kHz: the palm sensor 6° off in heading, a tracker pose every 11 ticks
// measured 30 ms before it arrives. Returns the palm pose at the last tick.
Pose run_ticks(const Model& m, Data& d, int ticks) {
  const Quat heading_error(Eigen::AngleAxisd(deg_to_rad(6.0), Vec3::UnitZ()));
  hand::JointAngles q{};
  d.glove_frames_total = 1;
  for (int k = 0; k < ticks; ++k) {
    d.tick = static_cast<uint64_t>(k);
    d.t_s = k * m.dt_s;
    d.command_count = 0;
    if (k % 11 == 0 && d.t_s >= 0.03) {
      const double t_m = d.t_s - 0.03;
      Pose X_WP = Pose::Identity();
      X_WP.linear() = true_q_WP(t_m).toRotationMatrix();
      X_WP.translation() = true_p_W(t_m);
      const Pose X_WT = X_WP * m.tracker.X_TP.inverse();
      const Quat q_WT(X_WT.linear());
      Command& c = d.commands[0];
      c = Command{};
      c.type = CommandType::kWristPose;
      c.p_W = {X_WT.translation().x(), X_WT.translation().y(), X_WT.translation().z()};
      c.q_W = {q_WT.w(), q_WT.x(), q_WT.y(), q_WT.z()};
      d.command_count = 1;
    }
    hand::ideal_sensor_orientations(m.hand, q, heading_error * true_q_WP(d.t_s), d.hand.q_WS.data());
    stage_hand(m, d);
  }
  return d.hand.pose.X_WP;
}

double angle_deg(const Quat& a, const Quat& b) {
  return rad_to_deg(2.0 * std::acos(std::min(1.0, std::abs(a.dot(b)))));
}

TEST(TrackerStage, TheTrackersPoseCorrectsThePalmInTheWorld) {
  const Model m = compile_text(kTracked);
  ASSERT_TRUE(m.tracker.enabled);
  EXPECT_DOUBLE_EQ(m.tracker.latency_s, 0.03);
  EXPECT_NEAR(m.tracker.X_TP.translation().z(), -0.03, 1e-12);
  Data d = make_data(m);
  const Pose X_WP = run_ticks(m, d, 1500);
  const double t = 1499 * m.dt_s;
  EXPECT_LT(angle_deg(Quat(X_WP.linear()), true_q_WP(t)), 0.01);
  EXPECT_LT((X_WP.translation() - true_p_W(t)).norm(), 2e-4);  // 0.1 m/s, 30–41 ms late: extrapolated
  EXPECT_NEAR(angle_deg(d.hand.q_WP_imu, true_q_WP(t)), 6.0, 0.01);
  // recorded
  bool fresh = false, correction = false;
  for (const Column& c : m.columns) {
    if (c.name == "tracker_fresh") fresh = c.get(d, c.arg) == 1.0;
    if (c.name == "tracker_correction_deg") correction = std::abs(c.get(d, c.arg) - 6.0) < 0.01;
  }
  EXPECT_TRUE(fresh);
  EXPECT_TRUE(correction);
}

TEST(TrackerStage, WithoutTheSectionAWristPoseSetsThePositionOnly) {
  const Model m = compile_text("format: hapticd-scene/1\nhand: {wrist: {position: [0, 0, 0.8]}}\n");
  ASSERT_FALSE(m.tracker.enabled);
  Data d = make_data(m);
  const Pose X_WP = run_ticks(m, d, 300);
  const double t = 299 * m.dt_s;
  // the palm sensor's orientation, 6° off; the position of the last command (the tracker's origin)
  EXPECT_NEAR(angle_deg(Quat(X_WP.linear()), true_q_WP(t)), 6.0, 0.01);
  const std::array<double, 3>& p = d.commands[0].p_W;  // the last wrist pose sent
  EXPECT_LT((X_WP.translation() - Vec3(p[0], p[1], p[2])).norm(), 1e-12);
  EXPECT_GT((X_WP.translation() - true_p_W(t)).norm(), 2e-3);  // as late as the pose: not extrapolated
  for (const Column& c : m.columns) EXPECT_NE(c.name, "tracker_fresh");
}

TEST(TrackerStage, BadKeysAreNamed) {
  try {
    (void)compile_text("format: hapticd-scene/1\nhand: {tracker: {latency_s: 2}}\n");
    FAIL() << "accepted a 2 s latency";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("latency_s"), std::string::npos) << e.what();
  }
  try {
    (void)compile_text("format: hapticd-scene/1\nhand: {tracker: {latency: 0.02}}\n");
    FAIL() << "accepted an unknown key";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("latency"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hapticd::loop
