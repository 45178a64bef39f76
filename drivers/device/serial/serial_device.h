// A serial servo board (e.g. an Arduino driving a PCA9685) speaking drivers/device/serial/PROTOCOL.md.
// write() and neutral() on the loop thread never block: write() pushes new servo frames into a
// lock-free ring and wakes the writer thread through an eventfd; the writer owns the port (non-blocking
// fd, poll), encodes and sends frames, sends heartbeats, reads ACKs, and reopens the port by path when
// it vanishes (unplug/replug), sending NEUTRAL first on every (re)connect. stop() sends NEUTRAL.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "drivers/device/serial/servo_protocol.h"
#include "engine/core/device_driver.h"
#include "engine/core/spsc_ring.h"

namespace hapticd::device {

struct SerialDeviceParams {
  std::string path;                // e.g. /dev/ttyACM0; symlinks are followed on every (re)open
  int baud = 115200;               // bits/s (drivers/serial: 300 … 12000000)
  double heartbeat_s = 0.1;        // send HEARTBEAT when nothing else went out for this long
  double reopen_interval_s = 0.1;  // retry period of a vanished port
  double write_stall_s = 0.25;     // unsent bytes older than this → the link counts as faulted, reopen
  double ack_timeout_s = 0.1;      // a sent frame without its ACK after this long counts as an ACK timeout
};

// "serial:PATH[@BAUD]" (the prefix is optional). Throws InputError.
SerialDeviceParams parse_serial_device_spec(const std::string& spec);

class SerialDevice final : public DeviceDriver {
 public:
  // neutral: the calibrated neutral pulses of every device (DeviceData at rest).
  SerialDevice(SerialDeviceParams params, const ServoCommand& neutral);
  ~SerialDevice() override;
  SerialDevice(const SerialDevice&) = delete;
  SerialDevice& operator=(const SerialDevice&) = delete;

  void start() override;  // opens the port now (RuntimeFailure if it cannot) and starts the writer
  void stop() noexcept override;
  void write(const ServoCommand& cmd) noexcept override;
  void neutral() noexcept override;
  DeviceHealth health() const noexcept override;
  std::string describe() const override;

 private:
  void writer_main() noexcept;
  int open_port() const noexcept;

  SerialDeviceParams params_;
  ServoCommand neutral_cmd_;
  SpscRing<ServoCommand> ring_{16};
  std::thread writer_;
  int wake_fd_ = -1;   // eventfd: loop → writer
  int first_fd_ = -1;  // opened by start(), handed to the writer
  std::atomic<bool> running_{false};
  std::atomic<bool> neutral_request_{false};

  // loop-thread state
  uint32_t last_frame_ = 0;
  bool have_frame_ = false;
  std::atomic<uint64_t> dropped_{0};

  // writer → health (relaxed)
  std::atomic<uint64_t> sent_{0}, write_errors_{0}, reconnects_{0}, acks_{0}, rx_corrupt_{0}, trips_{0};
  std::atomic<uint64_t> ack_timeouts_{0};
  std::atomic<bool> connected_{false};
  std::atomic<bool> at_neutral_{true};
};

}  // namespace hapticd::device
