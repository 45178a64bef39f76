#include "engine/loop/stages.h"

#include <array>

#include "engine/device/device.h"
#include "engine/hand/heading_constraint.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"
#include "engine/render/compile.h"
#include "engine/render/render.h"

namespace hapticd::loop {

// Pass-throughs until their owners wire them in: they write nothing (no fake outputs).
void stage_calibrate(const Model& m, Data& d) { fusion::calibrate_frames(m.fusion, d.fusion, d.glove_frames.data(), d.glove_frame_count); }
void stage_fuse(const Model& m, Data& d) { fusion::fuse_frames(m.fusion, d.fusion); }
// hand: the wrist pose from a client (VR tracker) moves the palm; joints from the fused sensor
// orientations; forward kinematics; the fingertips become the contact stage's inputs (unless scripted)
void stage_hand(const Model& m, Data& d) {
  for (int i = 0; i < d.command_count; ++i) {
    const Command& c = d.commands[static_cast<size_t>(i)];
    if (c.type == CommandType::kWristPose) d.hand.p_W_wrist = Vec3(c.p_W[0], c.p_W[1], c.p_W[2]);
  }
  d.hand_valid = false;
  if (!m.hand_tracked || d.glove_frames_total == 0) return;  // nothing fused yet: not tracked
  for (int s = 0; s < m.hand.layout.count; ++s) d.hand.q_WS[static_cast<size_t>(s)] = d.fusion.sensors[static_cast<size_t>(s)].q_WS;
  // the joints correct the finger filters' heading (devices' motors)
  if (m.joint_heading_tau_s > 0.0) apply_joint_heading(m.hand, m.dt_s, m.joint_heading_tau_s, d.fusion, d.hand.q_WS.data());
  hand::hand_step(m.hand, d.hand);
  d.hand_valid = !d.tracking_lost;
  if (m.render.scripted) return;
  for (int f = 0; f < kNumFingers; ++f) {
    render::FingerInput& in = d.render.in[static_cast<size_t>(f)];
    in.valid = d.hand_valid;
    in.p_W_tip = d.hand.pose.p_W_tip[static_cast<size_t>(f)];
    in.q_W_tip = Quat(d.hand.pose.X_W_tip[static_cast<size_t>(f)].rotation());
  }
}
void apply_joint_heading(const hand::HandModel& model, double dt_s, double tau_s, fusion::FusionData& fusion, Quat* q_WS) {
  std::array<double, kMaxSensors> step{};
  hand::joint_heading_steps(model, q_WS, dt_s, tau_s, step.data());
  for (int s = 0; s < model.layout.count; ++s) {
    fusion::SensorFusionData& f = fusion.sensors[static_cast<size_t>(s)];
    if (!f.filter || step[static_cast<size_t>(s)] == 0.0) continue;
    fusion::rotate_filter_heading(f.filter, step[static_cast<size_t>(s)]);
    f.q_WS = q_WS[s] = f.filter.guard.q_WS;
  }
}
// contact: client object poses, fingertip inputs (script or hand), proxies, contacts and forces
void stage_contact(const Model& m, Data& d) {
  render::RenderData& r = d.render;
  for (int i = 0; i < d.command_count; ++i) {
    const Command& c = d.commands[static_cast<size_t>(i)];
    if (c.type != CommandType::kObjectPose || c.target >= m.render.collider_of_entity.size()) continue;
    const int collider = m.render.collider_of_entity[c.target];
    if (collider < 0) continue;
    Pose X = Pose::Identity();
    X.translation() = Vec3(c.p_W[0], c.p_W[1], c.p_W[2]);
    Quat q(c.q_W[0], c.q_W[1], c.q_W[2], c.q_W[3]);
    if (!all_finite(q) || q.norm() < 1e-9 || !all_finite(Vec3(X.translation()))) continue;  // bad input: ignored
    X.linear() = q.normalized().toRotationMatrix();
    r.world->set_kinematic_pose(collider, X);
  }
  if (m.render.scripted) render::apply_script(m.render, d.t_s, r);
  render::render_fingers(m.render.model, r);
}
// force: reactions on dynamic bodies and the dynamics step (the force law ran with the proxies)
// force: reactions on dynamic bodies, the dynamics step, and each device's input force (the force law
// ran with the proxies); render's f_G is in the carrying segment's frame, the device wants its frame F
void stage_force(const Model& m, Data& d) {
  render::apply_reactions_and_step(m.render.model, d.render);
  for (int k = 0; k < m.device.count; ++k) {
    const auto f = static_cast<size_t>(m.device.params[static_cast<size_t>(k)].finger);
    d.device.f_F_N[static_cast<size_t>(k)] = device::f_F_from_f_G(d.render.out[f].f_G);
  }
}
// Force → servo pulses for every fingertip device (engine/device). The loop's safety state becomes
// the stage's fault bits, so the command is already neutral in the tick a fault appears.
void stage_device(const Model& m, Data& d) {
  device::DeviceData& dd = d.device;
  dd.faults = 0;
  if (d.tracking_lost) dd.faults |= device::kFaultTrackingLost;
  if (d.device_fault) dd.faults |= device::kFaultDriver;
  if (d.devices_neutral) dd.faults |= d.neutral_faults != 0 ? d.neutral_faults : device::kFaultShutdown;
  device::device_step(m.device, dd);
  d.servo = dd.servo;
  d.servo_valid = m.device.count > 0;
}

Pipeline default_pipeline() {
  return Pipeline{{{
      {"calibrate", "engine/fusion", &stage_calibrate, true},
      {"fuse", "engine/fusion", &stage_fuse, true},
      {"hand", "engine/hand", &stage_hand, true},
      {"contact", "engine/contact", &stage_contact, true},
      {"force", "engine/render", &stage_force, true},
      {"device", "engine/device", &stage_device, true},
  }}};
}

}  // namespace hapticd::loop
