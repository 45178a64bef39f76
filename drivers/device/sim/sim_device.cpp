#include "drivers/device/sim/sim_device.h"

#include <algorithm>
#include <cmath>

namespace hapticd::device {

SimDevice::SimDevice(const DeviceModel& model, SimDeviceParams params)
    : params_(params), count_(model.count), neutral_cmd_(neutral_command(model)), records_(params.record_capacity) {
  motors_.device_count = static_cast<uint8_t>(count_);
  for (size_t k = 0; k < static_cast<size_t>(count_); ++k) {
    const DeviceParams& p = model.params[k];
    motors_.finger[k] = static_cast<uint8_t>(p.finger);
    for (size_t s = 0; s < static_cast<size_t>(kServosPerDevice); ++s) {
      const double n = p.calibration[s].neutral_us;
      target_us_[k][s] = pos_us_[k][s] = n;
      max_rate_us_s_[k][s] = p.servo.speed_deg_s * p.calibration[s].us_per_deg;
      const Vec3 m = motor_position_G(p.geometry, static_cast<int>(s));
      motors_.motors[k][s].p_S_m = {m.x(), m.y(), m.z()};
    }
  }
}

void SimDevice::start() {
  health_.connected = true;
  health_.at_neutral = true;
}

void SimDevice::stop() noexcept {
  neutral();
  health_.connected = false;
}

void SimDevice::advance() noexcept {
  const double dt = params_.dt_s;
  for (size_t k = 0; k < static_cast<size_t>(count_); ++k) {
    for (size_t s = 0; s < static_cast<size_t>(kServosPerDevice); ++s) {
      const double err = target_us_[k][s] - pos_us_[k][s];
      double v = params_.lag_s > 0.0 ? err / std::max(params_.lag_s, dt) : err / dt;  // µs/s
      const double vmax = max_rate_us_s_[k][s];
      v = std::clamp(v, -vmax, vmax);
      pos_us_[k][s] += v * dt;
      motors_.motors[k][s].activity = vmax > 0.0 ? std::abs(v) / vmax : 0.0;
    }
  }
  t_s_ += dt;
}

void SimDevice::write(const ServoCommand& cmd) noexcept {
  if (!have_frame_ || cmd.frame != last_frame_) {
    have_frame_ = true;
    last_frame_ = cmd.frame;
    const size_t n = std::min<size_t>(cmd.device_count, static_cast<size_t>(count_));
    for (size_t k = 0; k < n; ++k)
      for (size_t s = 0; s < static_cast<size_t>(kServosPerDevice); ++s) target_us_[k][s] = cmd.pulse_us[k][s];
    ++health_.commands_sent;
    health_.at_neutral = cmd.neutral;
    if (record_count_ < records_.size()) {
      records_[record_count_++] = RecordedCommand{t_s_, cmd};
    } else {
      ++records_dropped_;
    }
  }
  advance();
}

void SimDevice::neutral() noexcept {
  for (size_t k = 0; k < static_cast<size_t>(count_); ++k)
    for (size_t s = 0; s < static_cast<size_t>(kServosPerDevice); ++s) target_us_[k][s] = neutral_cmd_.pulse_us[k][s];
  health_.at_neutral = true;
}

DeviceHealth SimDevice::health() const noexcept { return health_; }

}  // namespace hapticd::device
