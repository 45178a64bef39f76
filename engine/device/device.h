// The device stage: desired fingertip force → platform pose → wire lengths → servo angles → pulse widths,
// for every fingertip device, once per loop tick (1 kHz). The pulses sent to the servos change only once
// per servo frame (50 Hz), slew-limited and clamped to the calibrated range; any fault or bad input puts
// every device to neutral in the same tick.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "engine/core/servo_command.h"
#include "engine/device/kinematics.h"
#include "engine/device/params.h"

namespace hapticd::device {

// Derived at setup from DeviceParams and the loop rate.
struct DeviceCoefficients {
  KinematicCoefficients kin;
  Wire3 neutral_us{};          // calibrated neutral pulses
  Wire3 slew_us_per_frame{};   // largest pulse change per servo frame, µs (inf: no limit)
  double angle_limit_rad = 0;  // servo travel either side of neutral
  double lowpass_alpha = 1.0;  // first-order low-pass gain per loop tick (1: no filter)
};

// Immutable after make_device_model.
struct DeviceModel {
  int count = 0;  // devices in use, ≤ kMaxDevices
  std::array<DeviceParams, kMaxDevices> params{};
  std::array<DeviceCoefficients, kMaxDevices> coeffs{};
  double loop_rate_hz = 1000.0;
  int ticks_per_frame = 20;  // loop ticks per servo frame = round(loop_rate / frame_hz); all devices share it
};

// Validates every device (InputError naming "devices[i].key") and derives the coefficients.
DeviceModel make_device_model(std::span<const DeviceParams> devices, double loop_rate_hz);

// Why the devices are at neutral (DeviceData::faults in, DeviceData::neutral_reason out).
enum DeviceFault : uint32_t {
  kFaultTrackingLost = 1u << 0,  // the glove stopped delivering frames
  kFaultDeadlineMiss = 1u << 1,  // the watchdog saw missed real-time deadlines
  kFaultDriver = 1u << 2,        // a device driver reported a fault
  kFaultShutdown = 1u << 3,      // SIGINT/SIGTERM or end of run
  kFaultBadInput = 1u << 4,      // a non-finite force reached the device stage
  kFaultNonFinite = 1u << 5,     // a NaN/Inf in the tick's state (the loop's per-stage finiteness guard)
};
// Static text for the first fault bit set ("tracking lost", ...), "none" for 0.
const char* fault_name(uint32_t faults) noexcept;

// Per-device flags of the last tick (PoseFlags in the low bits).
enum DeviceFlags : uint32_t {
  kFlagForceClamped = kPoseForceClamped,
  kFlagTiltClamped = kPoseTiltClamped,
  kFlagNotRenderable = kPoseNotRenderable,
  kFlagAngleClamped = 1u << 3,  // a servo angle hit the servo's travel limit
  kFlagBranchLimit = 1u << 4,   // kHorn: a wire length beyond the monotonic branch
  kFlagPulseClamped = 1u << 5,  // a pulse hit the calibrated range
  kFlagSlewLimited = 1u << 6,   // the slew limit held a pulse back this frame
  kFlagBadInput = 1u << 7,      // this device's force was not finite
  kFlagNeutral = 1u << 8,       // this device was commanded neutral this tick
};

struct DeviceData {
  // ---- inputs: written before device_step (force stage, loop)
  std::array<Vec3, kMaxDevices> f_F_N{};  // desired force on each finger pad in its device frame F, N
  uint32_t faults = 0;                    // DeviceFault bits from the loop; any bit → all neutral

  // ---- outputs: written by device_step (targets at the loop rate)
  std::array<Vec3, kMaxDevices> f_filtered_N{};      // f_F after the anti-aliasing low-pass (state), N
  std::array<double, kMaxDevices> f_normal_N{};      // force the platform presses with, N
  std::array<PlatformPose, kMaxDevices> pose{};      // target platform pose
  std::array<Wire3, kMaxDevices> wire_length_m{};    // target wire lengths
  std::array<Wire3, kMaxDevices> servo_angle_rad{};  // target servo angles (after travel limits)
  std::array<Wire3, kMaxDevices> pulse_target_us{};  // target pulses (after the calibrated range)
  std::array<Wire3, kMaxDevices> pulse_cmd_us{};     // commanded pulses (slew-limited, state), µs
  std::array<uint32_t, kMaxDevices> flags{};         // DeviceFlags
  device::ServoCommand servo{};                      // what DeviceDriver::write sends
  bool new_frame = false;                            // servo changed this tick
  uint32_t neutral_reason = 0;                       // DeviceFault bits that forced neutral this tick

  // ---- counters since the start
  uint64_t ticks = 0;
  uint64_t frames = 0;
  uint64_t neutral_ticks = 0;
  uint64_t bad_input_ticks = 0;
};

// The calibrated neutral command of every device in the model (neutral = true, frame 0): the one
// builder for the device stage and the drivers.
ServoCommand neutral_command(const DeviceModel& m) noexcept;

// Data at rest: every device at neutral, filters at zero force.
DeviceData make_device_data(const DeviceModel& m);

// One loop tick for every device. Real-time safe: no allocation, lock, I/O or exception.
void device_step(const DeviceModel& m, DeviceData& d) noexcept;

}  // namespace hapticd::device
