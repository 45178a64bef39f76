#include "drivers/driver_catalog.h"

#include <cstdio>

#include "drivers/glove/serial/serial_glove.h"
#include "drivers/glove/sim/sim_glove.h"

namespace hapticd::drivers {

namespace {
std::string show(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}
}  // namespace

const scene::DriverCatalog& catalog() {
  namespace opt = scene::option;
  static const scene::DriverCatalog c = [] {
    scene::DriverCatalog k;
    k.gloves.push_back(glove::sim::sim_glove_driver());
    scene::OptionDecl timeout =
        opt::number("timeout_s", "s", 0, 60, "no-frame time after which tracking counts as lost");
    timeout.default_value = show(glove::SerialGloveParams{}.tracking_timeout_s);
    k.gloves.push_back(
        {"serial", "DEVICE[@BAUD]", true, "the glove's Arduino over a serial port (drivers/glove/serial)", {timeout}});
    scene::OptionDecl loop = opt::boolean("loop", "start again at the end");
    loop.default_value = "false";
    k.gloves.push_back({"replay",
                        "FILE",
                        true,
                        "a recorded glove log (RUNDIR/glove.raw), replayed tick for tick (drivers/glove/replay)",
                        {loop}});
    k.gloves.push_back({"none", "", false, "no glove: fingertips follow the scene's script", {}});

    k.devices.push_back({"sim", "", false, "simulated fingertip device (drivers/device/sim)", {}});
    scene::OptionDecl write_timeout = opt::number("timeout_s", "s", 0, 60, "write timeout (declared; not read yet)");
    write_timeout.default_value = "0.01";
    k.devices.push_back(
        {"serial", "DEVICE[@BAUD]", true, "servo board over a serial port (drivers/device/serial)", {write_timeout}});
    return k;
  }();
  return c;
}

}  // namespace hapticd::drivers
