// Test doubles for the driver contracts, shared by the tests: a glove driver that yields one frame per
// read, a device driver that counts. (tests/drivers/glove/fake_glove.h is another thing: the far end of
// a pseudo-terminal that speaks the glove's wire protocol, for the serial driver.)
#pragma once

#include <atomic>

#include "engine/core/device_driver.h"
#include "engine/core/glove_driver.h"

namespace hapticd::test {

class FakeGloveDriver final : public glove::GloveDriver {
 public:
  void start() override {}
  void stop() noexcept override {}
  int read(GloveFrame* out, int max_frames) noexcept override {
    if (max_frames < 1) return 0;
    out[0] = GloveFrame{};
    out[0].sequence = seq_++;
    out[0].sensor_count = 1;
    return 1;
  }
  glove::GloveHealth health() const noexcept override {
    glove::GloveHealth h = counts;
    h.connected = true;
    h.tracking_lost = tracking_lost;
    h.frames_received = seq_;
    return h;
  }
  std::string describe() const override { return "fake"; }
  bool tracking_lost = false;
  glove::GloveHealth counts;  // what health() reports besides connected, tracking_lost and frames_received

 private:
  uint32_t seq_ = 0;
};

class FakeDeviceDriver final : public device::DeviceDriver {
 public:
  void start() override {}
  void stop() noexcept override { neutral(); }
  void write(const device::ServoCommand&) noexcept override { ++writes; }
  void neutral() noexcept override { ++neutrals; }
  device::DeviceHealth health() const noexcept override {
    device::DeviceHealth h = counts;
    h.connected = connected;
    h.commands_sent = static_cast<uint64_t>(writes);
    return h;
  }
  std::string describe() const override { return "fake"; }
  int writes = 0;
  int neutrals = 0;
  bool connected = true;        // false: the runner treats the driver as faulted (devices neutral)
  device::DeviceHealth counts;  // what health() reports besides connected and commands_sent
};

}  // namespace hapticd::test
