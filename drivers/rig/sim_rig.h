// The simulated rig: the simulated glove and the simulated fingertip devices of one run, owned together
// and linked explicitly. After every step of the devices (write), each device's motor activity (its
// fastest servo, 0…1) scales the magnetic dipole the glove simulates on that finger
// (SimGlove::set_motor_activity), so the servo motors' field disturbs the glove's magnetometers as the
// servos run, as on the real rig. The loop sees the parts through the drivers add_glove()/add_devices()
// return: thin forwarders a recorder may wrap (--record: RecordingGlove) without breaking the link.
#pragma once

#include <memory>

#include "drivers/device/sim/sim_device.h"
#include "drivers/glove/sim/sim_glove.h"
#include "engine/core/device_driver.h"
#include "engine/core/glove_driver.h"

namespace hapticd::rig {

class SimRig {
 public:
  SimRig() = default;
  SimRig(const SimRig&) = delete;
  SimRig& operator=(const SimRig&) = delete;

  // Takes a part and returns the driver the loop uses for it; the rig must outlive that driver.
  // Off the real-time path.
  std::unique_ptr<glove::GloveDriver> add_glove(std::unique_ptr<glove::sim::SimGlove> glove);
  std::unique_ptr<device::DeviceDriver> add_devices(std::unique_ptr<device::SimDevice> devices);

  glove::sim::SimGlove* glove() const noexcept { return glove_.get(); }   // null until added
  device::SimDevice* devices() const noexcept { return devices_.get(); }  // null until added

  // The devices' motor activity → the glove's dipoles (nothing unless both parts are there). The devices'
  // driver calls it after every write() and neutral(), i.e. before the glove's next read. Real-time safe.
  void link_motors() noexcept;

 private:
  std::unique_ptr<glove::sim::SimGlove> glove_;
  std::unique_ptr<device::SimDevice> devices_;
};

}  // namespace hapticd::rig
