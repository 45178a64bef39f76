#include "engine/device/device.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "engine/core/error.h"

namespace hapticd::device {

DeviceModel make_device_model(std::span<const DeviceParams> devices, double loop_rate_hz) {
  if (devices.size() > static_cast<size_t>(kMaxDevices))
    throw InputError("devices: at most " + std::to_string(kMaxDevices) + " devices, got " +
                     std::to_string(devices.size()));
  if (!(loop_rate_hz > 0.0) || !std::isfinite(loop_rate_hz)) throw InputError("loop rate must be > 0 Hz");
  DeviceModel m;
  m.count = static_cast<int>(devices.size());
  m.loop_rate_hz = loop_rate_hz;
  const double dt = 1.0 / loop_rate_hz;
  for (size_t i = 0; i < devices.size(); ++i) {
    const std::string where = "devices[" + std::to_string(i) + "]";
    const DeviceParams& p = devices[i];
    validate(p, where);
    for (size_t j = 0; j < i; ++j)
      if (devices[j].finger == p.finger)
        throw InputError(where + ".finger: a device is already on " +
                         std::string(kFingerNames[static_cast<size_t>(p.finger)]));
    if (p.render.frame_hz > loop_rate_hz)
      throw InputError(where + ".render.frame_hz: " + std::to_string(p.render.frame_hz) +
                       " Hz is above the loop rate " + std::to_string(loop_rate_hz) + " Hz");
    if (i > 0 && p.render.frame_hz != devices[0].render.frame_hz)
      throw InputError(where + ".render.frame_hz: every device shares one servo frame rate (devices[0] has " +
                       std::to_string(devices[0].render.frame_hz) + " Hz)");
    m.params[i] = p;
    DeviceCoefficients& c = m.coeffs[i];
    c.kin = make_kinematic_coefficients(p.geometry);
    c.angle_limit_rad = deg_to_rad(p.servo.range_deg);
    c.lowpass_alpha = p.render.force_cutoff_hz > 0.0 ? -std::expm1(-2.0 * kPi * p.render.force_cutoff_hz * dt) : 1.0;
    for (size_t s = 0; s < 3; ++s) {
      const ServoCalibration& cal = p.calibration[s];
      c.neutral_us[s] = cal.neutral_us;
      c.slew_us_per_frame[s] = p.render.slew_deg_s > 0.0 ? p.render.slew_deg_s * cal.us_per_deg / p.render.frame_hz
                                                         : std::numeric_limits<double>::infinity();
    }
  }
  if (m.count > 0)
    m.ticks_per_frame = std::max(1, static_cast<int>(std::lround(loop_rate_hz / m.params[0].render.frame_hz)));
  return m;
}

const char* fault_name(uint32_t faults) noexcept {
  if (faults & kFaultTrackingLost) return "tracking lost";
  if (faults & kFaultDeadlineMiss) return "missed deadline";
  if (faults & kFaultDriver) return "device driver fault";
  if (faults & kFaultShutdown) return "shutdown";
  if (faults & kFaultBadInput) return "bad input (non-finite force)";
  if (faults & kFaultNonFinite) return "non-finite value in the tick's state";
  return "none";
}

ServoCommand neutral_command(const DeviceModel& m) noexcept {
  ServoCommand c;
  c.device_count = static_cast<uint8_t>(m.count);
  c.neutral = true;
  for (size_t k = 0; k < static_cast<size_t>(m.count); ++k)
    for (size_t s = 0; s < static_cast<size_t>(kServosPerDevice); ++s)
      c.pulse_us[k][s] = static_cast<uint16_t>(std::lround(m.coeffs[k].neutral_us[s]));
  return c;
}

namespace {

void set_neutral_outputs(const DeviceModel& m, DeviceData& d) noexcept {
  for (size_t k = 0; k < static_cast<size_t>(m.count); ++k) {
    const DeviceCoefficients& c = m.coeffs[k];
    d.f_filtered_N[k].setZero();
    d.f_normal_N[k] = 0.0;
    d.pose[k] = PlatformPose{};
    d.wire_length_m[k] = c.kin.rest_length_m;
    d.servo_angle_rad[k] = Wire3{};
    d.pulse_target_us[k] = c.neutral_us;
    d.pulse_cmd_us[k] = c.neutral_us;
    d.flags[k] |= kFlagNeutral;
  }
  const uint32_t frame = d.servo.frame;  // the stage counts frames
  d.servo = neutral_command(m);
  d.servo.frame = frame;
}

// Target pose, wire lengths, angles and pulses of one device from its filtered force.
void compute_targets(const DeviceParams& p, const DeviceCoefficients& c, size_t k, DeviceData& d) noexcept {
  const PoseFromForce pf = pose_from_force(p, d.f_filtered_N[k]);
  uint32_t flags = pf.flags;
  d.pose[k] = pf.pose;
  d.f_normal_N[k] = pf.f_normal_N;
  d.wire_length_m[k] = wire_lengths(c.kin, p.geometry, pf.pose);
  for (size_t s = 0; s < 3; ++s) {
    double angle = 0.0;
    if (!length_to_angle(c.kin, p.geometry, static_cast<int>(s), d.wire_length_m[k][s], angle))
      flags |= kFlagBranchLimit;
    if (std::abs(angle) > c.angle_limit_rad) {
      angle = std::clamp(angle, -c.angle_limit_rad, c.angle_limit_rad);
      flags |= kFlagAngleClamped;
    }
    d.servo_angle_rad[k][s] = angle;
    const ServoCalibration& cal = p.calibration[s];
    double us = angle_to_pulse_us(cal, angle);
    if (us < cal.min_us || us > cal.max_us) {
      us = std::clamp(us, cal.min_us, cal.max_us);
      flags |= kFlagPulseClamped;
    }
    d.pulse_target_us[k][s] = us;
  }
  d.flags[k] = flags;
}

}  // namespace

DeviceData make_device_data(const DeviceModel& m) {
  DeviceData d;
  // Eigen vectors are not zeroed by value-initialisation: without this, offline runs read garbage
  // (and two runs of the same scene differ) until the force stage writes f_F_N.
  for (auto& f : d.f_F_N) f.setZero();
  for (auto& f : d.f_filtered_N) f.setZero();
  set_neutral_outputs(m, d);
  for (auto& f : d.flags) f = 0;
  return d;
}

void device_step(const DeviceModel& m, DeviceData& d) noexcept {
  const auto n = static_cast<size_t>(m.count);
  const bool frame_tick = d.ticks % static_cast<uint64_t>(m.ticks_per_frame) == 0;
  ++d.ticks;
  d.new_frame = false;
  d.neutral_reason = d.faults;
  for (size_t k = 0; k < n; ++k) {
    d.flags[k] = 0;
    if (!d.f_F_N[k].allFinite()) {
      d.flags[k] |= kFlagBadInput;
      d.neutral_reason |= kFaultBadInput;
    }
  }
  if (d.neutral_reason != 0) {
    // Neutral in this very tick, bypassing decimation and slew: releasing the wires is always safe.
    if (d.neutral_reason & kFaultBadInput) ++d.bad_input_ticks;
    ++d.neutral_ticks;
    const bool was_neutral = d.servo.neutral;
    set_neutral_outputs(m, d);
    if (!was_neutral || frame_tick) {  // at once on entry, then at the frame rate
      ++d.servo.frame;
      ++d.frames;
      d.new_frame = true;
    }
    return;
  }
  for (size_t k = 0; k < n; ++k) {
    // Clamp before filtering so one huge input cannot linger in the filter state.
    Vec3 f = d.f_F_N[k];
    const double fm = f.norm();
    const double f_max = m.params[k].render.f_max_N;
    if (fm > f_max) f *= f_max / fm;
    d.f_filtered_N[k] += m.coeffs[k].lowpass_alpha * (f - d.f_filtered_N[k]);
    compute_targets(m.params[k], m.coeffs[k], k, d);
    if (fm > f_max) d.flags[k] |= kFlagForceClamped;
  }
  // At a servo frame, move the commanded pulses toward the targets within the slew limit (leaving
  // neutral waits for the next frame, so the frame cadence and the slew rate hold).
  if (!frame_tick) return;
  for (size_t k = 0; k < n; ++k) {
    const DeviceCoefficients& c = m.coeffs[k];
    for (size_t s = 0; s < 3; ++s) {
      const double step = d.pulse_target_us[k][s] - d.pulse_cmd_us[k][s];
      const double lim = c.slew_us_per_frame[s];
      double cmd = d.pulse_target_us[k][s];
      if (std::abs(step) > lim) {
        cmd = d.pulse_cmd_us[k][s] + std::copysign(lim, step);
        d.flags[k] |= kFlagSlewLimited;
      }
      d.pulse_cmd_us[k][s] = cmd;
      d.servo.pulse_us[k][s] = static_cast<uint16_t>(std::lround(cmd));
    }
  }
  d.servo.device_count = static_cast<uint8_t>(n);
  d.servo.neutral = false;
  ++d.servo.frame;
  ++d.frames;
  d.new_frame = true;
}

}  // namespace hapticd::device
