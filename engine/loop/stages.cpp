#include "engine/loop/stages.h"

#include <array>
#include <cmath>
#include <variant>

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
  const bool hand_filter = std::holds_alternative<fusion::HandFilter::Coeffs>(m.fusion.sensors[0].filter.coeffs);
  if (hand_filter) check_finger_fields(m.hand, m.dt_s, d.fusion, d.hand);
  if (m.joint_heading_tau_s > 0.0)
    apply_joint_heading(m.hand, m.dt_s, m.joint_heading_tau_s, m.fusion, d.fusion, d.hand.q_WS.data());
  // the hand is built from each sensor's orientation at its newest sample's time, not the filter's
  // (fuse_stage.h orientation_at_sample_time: the IMU's delay and the filter's half-sample lead)
  for (int s = 0; s < m.hand.layout.count; ++s) {
    const auto ss = static_cast<size_t>(s);
    if (m.fusion.sensors[ss].filter.valid())
      d.hand.q_WS[ss] = fusion::orientation_at_sample_time(m.fusion, d.fusion.sensors[ss]);
  }
  if (hand_filter) {  // the finger joints from gyroscopes and gravity (engine/hand/joint_filter.h)
    std::array<Vec3, kMaxSensors> w_S_rad;  // each sensor's rotation over the tick: its gyroscope, bias removed
    for (int s = 0; s < m.hand.layout.count; ++s) {
      const auto ss = static_cast<size_t>(s);
      w_S_rad[ss] = Vec3::Zero();
      for (int f = 0; f < d.fusion.frame_count; ++f) {
        const fusion::SensorInput& in = d.fusion.inputs[static_cast<size_t>(f)][ss];
        if (in.present && in.imu_fresh)
          w_S_rad[ss] +=
              (in.gyr_rad_s - d.fusion.sensors[ss].status.gyr_bias_rad_s) * d.fusion.frame_dt_s[static_cast<size_t>(f)];
      }
    }
    hand::joint_filter_step(m.hand, hand::joint_filter_params(m.hand.layout.id), d.hand.q_WS.data(), w_S_rad.data(),
                            d.hand.mag_free.mag_used_mask, m.dt_s, d.hand.joint_filter);
    d.hand.joint_filter_on = true;
  }
}

void stage_hand(const Model& m, Data& d) {
  for (int i = 0; i < d.command_count; ++i) {
    const Command& c = d.commands[static_cast<size_t>(i)];
    if (c.type != CommandType::kWristPose || c.hand != d.hand_index) continue;
    if (m.tracker.enabled) {
      Pose X_WT = Pose::Identity();
      X_WT.translation() = Vec3(c.p_W[0], c.p_W[1], c.p_W[2]);
      X_WT.linear() = Quat(c.q_W[0], c.q_W[1], c.q_W[2], c.q_W[3]).normalized().toRotationMatrix();
      hand::tracker_sample(m.tracker, d.hand.tracker, d.t_s, X_WT);
    } else {
      d.hand.p_W_wrist = Vec3(c.p_W[0], c.p_W[1], c.p_W[2]);  // without hand.tracker: the position only
    }
  }
  d.hand_valid = false;
  if (!m.hand_tracked || d.glove_frames_total == 0) return;  // nothing fused yet: not tracked
  hand::hand_step(m.hand, m.tracker, d.t_s, d.hand);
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

void check_finger_fields(const hand::HandModel& model, double dt_s, const fusion::FusionData& fusion,
                         hand::HandData& hand) {
  std::array<Vec3, kMaxSensors> mag_S_uT;
  mag_S_uT.fill(Vec3::Zero());
  for (int s = 0; s < model.layout.count; ++s)
    mag_S_uT[static_cast<size_t>(s)] = fusion.sensors[static_cast<size_t>(s)].mag_uT;
  const bool palm_clean = !(fusion.sensors[0].status.flags & fusion::kMagDisturbed);
  hand::mag_free_step(model, hand::MagFreeParams{}, hand.q_WS.data(), mag_S_uT.data(), palm_clean, dt_s, hand.mag_free);
}

// ---- act

namespace {
// The collider of spawn slot `slot` (a spawn command's target), -1 if the scene has no such slot.
int slot_collider(const Model& m, std::size_t slot) {
  return slot < static_cast<std::size_t>(m.render.world.spawn_slots)
             ? static_cast<int>(m.render.colliders.size() + slot)  // = ContactWorld::first_spawn_slot() + slot
             : -1;
}

// The collider of entity `e` (command.h numbering): a scene entity's, or a spawn slot's; -1 if none.
int collider_of(const Model& m, std::uint32_t e) {
  const std::vector<int>& scene = m.render.collider_of_entity;
  return e < scene.size() ? scene[e] : slot_collider(m, e - scene.size());
}

// A command's pose (p_W, q_W); false if it is not finite or its quaternion is zero.
bool command_pose(const Command& c, Pose& X) {
  const Vec3 p(c.p_W[0], c.p_W[1], c.p_W[2]);
  const Quat q(c.q_W[0], c.q_W[1], c.q_W[2], c.q_W[3]);
  if (!all_finite(q) || q.norm() < 1e-9 || !all_finite(p)) return false;
  X = Pose::Identity();
  X.translation() = p;
  X.linear() = q.normalized().toRotationMatrix();
  return true;
}

// What a spawn command asks for, as the contact world takes it; false if its pose or material is unusable
// (engine/publish validated them; the stage does not trust the queue).
bool spawn_desc(const Model& m, const Command& c, contact::SpawnDesc& s) {
  if (c.material >= m.render.model.materials.size() || !command_pose(c, s.X_WC)) return false;
  s.shape = static_cast<contact::ShapeType>(c.shape);
  s.radius_m = c.size_m[0];
  s.half_extents_m = Vec3(c.size_m[0], c.size_m[1], c.size_m[2]);
  s.height_m = c.size_m[1];
  s.motion = c.kinematic ? contact::Motion::kKinematic : contact::Motion::kStatic;
  s.material = static_cast<int>(c.material);
  s.name = c.name;
  s.name.back() = '\0';
  return true;
}

// One client object command applied to the world; false if it could not be (the answer says so).
bool apply_object_command(const Model& m, Data& d, const Command& c) {
  contact::ContactWorld& world = *d.render.world;
  switch (c.type) {
    case CommandType::kObjectPose: {
      Pose X;
      return command_pose(c, X) && world.set_kinematic_pose(collider_of(m, c.target), X);  // bad input: refused
    }
    case CommandType::kSetMaterial:  // validated by engine/publish; an index beyond the table is refused
      return c.material < m.render.model.materials.size() &&
             world.set_material(collider_of(m, c.target), static_cast<int>(c.material));
    case CommandType::kSpawnEntity: {
      if (c.shape == static_cast<std::uint8_t>(contact::ShapeType::kMesh)) return false;  // spawn_mesh_command
      contact::SpawnDesc s;
      return spawn_desc(m, c, s) && world.spawn(slot_collider(m, c.target), s);
    }
    case CommandType::kRemoveEntity:
      return world.remove(collider_of(m, c.target));
    default:
      return true;  // not an object command: another stage's
  }
}

// A mesh spawn takes the command's mesh: into the slot, or (refused) straight back; either way what comes
// back is left for the owner to free off the loop thread.
bool spawn_mesh_command(const Model& m, Data& d, Command& c, contact::PreparedMesh*& returned) {
  contact::PreparedMeshPtr mesh(c.mesh);
  c.mesh = nullptr;
  contact::SpawnDesc s;
  const bool ok = spawn_desc(m, c, s) && d.render.world->spawn_mesh(slot_collider(m, c.target), s, mesh);
  returned = mesh.release();
  return ok;
}
}  // namespace

void stage_object_poses(const Model& m, Data& d) {
  if (d.hand_index != 0) return;  // the world is the hands' one: its commands are the first hand's to apply
  for (int i = 0; i < d.command_count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    Command& c = d.commands[k];
    d.command_returned_mesh[k] = nullptr;
    if (d.render.world == nullptr) {
      d.command_refused[k] = false;
    } else if (c.type == CommandType::kSpawnEntity && c.mesh != nullptr) {
      d.command_refused[k] = !spawn_mesh_command(m, d, c, d.command_returned_mesh[k]);
    } else {
      d.command_refused[k] = !apply_object_command(m, d, c);
    }
  }
}

void stage_fingertip_script(const Model& m, Data& d) {
  if (m.render.scripted) render::apply_script(m.render, d.t_s, d.render);
}

void stage_proxies_and_force_law(const Model& m, Data& d) { render::render_fingers(m.render.model, d.render); }

// With two hands each applies its reactions and the last one steps the shared world (step_act runs a
// stage for every hand before the next stage), so the world moves once per tick under both hands' forces.
void stage_reactions_and_dynamics(const Model& m, Data& d) {
  if (d.hand_index + 1 == d.hand_count) {
    render::apply_reactions_and_step(m.render.model, d.render);
  } else {
    render::apply_reactions(d.render);
  }
}

void stage_safety(const Model& /*m*/, Data& d) {
  SafetyData& s = d.safety;
  s.faults = 0;
  if (d.tracking_lost) s.faults |= device::kFaultTrackingLost;
  if (s.nonfinite_stage_index != 0) s.faults |= device::kFaultNonFinite;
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

// ---- finiteness guards (StageGuard): what each stage writes, checked after it ran. A guard that finds a
// NaN or Inf puts that state back to a safe start, so nothing non-finite outlives the tick it came in
// (README "Faults": what each reset does). Cheap: a few hundred doubles per tick.

namespace {

bool finite(double v) { return std::isfinite(v); }
bool finite(const Pose& X) { return X.matrix().allFinite(); }
bool finite(const device::Wire3& w) { return finite(w[0]) && finite(w[1]) && finite(w[2]); }

// A sensor's filter back to its start (as at setup): the next frames initialise it again.
void reset_sensor_filter(const Model& m, Data& d, int s) {
  fusion::SensorFusionData& sd = d.fusion.sensors[static_cast<size_t>(s)];
  sd.filter = fusion::make_filter_data(m.fusion.sensors[static_cast<size_t>(s)].filter);
  sd.q_WS = Quat::Identity();
  sd.status = fusion::FilterStatus{};
  sd.pending_dt_s = 0.0;
  sd.gyr_rad_s.setZero();
  sd.acc_m_s2.setZero();
  sd.mag_uT.setZero();
  d.hand.q_WS[static_cast<size_t>(s)] = Quat::Identity();
  d.tracking_proven = false;  // tracking lost until a valid frame has been fused again
}

// joint_heading and hand wrote the hand this tick (as they test: a glove, and a frame fused); before,
// its poses are not written (Eigen leaves them uninitialised), so they are not checked.
bool hand_ran(const Model& m, const Data& d) { return m.hand_tracked && d.glove_frames_total != 0; }

// calibrate, remove_device_field: this tick's calibrated samples and each sensor's latest values.
// A non-finite sample is dropped (marked not present: the filter does not see it).
const char* guard_samples(const Model& m, Data& d) {
  const char* what = nullptr;
  for (int f = 0; f < d.fusion.frame_count; ++f) {
    if (!finite(d.fusion.frame_dt_s[static_cast<size_t>(f)])) {
      d.fusion.frame_dt_s[static_cast<size_t>(f)] = m.dt_s;
      what = "fusion.frame_dt_s";
    }
    for (int s = 0; s < m.fusion.sensor_count; ++s) {
      fusion::SensorInput& in = d.fusion.inputs[static_cast<size_t>(f)][static_cast<size_t>(s)];
      if (!in.present || (all_finite(in.gyr_rad_s) && all_finite(in.acc_m_s2) && all_finite(in.mag_uT))) continue;
      in.present = in.imu_fresh = in.mag_fresh = false;
      what = "fusion.inputs (calibrated samples)";
    }
  }
  for (int s = 0; s < m.fusion.sensor_count; ++s) {
    fusion::SensorFusionData& sd = d.fusion.sensors[static_cast<size_t>(s)];
    if (all_finite(sd.gyr_rad_s) && all_finite(sd.acc_m_s2) && all_finite(sd.mag_uT)) continue;
    reset_sensor_filter(m, d, s);
    what = "fusion.sensors[] (calibrated samples)";
  }
  return what;
}

// fuse: each sensor's orientation; a non-finite one resets that sensor's filter.
const char* guard_fuse(const Model& m, Data& d) {
  const char* what = nullptr;
  for (int s = 0; s < m.fusion.sensor_count; ++s) {
    const fusion::SensorFusionData& sd = d.fusion.sensors[static_cast<size_t>(s)];
    if (all_finite(sd.q_WS) && all_finite(sd.status.gyr_bias_rad_s)) continue;
    reset_sensor_filter(m, d, s);
    what = "fusion.sensors[].q_WS";
  }
  return what;
}

// joint_heading: the orientations the hand reads (and the filters it turned).
bool joint_filter_finite(const Model& m, const hand::JointFilterState& jf) {
  for (double q : jf.q.rad)
    if (!finite(q)) return false;
  for (int s = 0; s < m.hand.layout.count; ++s)
    if (!all_finite(jf.q_axis[static_cast<size_t>(s)])) return false;
  return true;
}

const char* guard_joint_heading(const Model& m, Data& d) {
  const char* what = nullptr;
  if (!hand_ran(m, d)) return what;
  for (int s = 0; s < m.hand.layout.count; ++s) {
    if (all_finite(d.hand.q_WS[static_cast<size_t>(s)]) && all_finite(d.fusion.sensors[static_cast<size_t>(s)].q_WS))
      continue;
    reset_sensor_filter(m, d, s);
    what = "hand.q_WS";
  }
  // `filter: hand`: the joint filter took this tick's orientations and rates; a non-finite value in them
  // stays in its joints, so it starts again from gravity
  if (d.hand.joint_filter_on && !joint_filter_finite(m, d.hand.joint_filter)) {
    d.hand.joint_filter = hand::JointFilterState{};
    what = "hand.joint_filter";
  }
  return what;
}

// The tracked fingertips invalid this tick (no force; each proxy waits where it is).
void invalidate_fingertips(Data& d) {
  for (render::FingerInput& in : d.render.in) in.valid = false;
}

// hand: joints, palm and fingertip poses. A non-finite hand is not tracked this tick, its pose not kept
// for the device-field model.
const char* guard_hand(const Model& m, Data& d) {
  bool ok = all_finite(d.hand.p_W_wrist);
  if (hand_ran(m, d)) {
    for (double q : d.hand.q.rad) ok = ok && finite(q);
    ok = ok && finite(d.hand.pose.X_WP);
    for (int f = 0; f < kNumFingers; ++f) {
      ok = ok && all_finite(d.hand.pose.p_W_tip[static_cast<size_t>(f)]) &&
           finite(d.hand.pose.X_W_tip[static_cast<size_t>(f)]);
    }
  }
  const char* what = ok ? nullptr : "hand pose (joints, palm, fingertips)";
  if (!ok) {
    d.hand.p_W_wrist = m.p_W_wrist_anchor;
    d.hand.tracker = hand::TrackerFusionState{};  // its history may hold the bad value: start again
    d.hand_valid = false;
    d.hand_pose_known = false;
    if (!m.render.scripted) invalidate_fingertips(d);
  }
  for (const render::FingerInput& in : d.render.in) {
    if (in.active && in.valid && !(all_finite(in.p_W_tip) && all_finite(in.q_W_tip))) {
      invalidate_fingertips(d);
      what = "render.in[] (fingertip poses)";
      break;
    }
  }
  return what;
}

// fingertip_script: the scripted fingertips.
const char* guard_fingertips(const Model& /*m*/, Data& d) {
  for (const render::FingerInput& in : d.render.in) {
    if (in.active && in.valid && !(all_finite(in.p_W_tip) && all_finite(in.q_W_tip))) {
      invalidate_fingertips(d);
      return "render.in[] (fingertip poses)";
    }
  }
  return nullptr;
}

// object_poses, reactions_and_dynamics: the poses of the bodies that move. The contact world's state
// cannot be put back here: devices stay neutral while a body's pose is not finite.
const char* guard_world(const Model& m, Data& d, contact::Motion motion) {
  if (!d.render.world || !d.render.world->has_moving_bodies()) return nullptr;
  const std::vector<contact::ColliderDesc>& cs = m.render.colliders;
  for (size_t i = 0; i < cs.size(); ++i) {
    if (cs[i].motion == motion && !finite(d.render.world->pose(static_cast<int>(i)))) return "contact world body pose";
  }
  return nullptr;
}
const char* guard_kinematic(const Model& m, Data& d) { return guard_world(m, d, contact::Motion::kKinematic); }
const char* guard_dynamic(const Model& m, Data& d) { return guard_world(m, d, contact::Motion::kDynamic); }

// proxies_and_force_law: proxies, contacts and forces. A non-finite finger starts again: its proxy is
// placed at the fingertip on the next valid tick, its force is zero.
const char* guard_proxies(const Model& /*m*/, Data& d) {
  const char* what = nullptr;
  for (size_t f = 0; f < d.render.out.size(); ++f) {
    const render::FingerOutput& o = d.render.out[f];
    if (all_finite(o.p_W_proxy) && all_finite(d.render.state[f].p_W_proxy) && all_finite(o.f_W) && all_finite(o.f_G) &&
        all_finite(o.n_W) && all_finite(o.p_W_contact) && finite(o.depth_m))
      continue;
    d.render.state[f] = render::FingerState{};
    d.render.out[f] = render::FingerOutput{};
    what = "render.out[] (proxies, forces)";
  }
  return what;
}

// device_forces and safety: the forces the device stage reads.
const char* guard_device_forces(const Model& m, Data& d) {
  const char* what = nullptr;
  for (int k = 0; k < m.device.count; ++k) {
    Vec3& f = d.device.f_F_N[static_cast<size_t>(k)];
    if (all_finite(f)) continue;
    f.setZero();
    what = "device.f_F_N (device input forces)";
  }
  return what;
}

// device: everything behind the servo pulses. A non-finite device state is reset to neutral (as at
// setup, counters kept) and the pulses written this tick are the neutral ones.
const char* guard_device(const Model& m, Data& d) {
  const device::DeviceData& dd = d.device;
  bool ok = true;
  for (int k = 0; k < m.device.count; ++k) {
    const auto i = static_cast<size_t>(k);
    ok = ok && all_finite(dd.f_filtered_N[i]) && finite(dd.f_normal_N[i]) && finite(dd.pose[i].d_m) &&
         finite(dd.pose[i].alpha_rad) && finite(dd.pose[i].beta_rad) && finite(dd.wire_length_m[i]) &&
         finite(dd.servo_angle_rad[i]) && finite(dd.pulse_target_us[i]) && finite(dd.pulse_cmd_us[i]);
  }
  if (ok) return nullptr;
  const device::DeviceData kept = d.device;
  d.device = device::make_device_data(m.device);
  d.device.ticks = kept.ticks;
  d.device.frames = kept.frames;
  d.device.neutral_ticks = kept.neutral_ticks;
  d.device.bad_input_ticks = kept.bad_input_ticks;
  d.device.faults = kept.faults | device::kFaultNonFinite;
  d.device.neutral_reason = kept.neutral_reason | device::kFaultNonFinite;
  d.servo = d.device.servo;
  return "device state (forces, pose, wires, servo angles, pulses)";
}

}  // namespace

Pipeline default_pipeline() {
  return Pipeline{
      {{
          {"calibrate", "engine/fusion", &stage_calibrate, &guard_samples},
          {"remove_device_field", "engine/hand", &stage_remove_device_field, &guard_samples},
          {"fuse", "engine/fusion", &stage_fuse, &guard_fuse},
          {"joint_heading", "engine/hand", &stage_joint_heading, &guard_joint_heading},
          {"hand", "engine/hand", &stage_hand, &guard_hand},
      }},
      {{
          {"object_poses", "engine/contact", &stage_object_poses, &guard_kinematic},
          {"fingertip_script", "engine/render", &stage_fingertip_script, &guard_fingertips},
          {"proxies_and_force_law", "engine/render", &stage_proxies_and_force_law, &guard_proxies, true},
          {"reactions_and_dynamics", "engine/render", &stage_reactions_and_dynamics, &guard_dynamic},
          {"device_forces", "engine/device", &stage_device_forces, &guard_device_forces},
          {"safety", "engine/loop", &stage_safety, &guard_device_forces},
          {"device", "engine/device", &stage_device, &guard_device},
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
