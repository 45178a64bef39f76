// Driver specs and the run's drivers. A spec is "kind" or "kind:argument": `sim`,
// `serial:/dev/ttyUSB0[@57600]`, `replay:FILE`, `none`, given on the command line (--glove, --device)
// or in the scene (glove.driver, devices[].driver). The drivers are built by the factories in drivers/
// (drivers/glove/factory.h, drivers/device/factory.h); simulated ones join the run's simulated rig
// (drivers/rig/sim_rig.h), which links the devices' motors to the glove.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "drivers/rig/sim_rig.h"
#include "engine/core/device_driver.h"
#include "engine/core/error.h"
#include "engine/core/glove_driver.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"
#include "engine/scene/spec.h"

namespace hapticd::app {

// A spec whose driver kind exists but is not implemented in this build. Exit code 2.
class NotBuiltYet : public InputError {
 public:
  using InputError::InputError;
};

enum class DriverRole { kGlove, kDevice };

// Parses a command-line spec against the kinds the drivers declare (drivers::catalog()).
// Throws InputError naming `option` ("--glove") and the accepted forms.
scene::DriverSpec parse_driver_spec(const std::string& text, DriverRole role, const std::string& option);

// What a driver may need: the scene, the Model, the run's Data and the run's simulated rig (both
// outlive the drivers). Offline runs must take time from the loop, not the wall clock: d.t_s is the
// tick's simulated time, set before "read glove" in every tick (deterministic recordings depend on it).
struct DriverContext {
  const scene::SceneSpec& spec;
  const loop::Model& m;
  const loop::Data& d;
  rig::SimRig& rig;  // simulated glove and devices join it
};

// nullptr for "none". Throws NotBuiltYet for a kind not implemented yet, InputError for bad options.
std::unique_ptr<glove::GloveDriver> make_glove(const scene::DriverSpec& s, const DriverContext& ctx);
// One driver serves every device of the scene (a ServoCommand carries all of them: one servo board,
// or one simulation). Throws like make_glove.
std::unique_ptr<device::DeviceDriver> make_devices(const scene::DriverSpec& s, const DriverContext& ctx);

}  // namespace hapticd::app
