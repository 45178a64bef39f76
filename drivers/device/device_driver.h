// The fingertip-device driver contract. Serial servo boards and the simulated device implement it.
// write() is called on the real-time thread at the loop rate: never block, allocate or throw.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace hapticd::device {

inline constexpr int kMaxDevices = 5;        // one per finger at most
inline constexpr int kServosPerDevice = 3;   // the 3-wire platform

// One command for every device: servo pulse widths in microseconds.
// write() is called every loop tick; the pulses change only once per servo frame (50 Hz) or at once on
// neutral. `frame` counts those changes, so a driver can send a frame only when it is new.
struct ServoCommand {
  uint8_t device_count = 0;
  std::array<std::array<uint16_t, kServosPerDevice>, kMaxDevices> pulse_us{};
  uint32_t frame = 0;    // increments whenever pulse_us is recomputed (servo frame or neutral)
  bool neutral = false;  // every device is at its calibrated neutral (fault, bad input, shutdown)
};

// What a simulated device reports about its servo motors, so the simulated glove can move the motors'
// magnetic dipoles with the device. Positions are offsets in the frame of the segment carrying the
// device (its distal phalanx), m; activity is 0 (idle) … 1 (full speed).
struct MotorState {
  std::array<double, 3> p_S_m{};  // motor position on the carrying segment, m
  double activity = 0.0;          // |servo speed| / rated speed, 0..1
};
struct DeviceMotors {
  uint8_t device_count = 0;
  std::array<uint8_t, kMaxDevices> finger{};  // hapticd::Finger index of each device
  std::array<std::array<MotorState, kServosPerDevice>, kMaxDevices> motors{};
};

struct DeviceHealth {
  uint64_t commands_sent = 0;
  uint64_t write_errors = 0;
  bool connected = false;
  bool at_neutral = true;
  // Serial boards (0 elsewhere):
  uint64_t commands_dropped = 0;  // frames write() could not hand to the writer (queue full)
  uint64_t reconnects = 0;        // times the port came back after vanishing
  uint64_t acks = 0;              // acknowledgements received from the board
  uint64_t rx_corrupt = 0;        // board→host bytes/frames that failed framing or CRC
  uint64_t board_watchdog_trips = 0;  // the board reported it went neutral on its own (link silence)
};

class DeviceDriver {
 public:
  virtual ~DeviceDriver() = default;
  virtual void start() = 0;                // off the real-time path; may throw
  virtual void stop() noexcept = 0;        // sends neutral first, then releases the device
  virtual void write(const ServoCommand& cmd) noexcept = 0;  // real-time safe
  // Every servo to its calibrated neutral pulse at once (fault, tracking loss, shutdown).
  virtual void neutral() noexcept = 0;
  virtual DeviceHealth health() const noexcept = 0;
  // Simulated devices fill `out` and return true; real hardware returns false. Real-time safe.
  virtual bool motors(DeviceMotors& out) const noexcept {
    (void)out;
    return false;
  }
  virtual std::string describe() const = 0;
};

}  // namespace hapticd::device
