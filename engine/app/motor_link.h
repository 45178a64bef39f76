// Couples the simulated fingertip devices to the simulated glove: every tick, each device's motor
// activity (drivers/device/sim, DeviceDriver::motors) goes to SimGlove::set_motor_activity, so the
// servo motors' magnetic dipoles disturb the glove's magnetometers as the servos run. Real-time safe.
#pragma once

#include <algorithm>

#include "drivers/device/sim/sim_device.h"
#include "drivers/glove/sim/sim_glove.h"
#include "engine/loop/runner.h"

namespace hapticd::app {

class MotorLink final : public loop::TickSink {
 public:
  MotorLink(glove::sim::SimGlove* glove, const device::SimDevice* devices) : glove_(glove), devices_(devices) {}

  void on_tick(const loop::Model&, const loop::Data&) noexcept override {
    if (glove_ == nullptr || devices_ == nullptr) return;
    const device::DeviceMotors& motors = devices_->motors();
    for (size_t k = 0; k < motors.device_count && k < static_cast<size_t>(device::kMaxDevices); ++k) {
      double a = 0.0;
      for (const device::MotorState& s : motors.motors[k]) a = std::max(a, s.activity);
      glove_->set_motor_activity(static_cast<Finger>(motors.finger[k]), a);
    }
  }

 private:
  glove::sim::SimGlove* glove_;
  const device::SimDevice* devices_;
};

}  // namespace hapticd::app
