#include "engine/loop/columns.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <variant>

#include "engine/device/kinematics.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"
#include "engine/loop/step.h"
#include "engine/render/render.h"

namespace hapticd::loop {

namespace {

// ---- loop
double col_tick(const Data& d, int) { return static_cast<double>(d.tick); }
double col_t(const Data& d, int) { return d.t_s; }
double col_commands(const Data& d, int) { return d.command_count; }
double col_glove_frames(const Data& d, int) { return d.glove_frame_count; }
// what the servos did this tick: the runner sends neutral while hold_neutral, else the device stage's
// command (itself neutral on a bad force), else nothing (they keep what was sent last)
double col_neutral(const Data& d, int) {
  const SafetyData& s = d.safety;
  return s.hold_neutral || (d.servo_valid ? d.servo.neutral : s.at_neutral) ? 1.0 : 0.0;
}
double col_latched(const Data& d, int) { return d.safety.latched ? 1.0 : 0.0; }
double col_faults(const Data& d, int) { return d.safety.faults; }
double col_nonfinite(const Data& d, int) { return d.safety.nonfinite_stage_index; }
// ---- device (arg = device index, or device·3 + servo)
double col_dev_f(const Data& d, int a) { return d.device.f_F_N[static_cast<size_t>(a / 3)][a % 3]; }
double col_dev_fn(const Data& d, int a) { return d.device.f_normal_N[static_cast<size_t>(a)]; }
double col_dev_d(const Data& d, int a) { return d.device.pose[static_cast<size_t>(a)].d_m; }
double col_dev_alpha(const Data& d, int a) { return d.device.pose[static_cast<size_t>(a)].alpha_rad; }
double col_dev_beta(const Data& d, int a) { return d.device.pose[static_cast<size_t>(a)].beta_rad; }
double col_dev_len(const Data& d, int a) {
  return d.device.wire_length_m[static_cast<size_t>(a / 3)][static_cast<size_t>(a % 3)];
}
double col_dev_angle(const Data& d, int a) {
  return d.device.servo_angle_rad[static_cast<size_t>(a / 3)][static_cast<size_t>(a % 3)];
}
double col_dev_target(const Data& d, int a) {
  return d.device.pulse_target_us[static_cast<size_t>(a / 3)][static_cast<size_t>(a % 3)];
}
double col_dev_pulse(const Data& d, int a) {
  return d.servo.pulse_us[static_cast<size_t>(a / 3)][static_cast<size_t>(a % 3)];
}
double col_dev_flags(const Data& d, int a) { return d.device.flags[static_cast<size_t>(a)]; }
double col_dev_neutral(const Data& d, int) { return d.servo.neutral ? 1.0 : 0.0; }
// ---- timing (wall clock)
double col_duration(const Data& d, int) { return d.timing.duration_us; }
double col_lateness(const Data& d, int) { return d.timing.lateness_us; }
double col_miss(const Data& d, int) { return d.timing.deadline_miss ? 1.0 : 0.0; }
double col_stage_us(const Data& d, int i) { return d.timing.stages.stage_us[static_cast<size_t>(i)]; }
double col_read_glove_us(const Data& d, int) { return d.timing.stages.read_glove_us; }
double col_write_devices_us(const Data& d, int) { return d.timing.stages.write_devices_us; }
double col_snapshot_us(const Data& d, int) { return d.timing.stages.snapshot_us; }

// ---- fuse: q_WS per sensor (arg = 4·sensor + component w, x, y, z), status flags, gyro bias
double col_q(const Data& d, int arg) {
  const auto& q = d.fusion.sensors[static_cast<std::size_t>(arg / 4)].q_WS;
  switch (arg % 4) {
    case 0:
      return q.w();
    case 1:
      return q.x();
    case 2:
      return q.y();
    default:
      return q.z();
  }
}
double col_joint(const Data& d, int j) { return d.hand.q.rad[static_cast<std::size_t>(j)]; }
double col_hand_valid(const Data& d, int) { return d.hand_valid ? 1.0 : 0.0; }
double col_palm(const Data& d, int k) { return d.hand.pose.X_WP.translation()(k); }
double col_tracker_fresh(const Data& d, int) { return d.hand.tracker.fresh ? 1.0 : 0.0; }
double col_tracker_correction(const Data& d, int) {
  return rad_to_deg(2.0 * std::acos(std::min(1.0, std::abs(d.hand.tracker.q_correction.w()))));
}
double col_q_WP(const Data& d, int k) {
  const Quat& q = d.hand.q_WP;
  return k == 0 ? q.w() : q.vec()(k - 1);
}
// fingertip in the palm frame (forward kinematics of the estimated joints), arg = finger · 3 + axis
double col_tip_P(const Data& d, int a) { return d.hand.pose.X_P_tip[static_cast<size_t>(a / 3)].translation()(a % 3); }
double col_mag_clean(const Data& d, int) { return d.hand.mag_free.mag_used_mask; }
double col_joint_singular(const Data& d, int) { return d.hand.joint_filter.singular_mask; }
double col_joint_followed(const Data& d, int) { return d.hand.joint_filter.followed_mask; }
double col_fusion_flags(const Data& d, int arg) { return d.fusion.sensors[static_cast<std::size_t>(arg)].status.flags; }
double col_bias(const Data& d, int arg) {
  return d.fusion.sensors[static_cast<std::size_t>(arg / 3)].status.gyr_bias_rad_s(arg % 3);
}
// ---- contact + force, per finger: arg = finger * 4 + axis (axis 3: magnitude or scalar)
const render::FingerOutput& fo(const Data& d, int arg) { return d.render.out[static_cast<size_t>(arg / 4)]; }
double col_contact(const Data& d, int a) { return fo(d, a).contact ? 1.0 : 0.0; }
double col_slip(const Data& d, int a) { return fo(d, a).slipping ? 1.0 : 0.0; }
double col_saturated(const Data& d, int a) { return fo(d, a).saturated ? 1.0 : 0.0; }
double col_collider(const Data& d, int a) { return fo(d, a).collider; }
// this tick's contact events of finger a/4 (engine/render/contact_events.h): 1 began, 2 ended, 3 both
double col_contact_event(const Data& d, int a) {
  int bits = 0;
  const render::ContactEvents& e = d.render.events;
  for (int i = 0; i < e.count; ++i) {
    const render::ContactEvent& ev = e.events[static_cast<size_t>(i)];
    if (ev.finger != a / 4) continue;
    if (ev.kind == render::ContactEventKind::kContactBegan) bits |= 1;
    if (ev.kind == render::ContactEventKind::kContactEnded) bits |= 2;
  }
  return bits;
}
double col_held(const Data& d, int) { return d.render.event_state.held; }
double col_grasp_event(const Data& d, int) {
  int bits = 0;
  const render::ContactEvents& e = d.render.events;
  for (int i = 0; i < e.count; ++i) {
    if (e.events[static_cast<size_t>(i)].kind == render::ContactEventKind::kGraspBegan) bits |= 1;
    if (e.events[static_cast<size_t>(i)].kind == render::ContactEventKind::kGraspEnded) bits |= 2;
  }
  return bits;
}
double col_depth(const Data& d, int a) { return fo(d, a).depth_m; }
double col_proxy(const Data& d, int a) { return fo(d, a).p_W_proxy(a % 4); }
double col_tip(const Data& d, int a) { return d.render.in[static_cast<size_t>(a / 4)].p_W_tip(a % 4); }
double col_f_W(const Data& d, int a) { return a % 4 == 3 ? fo(d, a).f_W.norm() : fo(d, a).f_W(a % 4); }
double col_f_F(const Data& d, int a) { return device::f_F_from_f_G(fo(d, a).f_G)(a % 4); }
double col_f_G(const Data& d, int a) { return fo(d, a).f_G(a % 4); }
double col_f_t(const Data& d, int a) {  // tangential part of the force (friction)
  const auto& o = fo(d, a);
  return (o.f_W - o.f_W.dot(o.n_W) * o.n_W).norm();
}
double col_f_n(const Data& d, int a) {
  const auto& o = fo(d, a);
  return o.f_W.dot(o.n_W);
}

void add(ColumnRegistry& r, const char* name, const char* unit, const char* what, ColumnGetter get, int arg = 0,
         ColumnClock clock = ColumnClock::kSim) {
  r.push_back(Column{name, unit, what, get, arg, clock});
}

}  // namespace

void add(ColumnRegistry& r, const std::string& name, const char* unit, const std::string& what, ColumnGetter get,
         int arg) {
  r.push_back(Column{name, unit, what, get, arg, ColumnClock::kSim});
}

ColumnRegistry build_columns(const Model& m) {
  ColumnRegistry r;
  // Both logs start with tick and t_s, so either can be plotted against time on its own.
  add(r, "tick", "", "tick index, 0-based", &col_tick);
  add(r, "t_s", "s", "simulated time of the tick", &col_t);
  add(r, "commands", "", "client commands taken this tick", &col_commands);
  add(r, "glove_frames", "", "glove frames read this tick", &col_glove_frames);
  add(r, "devices_neutral", "", "1 when the servos were at neutral this tick (sent or held), whatever the cause",
      &col_neutral);
  add(r, "neutral_latched", "", "1 once neutral is latched for the rest of the run (watchdog, shutdown)", &col_latched);
  add(r, "faults", "", "device::DeviceFault bits of this tick (engine/device/device.h; 0: devices may act)",
      &col_faults);
  add(r, "nonfinite_stage", "",
      "first stage whose output was not finite this tick, 1-based pipeline index (0: none; loop README)",
      &col_nonfinite);

  add(r, "tick", "", "tick index, 0-based", &col_tick, 0, ColumnClock::kWall);
  add(r, "t_s", "s", "simulated time of the tick", &col_t, 0, ColumnClock::kWall);
  add(r, "tick_duration_us", "us", "wall time from tick start to the end of write devices", &col_duration, 0,
      ColumnClock::kWall);
  add(r, "lateness_us", "us", "tick start minus its scheduled start (real-time clock)", &col_lateness, 0,
      ColumnClock::kWall);
  add(r, "deadline_miss", "", "1 when the tick ended after its period (real-time clock)", &col_miss, 0,
      ColumnClock::kWall);
  // per-stage wall time (Data::timing.stages; 0 when the run's stage timing is off)
  add(r, "read_glove_us", "us", "wall time of read glove", &col_read_glove_us, 0, ColumnClock::kWall);
  const Pipeline pipeline = default_pipeline();
  for (int i = 0; i < kNumTimedStages; ++i) {
    const std::string name(pipeline_stage(pipeline, i).name);
    r.push_back(Column{"stage_" + name + "_us", "us", "wall time of the " + name + " stage", &col_stage_us, i,
                       ColumnClock::kWall});
  }
  add(r, "write_devices_us", "us", "wall time of write devices", &col_write_devices_us, 0, ColumnClock::kWall);
  add(r, "snapshot_us", "us", "wall time of the snapshot hand-off (every sink) of the PREVIOUS tick", &col_snapshot_us,
      0, ColumnClock::kWall);

  // ---- each stage adds its columns here, in pipeline order (calibrate, fuse, hand, contact, force, device)
  for (int s = 0; s < m.fusion.sensor_count; ++s) {
    const std::string p = "q_WS_s" + std::to_string(s) + "_";
    const char* comp[4] = {"w", "x", "y", "z"};
    for (int k = 0; k < 4; ++k)
      r.push_back(Column{p + comp[k], "",
                         "orientation of sensor " + std::to_string(s) + " in ENU, component " + comp[k], &col_q,
                         4 * s + k, ColumnClock::kSim});
    r.push_back(Column{"fusion_flags_s" + std::to_string(s), "",
                       "filter status bits (engine/fusion/filter.h FilterFlag)", &col_fusion_flags, s,
                       ColumnClock::kSim});
    const char* ax[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      r.push_back(Column{"gyr_bias_s" + std::to_string(s) + "_" + ax[k] + "_rad_s", "rad/s",
                         "gyroscope bias estimate of sensor " + std::to_string(s), &col_bias, 3 * s + k,
                         ColumnClock::kSim});
  }

  // hand: joint angles (named as hand::joint_name, the names DDS clients see), tracking flag, palm origin
  if (m.hand_tracked) {
    r.push_back(Column{"hand_valid", "", "1 while the hand is tracked", &col_hand_valid, 0, ColumnClock::kSim});
    const char* ax[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      r.push_back(
          Column{std::string("p_W_palm_") + ax[k] + "_m", "m", "palm origin, world", &col_palm, k, ColumnClock::kSim});
    for (int j = 0; j < hand::kNumJoints; ++j)
      r.push_back(Column{std::string(hand::joint_name(j)), "rad", "joint angle (engine/hand/README.md signs)",
                         &col_joint, j, ColumnClock::kSim});
    const char* comp[4] = {"w", "x", "y", "z"};
    for (int k = 0; k < 4; ++k)
      r.push_back(Column{std::string("q_WP_") + comp[k], "",
                         std::string("palm orientation in ENU, component ") + comp[k], &col_q_WP, k,
                         ColumnClock::kSim});
    for (int f = 0; f < kNumFingers; ++f) {
      const std::string n(kFingerNames[static_cast<size_t>(f)]);
      for (int k = 0; k < 3; ++k)
        r.push_back(Column{"p_P_tip_" + n + "_" + ax[k] + "_m", "m",
                           n + " fingertip, palm frame P (forward kinematics of the joint angles)", &col_tip_P,
                           f * 3 + k, ColumnClock::kSim});
    }
  }
  // `filter: hand`: which finger fields were clean, which joints gravity did not observe (engine/hand/joint_filter.h)
  if (m.hand_tracked && std::holds_alternative<fusion::HandFilter::Coeffs>(m.fusion.sensors[0].filter.coeffs)) {
    add(r, "mag_clean_mask", "", "bit s: sensor s's field was verified clean (filter: hand; engine/hand/mag_free.h)",
        &col_mag_clean);
    add(r, "joint_singular_mask", "",
        "bit s: gravity did not observe the joint of sensor s's segment (held on the gyroscopes; filter: hand)",
        &col_joint_singular);
    add(r, "joint_followed_mask", "",
        "bit s: that joint followed its clean orientation joints (filter: hand, layouts without devices)",
        &col_joint_followed);
  }
  // hand.tracker: whether its poses are fresh and how far it turns the palm sensor's orientation
  if (m.hand_tracked && m.tracker.enabled) {
    add(r, "tracker_fresh", "", "1 while the VR tracker's poses are fresh (one within hand.tracker.timeout_s)",
        &col_tracker_fresh);
    add(r, "tracker_correction_deg", "deg",
        "angle of the tracker's correction of the palm sensor's orientation (mostly heading)", &col_tracker_correction);
  }

  // contact + force: every finger the run renders
  for (int f = 0; f < kNumFingers; ++f) {
    if (!m.render.active[static_cast<size_t>(f)]) continue;
    const std::string n(kFingerNames[static_cast<size_t>(f)]);
    const char* ax[3] = {"x", "y", "z"};
    add(r, "contact_" + n, "", n + " proxy in contact (after release hysteresis)", &col_contact, f * 4);
    add(r, "slip_" + n, "", n + " friction: 1 slipping, 0 sticking", &col_slip, f * 4);
    add(r, "saturated_" + n, "", n + " force above the saturation knee", &col_saturated, f * 4);
    add(r, "collider_" + n, "", n + " main touched collider index (-1: none)", &col_collider, f * 4);
    add(r, "contact_event_" + n, "", n + " contact events this tick: 1 began, 2 ended, 3 ended one and began another",
        &col_contact_event, f * 4);
    add(r, "depth_" + n + "_m", "m", n + " fingertip depth beyond the proxy along the normal", &col_depth, f * 4);
    for (int k = 0; k < 3; ++k)
      add(r, "p_W_tip_" + n + "_" + ax[k] + "_m", "m", n + " tracked fingertip centre, world", &col_tip, f * 4 + k);
    for (int k = 0; k < 3; ++k)
      add(r, "p_W_proxy_" + n + "_" + ax[k] + "_m", "m", n + " proxy centre, world", &col_proxy, f * 4 + k);
    for (int k = 0; k < 3; ++k)
      add(r, "f_W_" + n + "_" + ax[k] + "_N", "N", n + " force on the finger, world frame", &col_f_W, f * 4 + k);
    add(r, "f_mag_" + n + "_N", "N", n + " force magnitude", &col_f_W, f * 4 + 3);
    add(r, "f_n_" + n + "_N", "N", n + " normal force", &col_f_n, f * 4);
    add(r, "f_t_" + n + "_N", "N", n + " tangential (friction) force", &col_f_t, f * 4);
    for (int k = 0; k < 3; ++k)
      add(r, "f_G_" + n + "_" + ax[k] + "_N", "N",
          n + " force on the finger, frame G of the segment carrying the device", &col_f_G, f * 4 + k);
    for (int k = 0; k < 3; ++k)
      add(r, "f_F_" + n + "_" + ax[k] + "_N", "N", n + " force on the finger, device frame F (z toward the pad)",
          &col_f_F, f * 4 + k);
  }
  if (std::any_of(m.render.active.begin(), m.render.active.end(), [](bool a) { return a; })) {
    add(r, "held_collider", "", "collider held between the thumb and another finger (-1: none)", &col_held);
    add(r, "grasp_event", "", "grasp events this tick: 1 began, 2 ended, 3 released one and took another",
        &col_grasp_event);
  }

  // device: per device (named by its finger) the input force, platform pose, wire lengths, servo angles, pulses
  for (int k = 0; k < m.device.count; ++k) {
    const std::string dev = "device_" + m.device.params[static_cast<size_t>(k)].name;
    auto addn = [&](const std::string& name, const char* unit, const std::string& what, ColumnGetter get, int arg) {
      r.push_back(Column{name, unit, what, get, arg, ColumnClock::kSim});
    };
    for (int a = 0; a < 3; ++a) {
      const std::string ax(1, "xyz"[a]);
      addn(dev + "_f_F_" + ax + "_N", "N", "desired force on the pad, device frame F (z toward the pad), " + ax,
           &col_dev_f, 3 * k + a);
    }
    addn(dev + "_f_normal_N", "N", "force the platform presses on the pad with", &col_dev_fn, k);
    addn(dev + "_d_m", "m", "platform press toward the nail (pose d)", &col_dev_d, k);
    addn(dev + "_alpha_rad", "rad", "platform tilt about x_F (pose alpha)", &col_dev_alpha, k);
    addn(dev + "_beta_rad", "rad", "platform tilt about y_F (pose beta)", &col_dev_beta, k);
    for (int s = 0; s < 3; ++s) {
      const std::string i = std::to_string(s);
      addn(dev + "_L" + i + "_m", "m", "wire " + i + " length (inverse kinematics)", &col_dev_len, 3 * k + s);
    }
    for (int s = 0; s < 3; ++s) {
      const std::string i = std::to_string(s);
      addn(dev + "_theta" + i + "_rad", "rad", "servo " + i + " angle from neutral (target)", &col_dev_angle,
           3 * k + s);
    }
    for (int s = 0; s < 3; ++s) {
      const std::string i = std::to_string(s);
      addn(dev + "_target" + i + "_us", "us", "servo " + i + " target pulse (clamped, before slew)", &col_dev_target,
           3 * k + s);
    }
    for (int s = 0; s < 3; ++s) {
      const std::string i = std::to_string(s);
      addn(dev + "_pulse" + i + "_us", "us", "servo " + i + " pulse sent (50 Hz frames, slew-limited)", &col_dev_pulse,
           3 * k + s);
    }
    addn(dev + "_flags", "", "device::DeviceFlags bits (clamps, slew, neutral, bad input)", &col_dev_flags, k);
  }
  if (m.device.count > 0) add(r, "servo_neutral", "", "1 while the servo command is neutral", &col_dev_neutral);
  return r;
}

}  // namespace hapticd::loop
