#include "engine/loop/stages.h"

#include <array>

#include "engine/device/device.h"
#include "engine/hand/device_field.h"
#include "engine/hand/heading_constraint.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"
#include "engine/render/compile.h"
#include "engine/render/render.h"

namespace hapticd::loop {

// ---- sense

void stage_calibrate(const Model& m, Data& d) {
  fusion::calibrate_frames(m.fusion, d.fusion, d.glove_frames.data(), d.glove_frame_count);
}

void stage_remove_device_field(const Model& m, Data& d) {
  if (m.device_field.magnet_count == 0 || !d.hand_pose_known) return;
  std::array<Vec3, kMaxSensors> dB_S_uT{};
  hand::device_field_change_S_uT(m.hand, m.device_field, d.hand.pose, nullptr, dB_S_uT.data());
  for (int f = 0; f < d.fusion.frame_count; ++f) {
    for (int s = 0; s < m.hand.layout.count; ++s) {
      fusion::SensorInput& in = d.fusion.inputs[static_cast<size_t>(f)][static_cast<size_t>(s)];
      if (in.present && in.mag_fresh) in.mag_uT -= dB_S_uT[static_cast<size_t>(s)];
    }
  }
  // the latest sample per sensor (what calibration steps read) follows its last fresh input
  for (int s = 0; s < m.hand.layout.count; ++s) {
    for (int f = d.fusion.frame_count - 1; f >= 0; --f) {
      const fusion::SensorInput& in = d.fusion.inputs[static_cast<size_t>(f)][static_cast<size_t>(s)];
      if (!in.present || !in.mag_fresh) continue;
      d.fusion.sensors[static_cast<size_t>(s)].mag_uT = in.mag_uT;
      break;
    }
  }
}

void stage_fuse(const Model& m, Data& d) { fusion::fuse_frames(m.fusion, d.fusion); }

void stage_joint_heading(const Model& m, Data& d) {
  if (!m.hand_tracked || d.glove_frames_total == 0) return;  // nothing fused yet
  for (int s = 0; s < m.hand.layout.count; ++s) {
    d.hand.q_WS[static_cast<size_t>(s)] = d.fusion.sensors[static_cast<size_t>(s)].q_WS;
  }
  if (m.joint_heading_tau_s > 0.0) {
    apply_joint_heading(m.hand, m.dt_s, m.joint_heading_tau_s, m.fusion, d.fusion, d.hand.q_WS.data());
  }
}

void stage_hand(const Model& m, Data& d) {
  for (int i = 0; i < d.command_count; ++i) {
    const Command& c = d.commands[static_cast<size_t>(i)];
    if (c.type == CommandType::kWristPose) d.hand.p_W_wrist = Vec3(c.p_W[0], c.p_W[1], c.p_W[2]);
  }
  d.hand_valid = false;
  if (!m.hand_tracked || d.glove_frames_total == 0) return;  // nothing fused yet: not tracked
  hand::hand_step(m.hand, d.hand);
  d.hand_pose_known = true;
  d.hand_valid = !d.tracking_lost;
  if (m.render.scripted) return;
  for (int f = 0; f < kNumFingers; ++f) {
    render::FingerInput& in = d.render.in[static_cast<size_t>(f)];
    in.valid = d.hand_valid;
    in.p_W_tip = d.hand.pose.p_W_tip[static_cast<size_t>(f)];
    in.q_W_tip = Quat(d.hand.pose.X_W_tip[static_cast<size_t>(f)].rotation());
  }
}

void apply_joint_heading(const hand::HandModel& model, double dt_s, double tau_s, const fusion::FusionModel& fm,
                         fusion::FusionData& fusion, Quat* q_WS) {
  std::array<double, kMaxSensors> step{};
  hand::joint_heading_steps(model, q_WS, dt_s, tau_s, step.data());
  for (int s = 0; s < model.layout.count; ++s) {
    if (step[static_cast<size_t>(s)] == 0.0 || !fusion.sensors[static_cast<size_t>(s)].filter) continue;
    fusion::rotate_heading(fm, fusion, s, step[static_cast<size_t>(s)]);
    q_WS[s] = fusion.sensors[static_cast<size_t>(s)].q_WS;
  }
}

// ---- act

void stage_object_poses(const Model& m, Data& d) {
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
    d.render.world->set_kinematic_pose(collider, X);
  }
}

void stage_fingertip_script(const Model& m, Data& d) {
  if (m.render.scripted) render::apply_script(m.render, d.t_s, d.render);
}

void stage_proxies_and_force_law(const Model& m, Data& d) { render::render_fingers(m.render.model, d.render); }

void stage_reactions_and_dynamics(const Model& m, Data& d) {
  render::apply_reactions_and_step(m.render.model, d.render);
}

void stage_safety(const Model& /*m*/, Data& d) {
  SafetyData& s = d.safety;
  s.faults = 0;
  if (d.tracking_lost) s.faults |= device::kFaultTrackingLost;
  if (s.driver_fault) s.faults |= device::kFaultDriver;
  if (s.watchdog_hold) s.faults |= device::kFaultDeadlineMiss;
  if (s.latched) s.faults |= s.latched_faults != 0 ? s.latched_faults : device::kFaultShutdown;
  s.hold_neutral = s.faults != 0;
}

// render's f_G is in the carrying segment's frame; the device wants its own frame F. The watchdog's
// recovery ramp scales it (1 outside a recovery).
void stage_device_forces(const Model& m, Data& d) {
  for (int k = 0; k < m.device.count; ++k) {
    const auto f = static_cast<size_t>(m.device.params[static_cast<size_t>(k)].finger);
    d.device.f_F_N[static_cast<size_t>(k)] = d.safety.force_scale * device::f_F_from_f_G(d.render.out[f].f_G);
  }
}

void stage_device(const Model& m, Data& d) {
  device::DeviceData& dd = d.device;
  dd.faults = d.safety.faults;
  device::device_step(m.device, dd);
  d.servo = dd.servo;
  d.servo_valid = m.device.count > 0;
}

Pipeline default_pipeline() {
  return Pipeline{
      {{
          {"calibrate", "engine/fusion", &stage_calibrate},
          {"remove_device_field", "engine/hand", &stage_remove_device_field},
          {"fuse", "engine/fusion", &stage_fuse},
          {"joint_heading", "engine/hand", &stage_joint_heading},
          {"hand", "engine/hand", &stage_hand},
      }},
      {{
          {"object_poses", "engine/contact", &stage_object_poses},
          {"fingertip_script", "engine/render", &stage_fingertip_script},
          {"proxies_and_force_law", "engine/render", &stage_proxies_and_force_law},
          {"reactions_and_dynamics", "engine/render", &stage_reactions_and_dynamics},
          {"device_forces", "engine/device", &stage_device_forces},
          {"safety", "engine/loop", &stage_safety},
          {"device", "engine/device", &stage_device},
      }},
  };
}

Stage* find_stage(Pipeline& p, std::string_view name) {
  for (Stage& s : p.sense) {
    if (s.name == name) return &s;
  }
  for (Stage& s : p.act) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

}  // namespace hapticd::loop
