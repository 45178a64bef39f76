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
    // the ranges to set (drivers/glove/HARDWARE.md); unset: the decoder uses what the glove reports
    auto range = [](scene::OptionDecl d) {
      d.default_value = "the glove's";
      return d;
    };
    k.gloves.push_back(
        {"serial",
         "DEVICE[@BAUD]",
         true,
         "the glove's Arduino over a serial port (drivers/glove/serial)",
         {timeout, range(opt::number("acc_range_g", "g", 2, 16, "MPU6050 accelerometer range to set: 2, 4, 8 or 16")),
          range(opt::number("gyro_range_dps", "°/s", 250, 2000,
                            "MPU6050 gyroscope range to set: 250, 500, 1000 or 2000")),
          range(opt::number("mag_gain_Ga", "Ga", 0.88, 8.1,
                            "HMC5883L range to set: 0.88, 1.3, 1.9, 2.5, 4.0, 4.7, 5.6 or 8.1"))}});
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
