#include "engine/hand/joints.h"

#include <algorithm>

namespace hapticd::hand {
void decompose_flexion_abduction(const Quat& q_BG, double& flex, double& abd, double& twist) {
  const Mat3 R = q_BG.toRotationMatrix();
  abd = std::asin(std::clamp(R(1, 0), -1.0, 1.0));
  flex = std::atan2(-R(2, 0), R(0, 0));
  twist = std::atan2(-R(1, 2), R(1, 1));
}

double hinge_angle(const Quat& q_rel, double& off_axis) {
  // q and −q are the same rotation: take the hemisphere with w ≥ 0 so the angle lies in (−π, π].
  const double s = q_rel.w() < 0.0 ? -1.0 : 1.0;
  const double w = s * q_rel.w(), y = s * q_rel.y();
  const double theta = 2.0 * std::atan2(y, w);
  // off-axis residual: q ⊗ Ry(θ)*; its vector part is (x, z) combinations
  const double n = std::hypot(w, y);
  const double residual_w = n > 0.0 ? std::min(1.0, n) : 0.0;
  off_axis = 2.0 * std::acos(residual_w);
  return theta;  // w ≥ 0: already in [−π, π]
}

void estimate_joints(const HandModel& model, const Quat* q_WS, JointAngles& q, Quat& q_WP, JointDiagnostics& diag) {
  measure_joints(model, q_WS, q, q_WP, diag);
  finish_joints(model, q, diag);
}

void measure_joints(const HandModel& model, const Quat* q_WS, JointAngles& q, Quat& q_WP, JointDiagnostics& diag) {
  const SensorLayout& L = model.layout;
  const bool left = model.side == HandSide::kLeft;
  q_WP = (q_WS[0] * sensor_mount(model.layout, 0).conjugate()).normalized();
  diag = {};
  std::array<Quat, kSegmentsPerDigit> q_WG{};
  for (int f = 0; f < kNumFingers; ++f) {
    const auto F = static_cast<Finger>(f);
    std::array<bool, kSegmentsPerDigit> has{};
    for (int k = 0; k < kSegmentsPerDigit; ++k) {
      const int s = L.sensor_of_segment[static_cast<size_t>(segment_index(F, k))];
      has[static_cast<size_t>(k)] = s >= 0;
      if (s >= 0) q_WG[static_cast<size_t>(k)] = q_WS[s] * sensor_mount(model.layout, s).conjugate();
    }
    if (!has[0]) continue;
    const DigitGeometry& d = model.digits[static_cast<size_t>(f)];
    Quat q_BG = d.q_PB.conjugate() * q_WP.conjugate() * q_WG[0];
    if (left) q_BG = mirror_xz(q_BG);
    double flex = 0, abd = 0, twist = 0;
    decompose_flexion_abduction(q_BG.normalized(), flex, abd, twist);
    q(F, Dof::kBaseFlexion) = flex;
    q(F, Dof::kBaseAbduction) = abd;
    diag.twist_rad[static_cast<size_t>(joint_index(F, Dof::kBaseFlexion))] = twist;
    diag.twist_rad[static_cast<size_t>(joint_index(F, Dof::kBaseAbduction))] = twist;
    for (int k = 1; k < kSegmentsPerDigit; ++k) {
      if (!has[static_cast<size_t>(k)] || !has[static_cast<size_t>(k - 1)]) break;
      // mirroring leaves a rotation about y unchanged, so no side handling here
      const Quat q_rel = (q_WG[static_cast<size_t>(k - 1)].conjugate() * q_WG[static_cast<size_t>(k)]).normalized();
      double off = 0.0;
      const Dof dof = k == 1 ? Dof::kMiddleFlexion : Dof::kDistalFlexion;
      q(F, dof) = hinge_angle(q_rel, off);
      diag.twist_rad[static_cast<size_t>(joint_index(F, dof))] = off;
    }
  }
}

void finish_joints(const HandModel& model, JointAngles& q, JointDiagnostics& diag) {
  // limit the measured joints, derive the coupled ones from the limited values, limit those too
  uint32_t measured = 0, coupled = 0;
  apply_limits(model, q, &measured);
  apply_couplings(model, q);
  apply_limits(model, q, &coupled);
  diag.clamped_mask = measured | coupled;
  for (double t : diag.twist_rad) diag.max_twist_rad = std::max(diag.max_twist_rad, std::abs(t));
}

void hand_step(const HandModel& model, HandData& data) {
  const TrackerFusionModel no_tracker;
  hand_step(model, no_tracker, 0.0, data);
}

void hand_step(const HandModel& model, const TrackerFusionModel& tracker, double t_s, HandData& data) {
  if (data.joint_filter_on) {
    const JointFilterState& jf = data.joint_filter;
    data.q = jf.q_orientation;
    for (int j = 0; j < kNumJoints; ++j)
      if (jf.sensed_joint_mask >> j & 1u) data.q.rad[static_cast<size_t>(j)] = jf.q.rad[static_cast<size_t>(j)];
    data.q_WP = jf.q_WP_orientation;
    data.diag = jf.diag_orientation;
    finish_joints(model, data.q, data.diag);
  } else {
    estimate_joints(model, data.q_WS.data(), data.q, data.q_WP, data.diag);
  }
  data.q_WP_imu = data.q_WP;
  if (tracker.enabled) {
    tracker_push_palm(data.tracker, t_s, data.q_WP_imu);
    data.tracker.fresh = tracker_fresh(tracker, data.tracker, t_s);
    data.q_WP = tracker_fused_q_WP(data.tracker, data.q_WP_imu);
    if (data.tracker.samples > 0) data.p_W_wrist = tracker_palm_position(tracker, data.tracker, t_s);
  }
  Pose X_WP = Pose::Identity();
  X_WP.linear() = data.q_WP.toRotationMatrix();
  X_WP.translation() = data.p_W_wrist;
  forward_kinematics(model, data.q, X_WP, data.pose);
}

void hand_step(const HandModel& model, HandData& data, const Quat* q_WS) {
  std::copy(q_WS, q_WS + model.layout.count, data.q_WS.begin());
  hand_step(model, data);
}

void ideal_sensor_orientations(const HandModel& model, const JointAngles& q, const Quat& q_WP, Quat* q_WS) {
  HandPose pose;
  forward_kinematics(model, q, pose);
  for (int i = 0; i < model.layout.count; ++i) {
    const int seg = model.layout.sensors[static_cast<size_t>(i)].segment;
    q_WS[i] = (q_WP * Quat(pose.X_PG[static_cast<size_t>(seg)].linear()) * sensor_mount(model.layout, i)).normalized();
  }
}

}  // namespace hapticd::hand
