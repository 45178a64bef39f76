#include "drivers/device/factory.h"

#include <cmath>

#include "drivers/device/serial/serial_device.h"
#include "drivers/device/sim/sim_device.h"
#include "engine/core/error.h"

namespace hapticd::device {

std::unique_ptr<SimDevice> make_sim_device(const DeviceModel& model, double dt_s) {
  SimDeviceParams p;
  p.dt_s = dt_s;
  return std::make_unique<SimDevice>(model, p);
}

std::unique_ptr<DeviceDriver> make_device_driver(const std::string& spec, const DeviceModel& model, double dt_s) {
  if (spec.empty() || spec == "sim") return make_sim_device(model, dt_s);
  if (spec.rfind("serial:", 0) == 0)
    return std::make_unique<SerialDevice>(parse_serial_device_spec(spec), neutral_command(model));
  throw InputError("--device " + spec + ": unknown device driver (use sim or serial:PATH[@BAUD])");
}

}  // namespace hapticd::device
