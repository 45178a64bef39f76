// Device drivers by name, for --device: "sim" (default) or "serial:PATH[@BAUD]".
#pragma once

#include <memory>
#include <string>

#include "drivers/device/sim/sim_device.h"
#include "engine/core/device_driver.h"
#include "engine/device/device.h"

namespace hapticd::device {

// The neutral command of the model: device::neutral_command (engine/device/device.h).
// dt_s: the loop period (the simulated device advances by one per write). Throws InputError naming
// the bad spec; the serial port is opened only by start().
std::unique_ptr<DeviceDriver> make_device_driver(const std::string& spec, const DeviceModel& model, double dt_s);
// The simulated devices of the model, one step of dt_s per write() (what "sim" builds).
std::unique_ptr<SimDevice> make_sim_device(const DeviceModel& model, double dt_s);

}  // namespace hapticd::device
