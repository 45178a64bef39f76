// Scene `devices:` → the devices' part of the Model: geometry overrides, max force and the calibration
// file of each device mapped onto DeviceParams (keys and units: engine/device/README.md "Scene keys").
// Called by loop::compile.
#pragma once

#include <vector>

#include "engine/device/device.h"
#include "engine/scene/spec.h"

namespace hapticd::device {

// Throws InputError naming the scene file:line:column of the offending key.
DeviceParams params_from_scene(const scene::DeviceSpec& spec, int index);
DeviceModel compile(const std::vector<scene::DeviceSpec>& devices, double loop_rate_hz);

}  // namespace hapticd::device
