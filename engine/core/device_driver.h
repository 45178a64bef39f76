// The fingertip-device driver contract the loop consumes; drivers/device (serial servo boards, the
// simulated device) implements it. write() is called on the real-time thread at the loop rate: never
// block, allocate or throw.
#pragma once

#include <cstdint>
#include <string>

#include "engine/core/servo_command.h"

namespace hapticd::device {

struct DeviceHealth {
  uint64_t commands_sent = 0;
  uint64_t write_errors = 0;
  bool connected = false;
  bool at_neutral = true;
  // Serial boards (0 elsewhere):
  uint64_t commands_dropped = 0;      // frames write() could not hand to the writer (queue full)
  uint64_t reconnects = 0;            // times the port came back after vanishing
  uint64_t acks = 0;                  // acknowledgements received from the board
  uint64_t ack_timeouts = 0;          // frames sent that the board did not acknowledge within the ACK timeout
  uint64_t rx_corrupt = 0;            // board→host bytes/frames that failed framing or CRC
  uint64_t board_watchdog_trips = 0;  // the board reported it went neutral on its own (link silence)
};

class DeviceDriver {
 public:
  virtual ~DeviceDriver() = default;
  virtual void start() = 0;                                  // off the real-time path; may throw
  virtual void stop() noexcept = 0;                          // sends neutral first, then releases the device
  virtual void write(const ServoCommand& cmd) noexcept = 0;  // real-time safe
  // Every servo to its calibrated neutral pulse at once (fault, tracking loss, shutdown).
  virtual void neutral() noexcept = 0;
  virtual DeviceHealth health() const noexcept = 0;
  virtual std::string describe() const = 0;
};

}  // namespace hapticd::device
