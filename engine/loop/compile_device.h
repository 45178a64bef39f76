// Scene `devices:` → device::DeviceModel: geometry overrides, max force and the calibration file of
// each device mapped onto device::DeviceParams (keys and units: engine/device/README.md "Scene keys").
#pragma once

#include <vector>

#include "engine/device/device.h"
#include "engine/scene/spec.h"

namespace hapticd::loop {

// Throws InputError naming the scene file:line:column of the offending key.
device::DeviceParams device_params_from_scene(const scene::DeviceSpec& spec, int index);
device::DeviceModel compile_devices(const std::vector<scene::DeviceSpec>& devices, double loop_rate_hz);

}  // namespace hapticd::loop
