// Device drivers by name, for --device: "sim" (default) or "serial:PATH[@BAUD]".
#pragma once

#include <memory>
#include <string>

#include "engine/core/device_driver.h"
#include "engine/device/device.h"

namespace hapticd::device {

// dt_s: the loop period (the simulated device advances by one per write). Throws InputError naming
// the bad spec; the serial port is opened only by start().
std::unique_ptr<DeviceDriver> make_device_driver(const std::string& spec, const DeviceModel& model, double dt_s);

// The calibrated neutral command of every device in the model.
ServoCommand neutral_command(const DeviceModel& model) noexcept;

}  // namespace hapticd::device
