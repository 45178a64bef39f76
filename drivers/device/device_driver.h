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
struct ServoCommand {
  uint8_t device_count = 0;
  std::array<std::array<uint16_t, kServosPerDevice>, kMaxDevices> pulse_us{};
};

struct DeviceHealth {
  uint64_t commands_sent = 0;
  uint64_t write_errors = 0;
  bool connected = false;
  bool at_neutral = true;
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
  virtual std::string describe() const = 0;
};

}  // namespace hapticd::device
