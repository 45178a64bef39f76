#include "engine/publish/dds_sink.h"

#include <time.h>

#include <algorithm>

#include "engine/core/error.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"
#include "engine/scene/spec.h"

namespace hapticd::publish {
namespace {

int64_t wall_clock_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);  // vDSO: no system call
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

loop::Command to_loop_command(const ClientCommand& c) {
  loop::Command out;
  out.command_id = c.command_id;
  out.client_slot = c.client_slot;
  out.p_W = {c.p_W.x(), c.p_W.y(), c.p_W.z()};
  out.q_W = {c.q_W.w(), c.q_W.x(), c.q_W.y(), c.q_W.z()};
  switch (c.kind) {
    case CommandKind::kSetWristPose: out.type = loop::CommandType::kWristPose; break;
    case CommandKind::kSetObjectPose:
      out.type = loop::CommandType::kObjectPose;
      out.target = static_cast<uint32_t>(c.object_index);
      break;
    case CommandKind::kCalibrationStep: out.type = loop::CommandType::kCalibrationStep; break;
    case CommandKind::kReset:
    case CommandKind::kReloadScene: out.type = loop::CommandType::kNone; break;
  }
  return out;
}

}  // namespace

ValidationContext validation_from_scene(const scene::SceneSpec& spec) {
  ValidationContext v;
  v.hand_id = spec.hand.side == HandSide::kLeft ? "left" : "right";
  for (const scene::Entity& e : spec.entities) {
    v.object_names.push_back(e.name);
    v.object_movable.push_back(e.body.type == scene::BodyType::kKinematic);
  }
  return v;
}

PublishConfig publish_config_from_scene(const scene::SceneSpec& spec) {
  const scene::DdsSpec& dds = spec.outputs.dds;
  PublishConfig c;
  c.enabled = dds.enabled;
  c.domain_id = dds.domain_id;
  dds.topic_rates_hz.check_keys({"hand_state", "scene_state", "ros"}, "outputs.dds.topic_rates_hz");
  for (const auto& [key, param] : dds.topic_rates_hz.entries) {
    const double value = param.value;
    double* rate = key == "hand_state" ? &c.hand_state_hz
                   : key == "scene_state" ? &c.scene_state_hz
                   : key == "ros" ? &c.ros_hz
                                  : nullptr;
    if (!(value > 0.0))
      throw InputError(param.where, "outputs.dds.topic_rates_hz." + key + ": expected a rate > 0 Hz");
    *rate = std::min(value, spec.loop.rate_hz);  // one sample per tick at most
  }
  return c;
}

DdsSink::DdsSink(const loop::Model& /*m*/, PublishConfig config, ValidationContext validation)
    : commands_(64),
      applied_(64),
      snapshot_(std::make_unique<Snapshot>()),
      publisher_(std::move(config), std::move(validation), [this](const ClientCommand& c) { return enqueue(c); },
                 [this](CommandApplied& a) { return poll_applied(a); }) {}

DdsSink::~DdsSink() { stop(); }

bool DdsSink::enqueue(const ClientCommand& c) { return commands_.try_push(to_loop_command(c)); }

bool DdsSink::poll_applied(CommandApplied& out) { return applied_.try_pop(out); }

void DdsSink::on_tick(const loop::Model& /*m*/, const loop::Data& d) noexcept {
  // commands the loop took this tick: acknowledge them
  for (int i = 0; i < d.command_count; ++i) {
    const loop::Command& c = d.commands[static_cast<size_t>(i)];
    if (c.client_slot < 0) continue;
    CommandApplied a;
    a.command_id = c.command_id;
    a.client_slot = c.client_slot;
    a.tick = d.tick;
    (void)applied_.try_push(a);  // full: the ack is lost, the command was still applied
  }

  HandSnapshot& h = snapshot_->hand;
  h.tick = d.tick;
  h.time_s = d.t_s;
  h.stamp_ns = wall_clock_ns();
  // stages that have not run leave their parts at the "not tracked" defaults
  h.device_valid = d.servo_valid;
  for (int dev = 0; dev < device::kMaxDevices; ++dev)
    for (int s = 0; s < device::kServosPerDevice; ++s)
      h.servo_pulse_us[static_cast<size_t>(dev * device::kServosPerDevice + s)] =
          dev < d.servo.device_count ? d.servo.pulse_us[static_cast<size_t>(dev)][static_cast<size_t>(s)] : 0;
  h.tick_mean_us = d.timing.duration_us;  // this tick's duration; the run summary has the statistics
  h.tick_max_us = d.timing.duration_us;
  SceneSnapshot& sc = snapshot_->scene;
  sc.tick = d.tick;
  sc.time_s = d.t_s;
  publisher_.offer(*snapshot_);
}

}  // namespace hapticd::publish
