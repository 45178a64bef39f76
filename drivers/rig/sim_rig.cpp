#include "drivers/rig/sim_rig.h"

#include <algorithm>

#include "engine/core/error.h"

namespace hapticd::rig {
namespace {

class RigGlove final : public glove::GloveDriver {
 public:
  RigGlove(glove::sim::SimGlove& g, SimRig& rig) : g_(g), rig_(rig) {}
  void start() override {
    g_.start();
    rig_.on_glove_start();
  }
  void stop() noexcept override { g_.stop(); }
  int read(GloveFrame* out, int max_frames) noexcept override {
    const int n = g_.read(out, max_frames);
    rig_.on_glove_read();
    return n;
  }
  glove::GloveHealth health() const noexcept override { return g_.health(); }
  std::string describe() const override { return g_.describe(); }
  std::optional<SensorRanges> sensor_ranges() const override { return g_.sensor_ranges(); }
  void set_tracking_timeout(double seconds) noexcept override {
    GloveDriver::set_tracking_timeout(seconds);
    g_.set_tracking_timeout(seconds);
  }

 private:
  glove::sim::SimGlove& g_;
  SimRig& rig_;
};

class RigDevices final : public device::DeviceDriver {
 public:
  RigDevices(device::SimDevice& d, SimRig& rig) : d_(d), rig_(rig) {}
  void start() override { d_.start(); }
  void stop() noexcept override { d_.stop(); }
  void write(const device::ServoCommand& cmd) noexcept override {
    d_.write(cmd);
    rig_.link_motors();
  }
  void neutral() noexcept override {
    d_.neutral();
    rig_.link_motors();
  }
  device::DeviceHealth health() const noexcept override { return d_.health(); }
  std::string describe() const override { return d_.describe(); }

 private:
  device::SimDevice& d_;
  SimRig& rig_;
};

}  // namespace

std::unique_ptr<glove::GloveDriver> SimRig::add_glove(std::unique_ptr<glove::sim::SimGlove> glove) {
  glove_ = std::move(glove);
  return std::make_unique<RigGlove>(*glove_, *this);
}

std::unique_ptr<device::DeviceDriver> SimRig::add_devices(std::unique_ptr<device::SimDevice> devices) {
  devices_ = std::move(devices);
  return std::make_unique<RigDevices>(*devices_, *this);
}

void SimRig::link_motors() noexcept {
  if (!glove_ || !devices_) return;
  const device::DeviceMotors& motors = devices_->motors();
  for (size_t k = 0; k < motors.device_count && k < static_cast<size_t>(device::kMaxDevices); ++k) {
    double a = 0.0;
    for (const device::MotorState& s : motors.motors[k]) a = std::max(a, s.activity);
    glove_->set_motor_activity(static_cast<Finger>(motors.finger[k]), a);
  }
}

std::vector<glove::sim::TruthColumn> SimRig::truth_columns() const {
  if (!glove_) throw InputError("the simulated rig has no glove: no ground truth to record");
  return glove::sim::truth_columns(glove_->sensor_count());
}

void SimRig::record_truth(RowSink* sink, double loop_rate_hz) {
  if (sink != nullptr) {
    const std::size_t width = truth_columns().size();
    if (sink->width() != width)
      throw InputError("truth log: " + std::to_string(sink->width()) + " columns, the simulated glove's truth has " +
                       std::to_string(width));
    if (!(loop_rate_hz > 0.0)) throw InputError("truth log: the loop rate must be > 0");
  }
  truth_sink_ = sink;
  truth_loop_rate_hz_ = loop_rate_hz;
}

void SimRig::on_glove_read() noexcept {
  const std::uint64_t tick = truth_reads_++;
  if (truth_sink_ == nullptr || !glove_) return;
  double* row = truth_sink_->begin_row();
  if (row == nullptr) return;  // no room (real-time clock): the sink counts it
  const bool have = glove_->health().frames_received > 0;
  glove::sim::fill_truth_row(glove_->last_truth(), have, tick, truth_loop_rate_hz_, glove_->options().rate_Hz, row);
  truth_sink_->commit_row();
}

}  // namespace hapticd::rig
