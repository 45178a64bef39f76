// Every driver a scene may name, with its options (engine/scene/driver_options.h), collected from the
// drivers for the scene parser: engine/ never includes drivers/, so the composition root (engine/app)
// passes this to scene::load_scene through ParseOptions::drivers.
#pragma once

#include "engine/scene/driver_options.h"

namespace hapticd::drivers {

const scene::DriverCatalog& catalog();

}  // namespace hapticd::drivers
