#include "drivers/rig/sim_rig.h"

#include <algorithm>

namespace hapticd::rig {
namespace {

class RigGlove final : public glove::GloveDriver {
 public:
  explicit RigGlove(glove::sim::SimGlove& g) : g_(g) {}
  void start() override { g_.start(); }
  void stop() noexcept override { g_.stop(); }
  int read(GloveFrame* out, int max_frames) noexcept override { return g_.read(out, max_frames); }
  glove::GloveHealth health() const noexcept override { return g_.health(); }
  std::string describe() const override { return g_.describe(); }
  std::optional<SensorRanges> sensor_ranges() const override { return g_.sensor_ranges(); }
  void set_tracking_timeout(double seconds) noexcept override {
    GloveDriver::set_tracking_timeout(seconds);
    g_.set_tracking_timeout(seconds);
  }

 private:
  glove::sim::SimGlove& g_;
};

class RigDevices final : public device::DeviceDriver {
 public:
  RigDevices(device::SimDevice& d, SimRig& rig) : d_(d), rig_(rig) {}
  void start() override { d_.start(); }
  void stop() noexcept override { d_.stop(); }
  void write(const device::ServoCommand& cmd) noexcept override {
    d_.write(cmd);
    rig_.link_motors();
  }
  void neutral() noexcept override {
    d_.neutral();
    rig_.link_motors();
  }
  device::DeviceHealth health() const noexcept override { return d_.health(); }
  std::string describe() const override { return d_.describe(); }

 private:
  device::SimDevice& d_;
  SimRig& rig_;
};

}  // namespace

std::unique_ptr<glove::GloveDriver> SimRig::add_glove(std::unique_ptr<glove::sim::SimGlove> glove) {
  glove_ = std::move(glove);
  return std::make_unique<RigGlove>(*glove_);
}

std::unique_ptr<device::DeviceDriver> SimRig::add_devices(std::unique_ptr<device::SimDevice> devices) {
  devices_ = std::move(devices);
  return std::make_unique<RigDevices>(*devices_, *this);
}

void SimRig::link_motors() noexcept {
  if (!glove_ || !devices_) return;
  const device::DeviceMotors& motors = devices_->motors();
  for (size_t k = 0; k < motors.device_count && k < static_cast<size_t>(device::kMaxDevices); ++k) {
    double a = 0.0;
    for (const device::MotorState& s : motors.motors[k]) a = std::max(a, s.activity);
    glove_->set_motor_activity(static_cast<Finger>(motors.finger[k]), a);
  }
}

}  // namespace hapticd::rig
