// A simulated set of fingertip devices. Each servo follows its commanded pulse through a rate limit
// (the servo's speed) and a first-order lag; the simulation advances by one loop period per write()
// (deterministic, offline-friendly). Commands are recorded into a preallocated buffer, and the motors'
// positions and activity are reported (motors()) so the simulated glove can move their dipoles.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/core/device_driver.h"
#include "engine/device/device.h"

namespace hapticd::device {

// What a simulated device reports about its servo motors, so the simulated rig (drivers/rig) can move
// the motors' magnetic dipoles on the simulated glove. Positions are offsets in the frame of the segment
// carrying the device (its distal phalanx), m; activity is 0 (idle) … 1 (full speed).
struct MotorState {
  std::array<double, 3> p_S_m{};  // motor position on the carrying segment, m
  double activity = 0.0;          // |servo speed| / rated speed, 0..1
};
struct DeviceMotors {
  uint8_t device_count = 0;
  std::array<uint8_t, kMaxDevices> finger{};  // hapticd::Finger index of each device
  std::array<std::array<MotorState, kServosPerDevice>, kMaxDevices> motors{};
};

struct SimDeviceParams {
  double dt_s = 1e-3;              // simulated time per write() (the loop period), s
  double lag_s = 0.02;             // first-order lag of each servo, s (0: none)
  size_t record_capacity = 65536;  // servo frames recorded; later frames are counted, not stored
};

// One recorded servo frame.
struct RecordedCommand {
  double t_s = 0.0;  // simulated time of the write() that brought it
  ServoCommand cmd;
};

class SimDevice final : public DeviceDriver {
 public:
  // The device model gives neutral pulses, servo speeds and motor positions.
  SimDevice(const DeviceModel& model, SimDeviceParams params = {});

  void start() override;
  void stop() noexcept override;
  void write(const ServoCommand& cmd) noexcept override;
  void neutral() noexcept override;
  DeviceHealth health() const noexcept override;
  std::string describe() const override { return "sim"; }
  // The motors' positions and activity after the last write()/neutral(). Real-time safe.
  const DeviceMotors& motors() const noexcept { return motors_; }

  // Simulated servo positions (as pulse widths, µs) and the recorded frames.
  const std::array<std::array<double, kServosPerDevice>, kMaxDevices>& position_us() const noexcept { return pos_us_; }
  std::span<const RecordedCommand> recorded() const noexcept { return {records_.data(), record_count_}; }
  uint64_t records_dropped() const noexcept { return records_dropped_; }

 private:
  void advance() noexcept;

  SimDeviceParams params_;
  int count_ = 0;
  ServoCommand neutral_cmd_{};
  std::array<std::array<double, kServosPerDevice>, kMaxDevices> max_rate_us_s_{};  // servo speed in µs/s
  DeviceMotors motors_{};
  std::array<std::array<double, kServosPerDevice>, kMaxDevices> target_us_{}, pos_us_{};
  std::vector<RecordedCommand> records_;
  size_t record_count_ = 0;
  uint64_t records_dropped_ = 0;
  uint32_t last_frame_ = 0;
  bool have_frame_ = false;
  double t_s_ = 0.0;
  DeviceHealth health_{};
};

}  // namespace hapticd::device
