#include "drivers/device/factory.h"

#include <cmath>

#include "drivers/device/serial/serial_device.h"
#include "drivers/device/sim/sim_device.h"
#include "engine/core/error.h"

namespace hapticd::device {

ServoCommand neutral_command(const DeviceModel& model) noexcept {
  ServoCommand c;
  c.device_count = static_cast<uint8_t>(model.count);
  c.neutral = true;
  for (size_t k = 0; k < static_cast<size_t>(model.count); ++k)
    for (size_t s = 0; s < static_cast<size_t>(kServosPerDevice); ++s)
      c.pulse_us[k][s] = static_cast<uint16_t>(std::lround(model.params[k].calibration[s].neutral_us));
  return c;
}

std::unique_ptr<DeviceDriver> make_device_driver(const std::string& spec, const DeviceModel& model, double dt_s) {
  if (spec.empty() || spec == "sim") {
    SimDeviceParams p;
    p.dt_s = dt_s;
    return std::make_unique<SimDevice>(model, p);
  }
  if (spec.rfind("serial:", 0) == 0) return std::make_unique<SerialDevice>(parse_serial_device_spec(spec), neutral_command(model));
  throw InputError("--device " + spec + ": unknown device driver (use sim or serial:PATH[@BAUD])");
}

}  // namespace hapticd::device
