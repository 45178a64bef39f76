// Glove drivers by spec, for `hapticd run --glove` and the scene's glove.driver: "sim",
// "serial:PATH[@BAUD]", "replay:FILE" (the kinds engine/scene/driver_options.cpp declares; "none" is the
// caller's). The device drivers' factory is drivers/device/factory.h.
#pragma once

#include <memory>

#include "drivers/glove/sim/sim_glove.h"
#include "engine/core/glove_driver.h"
#include "engine/loop/model.h"
#include "engine/scene/spec.h"

namespace hapticd::glove {

// The scene's simulated glove: its options, seeded by loop.seed unless the options give a seed, resting
// at the scene's wrist anchor unless they place it, read on the loop's tick clock. Throws InputError
// naming the scene's options for a bad option.
std::unique_ptr<sim::SimGlove> make_sim_glove(const scene::SceneSpec& spec, const loop::Model& m);

// True for the kinds make_glove_driver builds.
bool glove_driver_built(const std::string& kind);

// "sim", "serial" (default baud 500000, the firmware's; option timeout_s) and "replay" (option loop).
// Throws InputError for a bad spec or option, or a kind glove_driver_built() rejects.
std::unique_ptr<GloveDriver> make_glove_driver(const scene::DriverSpec& s, const scene::SceneSpec& spec,
                                               const loop::Model& m);

}  // namespace hapticd::glove
