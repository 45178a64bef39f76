#include "engine/publish/dds_sink.h"

#include <time.h>

#include <algorithm>
#include <iterator>

#include "engine/contact/contact_world.h"
#include "engine/core/error.h"
#include "engine/hand/hand_model.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"
#include "engine/scene/mesh.h"
#include "engine/scene/spec.h"

namespace hapticd::publish {
namespace {

int64_t wall_clock_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);  // vDSO: no system call
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

// first_named_material: where the scene's `materials:` begin in the render model's table (render::Compiled)
// scene_entities: where the spawn slots begin in the entity numbering (loop/command.h)
loop::Command to_loop_command(const ClientCommand& c, int first_named_material, int scene_entities) {
  loop::Command out;
  out.command_id = c.command_id;
  out.client_slot = c.client_slot;
  out.p_W = {c.p_W.x(), c.p_W.y(), c.p_W.z()};
  out.q_W = {c.q_W.w(), c.q_W.x(), c.q_W.y(), c.q_W.z()};
  out.hand = static_cast<uint8_t>(c.hand_index);
  switch (c.kind) {
    case CommandKind::kSetWristPose:
      out.type = loop::CommandType::kWristPose;
      break;
    case CommandKind::kSetObjectPose:
      out.type = loop::CommandType::kObjectPose;
      out.target = static_cast<uint32_t>(c.object_index);
      break;
    case CommandKind::kCalibrationStep:
      out.type = loop::CommandType::kCalibrationStep;
      break;
    case CommandKind::kSetMaterial:
      out.type = loop::CommandType::kSetMaterial;
      out.target = static_cast<uint32_t>(c.object_index);
      out.material = static_cast<uint32_t>(first_named_material + c.material_index);
      break;
    case CommandKind::kSpawnEntity:
      out.type = loop::CommandType::kSpawnEntity;
      out.target = static_cast<uint32_t>(c.object_index - scene_entities);  // the spawn slot
      out.material = static_cast<uint32_t>(first_named_material + c.material_index);
      out.shape = static_cast<uint8_t>(c.shape);
      out.kinematic = c.kinematic;
      out.size_m = c.size_m;
      out.name = c.name;
      out.mesh = c.mesh;
      break;
    case CommandKind::kRemoveEntity:
      out.type = loop::CommandType::kRemoveEntity;
      out.target = static_cast<uint32_t>(c.object_index);
      break;
    case CommandKind::kReset:
    case CommandKind::kReloadScene:
      out.type = loop::CommandType::kNone;
      break;
  }
  return out;
}

constexpr size_t kCommandQueueSize = 64;   // validated commands waiting for the loop
constexpr size_t kAppliedQueueSize = 128;  // acknowledgements waiting for the publisher (>= commands in flight)

}  // namespace

ValidationContext validation_from_scene(const scene::SceneSpec& spec) {
  ValidationContext v;
  v.hand_id = hand_id(spec.hand.side);
  if (!spec.more_hands.empty()) v.other_hand_id = hand_id(spec.more_hands.front().hand.side);
  for (const scene::Entity& e : spec.entities) {
    v.object_names.push_back(e.name);
    v.object_movable.push_back(e.body.type == scene::BodyType::kKinematic);
    v.object_touchable.push_back(e.collider.has_value());
  }
  v.scene_entities = static_cast<int>(spec.entities.size());
  v.object_names.resize(v.object_names.size() + static_cast<size_t>(spec.loop.spawn_slots));  // free: ""
  v.object_movable.resize(v.object_names.size(), false);
  v.object_touchable.resize(v.object_names.size(), false);
  for (const auto& entry : spec.materials) v.material_names.push_back(entry.first);
  return v;
}

PublishConfig publish_config_from_scene(const scene::SceneSpec& spec) {
  const scene::DdsSpec& dds = spec.outputs.dds;
  PublishConfig c;
  c.enabled = dds.enabled;
  c.domain_id = dds.domain_id;
  dds.topic_rates_hz.check_keys({"hand_state", "scene_state", "ros"}, "outputs.dds.rates");
  for (const auto& [key, param] : dds.topic_rates_hz.entries) {
    const double value = param.value;
    double* rate = key == "hand_state"    ? &c.hand_state_hz
                   : key == "scene_state" ? &c.scene_state_hz
                   : key == "ros"         ? &c.ros_hz
                                          : nullptr;
    if (!(value > 0.0)) throw InputError(param.where, "outputs.dds.rates." + key + ": expected a rate > 0 Hz");
    *rate = std::min(value, spec.loop.rate_hz);  // one sample per tick at most
  }
  dds.publish.check_keys(
      {"participant_lease_s", "liveliness_lease_s", "deadline_s", "command_rate_hz", "command_burst"},
      "outputs.dds.publish");
  c.participant_lease_s = dds.publish.get("participant_lease_s", c.participant_lease_s);
  c.liveliness_lease_s = dds.publish.get("liveliness_lease_s", c.liveliness_lease_s);
  c.deadline_s = dds.publish.get("deadline_s", c.deadline_s);
  c.command_rate_hz = dds.publish.get("command_rate_hz", c.command_rate_hz);
  c.command_burst = dds.publish.get("command_burst", c.command_burst);
  if (const auto it = dds.publish.entries.find("command_burst");
      it != dds.publish.entries.end() && c.command_burst < 1.0)
    throw InputError(it->second.where, "outputs.dds.publish.command_burst: expected at least 1 command");
  return c;
}

DdsSink::DdsSink(const loop::Model& m, PublishConfig config, ValidationContext validation)
    : commands_(kCommandQueueSize),
      applied_(kAppliedQueueSize),
      first_named_material_(m.render.first_named_material),
      scene_entities_(static_cast<int>(m.render.collider_of_entity.size())),
      scene_dir_(std::filesystem::path(m.scene_path).parent_path()),
      material_names_(m.render.material_names),
      snapshot_(std::make_unique<Snapshot>()),
      publisher_(
          config, with_prepare(std::move(validation)), [this](const ClientCommand& c) { return enqueue(c); },
          [this](CommandApplied& a) { return poll_applied(a); }) {
  for (int j = 0; j < std::min<int>(hand::kNumJoints, kMaxJoints); ++j)
    joint_name_text_.emplace_back(hand::joint_name(j));
  for (const std::string& n : joint_name_text_) joint_names_.push_back(n.c_str());
  for (HandSnapshot& h : snapshot_->hands) {
    h.joint_count = static_cast<int>(joint_names_.size());
    h.joint_names = joint_names_.data();
  }
  snapshot_->hands[0].side = m.hand.side;
  snapshot_->hands[0].sensor_count = m.fusion.sensor_count;
}

DdsSink::~DdsSink() {
  stop();
  // meshes still in flight (the run ended before the loop took a spawn, or before its answer was read)
  loop::Command c;
  while (commands_.try_pop(c)) contact::PreparedMeshDeleter{}(c.mesh);
  CommandApplied a;
  while (applied_.try_pop(a)) contact::PreparedMeshDeleter{}(a.mesh);
}

ValidationContext DdsSink::with_prepare(ValidationContext v) {
  v.prepare = [this](ClientCommand& c) { return prepare(c); };
  return v;
}

std::string DdsSink::prepare(ClientCommand& c) const {
  if (c.kind != CommandKind::kSpawnEntity || c.shape != SpawnShape::kMesh) return "";
  const std::string path = (scene_dir_ / c.mesh_file).string();
  try {
    c.mesh = contact::prepare_mesh(scene::load_mesh(path, c.size_m[0])).release();
  } catch (const InputError& e) {
    return std::string("mesh: ") + e.what();
  }
  return "";
}

bool DdsSink::enqueue(const ClientCommand& c) {
  if (queued_ - acked_ >= kAppliedQueueSize ||
      !commands_.try_push(to_loop_command(c, first_named_material_, scene_entities_))) {
    contact::PreparedMeshDeleter{}(c.mesh);  // a mesh it carried goes no further
    return false;
  }
  ++queued_;
  return true;
}

bool DdsSink::poll_applied(CommandApplied& out) {
  if (!applied_.try_pop(out)) return false;
  ++acked_;
  return true;
}

namespace {
void copy_name(const std::string& name, std::array<char, 64>& out) noexcept {
  const size_t n = std::min(name.size(), out.size() - 1);
  std::copy_n(name.data(), n, out.data());
  out[n] = '\0';
}

PoseSnapshot pose_snapshot(const Pose& X) {
  PoseSnapshot p;
  p.p_W = X.translation();
  p.q_W = Quat(X.rotation());
  return p;
}
}  // namespace

// Each hand's on_tick fills its part of the snapshot; the first hand's answers the commands (they were
// applied in its Data) and fills the scene (the world is the hands' one); the last hand's offers it.
void DdsSink::on_tick(const loop::Model& m, const loop::Data& d) noexcept {
  if (d.hand_index < 0 || d.hand_index >= kMaxPublishedHands) return;
  snapshot_->hand_count = std::min(d.hand_count, kMaxPublishedHands);
  if (d.hand_index == 0) acknowledge_commands(m, d);
  fill_hand(m, d, snapshot_->hands[static_cast<size_t>(d.hand_index)]);
  if (d.hand_index == 0) fill_scene(m, d);
  queue_events(d);
  if (d.hand_index + 1 >= snapshot_->hand_count) publisher_.offer(*snapshot_);
}

// The commands the loop took this tick, acknowledged (applied, or refused by the world)
void DdsSink::acknowledge_commands(const loop::Model& m, const loop::Data& d) noexcept {
  for (int i = 0; i < d.command_count; ++i) {
    const loop::Command& c = d.commands[static_cast<size_t>(i)];
    if (c.client_slot < 0) continue;
    CommandApplied a;
    a.command_id = c.command_id;
    a.client_slot = c.client_slot;
    a.tick = d.tick;
    if (d.command_refused[static_cast<size_t>(i)]) {
      a.ok = false;
      static constexpr char kRefused[] = "not applied: the world refused it (the entity is gone or cannot do that)";
      static_assert(sizeof(kRefused) <= sizeof(a.reason));
      std::copy(std::begin(kRefused), std::end(kRefused), a.reason.begin());
    } else if (c.type == loop::CommandType::kWristPose && !m.tracker.enabled) {
      static constexpr char kPositionOnly[] = "applied: position only (the scene has no hand.tracker)";
      static_assert(sizeof(kPositionOnly) <= sizeof(a.reason));
      std::copy(std::begin(kPositionOnly), std::end(kPositionOnly), a.reason.begin());
    }
    a.mesh = d.command_returned_mesh[static_cast<size_t>(i)];
    (void)applied_.try_push(a);  // never full: DdsSink::enqueue keeps at most kAppliedQueueSize in flight
  }
}

void DdsSink::fill_hand(const loop::Model& m, const loop::Data& d, HandSnapshot& h) noexcept {
  h.side = m.hand.side;
  h.sensor_count = m.fusion.sensor_count;
  h.tick = d.tick;
  h.time_s = d.t_s;
  h.stamp_ns = wall_clock_ns();
  // hand: stages that have not run leave their parts at the "not tracked" defaults
  h.hand_valid = d.hand_valid;
  if (d.hand_valid) {
    h.palm = pose_snapshot(d.hand.pose.X_WP);
    for (int j = 0; j < h.joint_count; ++j)
      h.joint_angles_rad[static_cast<size_t>(j)] = d.hand.q.rad[static_cast<size_t>(j)];
    for (int x = 0; x < kOpenXrJointCount; ++x) {
      h.openxr_pose[static_cast<size_t>(x)] = pose_snapshot(d.hand.pose.X_W_xr[static_cast<size_t>(x)]);
      h.openxr_radius_m[static_cast<size_t>(x)] = d.hand.pose.xr_radius_m[static_cast<size_t>(x)];
    }
  }
  for (int s = 0; s < h.sensor_count && s < kMaxSensors; ++s) {
    const fusion::SensorFusionData& in = d.fusion.sensors[static_cast<size_t>(s)];
    SensorSnapshot& out = h.sensors[static_cast<size_t>(s)];
    out.raw_status =
        d.glove_frame_count > 0
            ? d.glove_frames[static_cast<size_t>(d.glove_frame_count - 1)].sensors[static_cast<size_t>(s)].status
            : out.raw_status;
    out.mag_disturbed = (in.status.flags & fusion::kMagDisturbed) != 0;
    out.at_rest = (in.status.flags & fusion::kRest) != 0;
    out.gyro_bias_rad_s = in.status.gyr_bias_rad_s;
  }
  // contact and force
  h.contact_valid = true;
  for (int f = 0; f < kNumFingers; ++f) {
    const render::FingerInput& in = d.render.in[static_cast<size_t>(f)];
    const render::FingerOutput& out = d.render.out[static_cast<size_t>(f)];
    FingertipSnapshot& t = h.fingertips[static_cast<size_t>(f)];
    t.p_W_tracked = in.p_W_tip;
    t.p_W_proxy = out.p_W_proxy;
    t.in_contact = out.contact;
    t.depth_m = out.depth_m;
    t.f_W_n = out.f_W;
    t.f_F_n = Vec3::Zero();
  }
  // what the devices were told: the rule of the recording's `neutral` column (engine/loop/columns.cpp):
  // neutral while safety holds it, else the device stage's command (itself neutral on a bad force), else
  // nothing was sent and they keep the last command
  const loop::SafetyData& safety = d.safety;
  h.devices_neutral = safety.hold_neutral || (d.servo_valid ? d.servo.neutral : safety.at_neutral);
  h.devices_latched = safety.latched;
  h.safety_faults = safety.faults;
  h.device_force_n.fill(0.0);
  for (int k = 0; k < m.device.count; ++k) {
    const auto f = static_cast<size_t>(m.device.params[static_cast<size_t>(k)].finger);
    h.fingertips[f].f_F_n = d.device.f_F_N[static_cast<size_t>(k)];
    if (!h.devices_neutral) h.device_force_n[f] = d.device.f_normal_N[static_cast<size_t>(k)];
  }
  // devices
  h.device_valid = d.servo_valid;
  for (int dev = 0; dev < device::kMaxDevices; ++dev)
    for (int s = 0; s < device::kServosPerDevice; ++s)
      h.servo_pulse_us[static_cast<size_t>(dev * device::kServosPerDevice + s)] =
          dev < d.servo.device_count ? d.servo.pulse_us[static_cast<size_t>(dev)][static_cast<size_t>(s)] : 0;
  h.tick_mean_us = d.timing.duration_us;  // this tick's duration; the run summary has the statistics
  h.tick_max_us = d.timing.duration_us;
  h.glove_health = d.glove_health;
  h.device_health = d.device_health;
}

void DdsSink::fill_scene(const loop::Model& m, const loop::Data& d) noexcept {
  SceneSnapshot& sc = snapshot_->scene;
  sc.tick = d.tick;
  sc.time_s = d.t_s;
  // every active collider (the scene's entities that have one, then the spawned ones), names copied
  sc.object_count = 0;
  const contact::ContactWorld* world = d.render.world.get();
  for (int collider = 0; world != nullptr && collider < world->num_colliders() && sc.object_count < kMaxObjects;
       ++collider) {
    if (!world->active(collider)) continue;
    ObjectSnapshot& o = sc.objects[static_cast<size_t>(sc.object_count++)];
    if (collider < world->first_spawn_slot()) {
      o.name = world->name(collider).c_str();
      o.spawned_name[0] = '\0';
    } else {
      o.name = nullptr;
      copy_name(world->name(collider), o.spawned_name);
    }
    const Pose X_WC = world->pose(collider);
    o.pose = pose_snapshot(X_WC);
    o.v_W = world->velocity_at(collider, X_WC.translation());
    const auto material = static_cast<size_t>(world->material(collider));
    o.material = material < material_names_.size() ? material_names_[material].c_str() : "";
  }
  // then the scene's pure frames (entities without a collider): where the scene put them
  for (const auto& [name, X_WE] : m.render.frames) {
    if (sc.object_count >= kMaxObjects) break;
    ObjectSnapshot& o = sc.objects[static_cast<size_t>(sc.object_count++)];
    o.name = name.c_str();
    o.spawned_name[0] = '\0';
    o.pose = pose_snapshot(X_WE);
    o.v_W.setZero();
    o.material = "";
  }
}

// This tick's contact and grasp events of the hand, queued before the snapshot so the publisher writes
// them first.
void DdsSink::queue_events(const loop::Data& d) noexcept {
  if (!d.render.world) return;
  const HandSnapshot& h = snapshot_->hands[static_cast<size_t>(d.hand_index)];
  for (int i = 0; i < d.render.events.count; ++i) {
    const render::ContactEvent& ev = d.render.events.events[static_cast<size_t>(i)];
    EventSnapshot e;
    e.tick = h.tick;
    e.time_s = h.time_s;
    e.stamp_ns = h.stamp_ns;
    e.kind = static_cast<uint8_t>(ev.kind);
    e.finger = ev.finger;
    e.other_finger = ev.other_finger;
    e.hand = static_cast<uint8_t>(d.hand_index);
    copy_name(d.render.world->name(ev.collider), e.entity);
    publisher_.offer_event(e);
  }
}

}  // namespace hapticd::publish
