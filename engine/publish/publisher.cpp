#include "engine/publish/publisher.h"

#include "engine/contact/contact_world.h"

#include <dds/dds.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "engine/core/error.h"
#include "engine/hand/kinematics.h"
#include "geometry_msgs/msg/Geometry.h"
#include "hapticd/HandState.h"
#include "sensor_msgs/msg/JointState.h"
#include "tf2_msgs/msg/TFMessage.h"

namespace hapticd::publish {

namespace {

// Checks a Cyclone return value at once, the way Cyclone's own examples do.
dds_entity_t check(dds_entity_t e, const char* what) {
  if (e < 0) throw RuntimeFailure(std::string("DDS: ") + what + " failed: " + dds_strretcode(-e));
  return e;
}

// Copies src into a bounded IDL string (cap bytes with the NUL), cutting at a UTF-8 character boundary.
void copy_bounded(char* dst, size_t cap, const char* src) {
  size_t n = strnlen(src, cap - 1);
  if (src[n] != '\0')
    while (n > 0 && (static_cast<unsigned char>(src[n]) & 0xC0U) == 0x80U) --n;  // src[n] continues a character
  std::memcpy(dst, src, n);
  dst[n] = '\0';
}

// [x y z qw qx qy qz], the flat pose layout of the IDL
void put_pose(const PoseSnapshot& in, double* out) {
  out[0] = in.p_W.x();
  out[1] = in.p_W.y();
  out[2] = in.p_W.z();
  out[3] = in.q_W.w();
  out[4] = in.q_W.x();
  out[5] = in.q_W.y();
  out[6] = in.q_W.z();
}

// The child's pose in its parent's frame, X_PC = X_WP^-1 · X_WC: what a tf parent -> child transform carries.
void put_tf(const PoseSnapshot& X_WP, const PoseSnapshot& X_WC, geometry_msgs_msg_dds__Transform_& out) {
  const Quat q_PW = X_WP.q_W.inverse();
  const Vec3 p_PC = q_PW * (X_WC.p_W - X_WP.p_W);
  const Quat q_PC = q_PW * X_WC.q_W;
  out.translation = {p_PC.x(), p_PC.y(), p_PC.z()};
  out.rotation = {q_PC.x(), q_PC.y(), q_PC.z(), q_PC.w()};  // ROS order: x y z w
}

void put_vec(const Vec3& in, double* out) {
  out[0] = in.x();
  out[1] = in.y();
  out[2] = in.z();
}

builtin_interfaces_msg_dds__Time_ ros_time(int64_t stamp_ns) {
  return {static_cast<int32_t>(stamp_ns / DDS_NSECS_IN_SEC), static_cast<uint32_t>(stamp_ns % DDS_NSECS_IN_SEC)};
}

int resolve_domain(int configured) {
  if (configured >= 0) return configured;
  if (const char* env = std::getenv("ROS_DOMAIN_ID"); env != nullptr && *env != '\0') return std::atoi(env);
  return -1;
}

}  // namespace

// The hand model's joints (hand::joint_name): a two-hand joint_states names them with the hand's prefix.
constexpr int kNamedJoints = std::min(hand::kNumJoints, kMaxJoints);

// Every DDS entity and every preallocated sample buffer, created in start() off the real-time thread.
struct Publisher::Dds {
  dds_entity_t participant = 0;
  dds_entity_t hand_writer = 0, scene_writer = 0, status_writer = 0, command_reader = 0;
  dds_entity_t tf_writer = 0, joint_writer = 0, events_writer = 0;
  // per hand, per finger: rt/hapticd/<finger>/wrench (one hand), rt/hapticd/<hand>/<finger>/wrench (two)
  std::array<std::array<dds_entity_t, kNumFingers>, kMaxPublishedHands> wrench_writers{};

  hapticd_HandState hand{};
  std::array<char*, kMaxJoints> joint_name_ptrs{};  // hand_state: the snapshot's names
  std::array<double, kMaxJoints> joint_angle_buf{};
  std::array<uint8_t, kMaxSensors> sensor_status_buf{};
  std::array<bool, kMaxSensors> mag_disturbed_buf{};
  std::array<bool, kMaxSensors> at_rest_buf{};
  std::array<double, 3 * kMaxSensors> gyro_bias_buf{};

  hapticd_SceneState scene{};
  std::array<hapticd_ObjectPose, kMaxObjects> object_buf{};

  tf2_msgs_msg_dds__TFMessage_ tf{};
  // hand h's transforms are tf_buf[h * kOpenXrJointCount ...]; one TFMessage carries every tracked hand's
  std::array<geometry_msgs_msg_dds__TransformStamped_, kOpenXrJointCount * kMaxPublishedHands> tf_buf{};
  std::vector<std::string> tf_child_names;         // built once; the samples point into them
  std::array<int, kOpenXrJointCount> tf_parent{};  // hand::xr_parent_joint: -1 for world
  sensor_msgs_msg_dds__JointState_ joints{};
  // joint_states: one hand's names as hand_state's; two hands' in one message, each name prefixed by its
  // hand ("left_index_proximal_flexion"), so that every name in the message is unique
  std::array<char*, kMaxJoints * kMaxPublishedHands> joint_state_name_ptrs{};
  std::vector<std::string> joint_state_names;  // two hands: the prefixed names (built once)
  std::array<double, kMaxJoints * kMaxPublishedHands> joint_pos_buf{};
  std::array<geometry_msgs_msg_dds__WrenchStamped_, kNumFingers> wrench{};
  char world_frame[8] = "world";

  ~Dds() {
    if (participant > 0) dds_delete(participant);  // deletes all children
  }
};

Publisher::Publisher(PublishConfig config, ValidationContext validation, CommandEnqueue enqueue, AppliedPoll applied)
    : config_(config), validation_(std::move(validation)), enqueue_(std::move(enqueue)), applied_(std::move(applied)) {
  hand_ids_.push_back(validation_.hand_id);
  if (!validation_.other_hand_id.empty()) hand_ids_.push_back(validation_.other_hand_id);
  char text[160];
  std::snprintf(text, sizeof text,
                "dropped: rate limit of %g commands/s per client (burst %g) exceeded; send it again later with a new "
                "command_id",
                config_.command_rate_hz, config_.command_burst);
  rate_limit_reason_ = text;
}

Publisher::~Publisher() { stop(); }

void Publisher::start() {
  auto dds = std::make_unique<Dds>();
  const int domain = resolve_domain(config_.domain_id);
  dds_qos_t* pq = dds_create_qos();
  dds_qset_liveliness(pq, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(config_.participant_lease_s));  // Cyclone's own lease
  dds->participant =
      dds_create_participant(domain < 0 ? DDS_DOMAIN_DEFAULT : static_cast<dds_domainid_t>(domain), pq, nullptr);
  dds_delete_qos(pq);
  check(dds->participant, "create participant (check CYCLONEDDS_URI)");
  const dds_entity_t pp = dds->participant;

  // hand state: high rate, best effort, newest only; deadline and liveliness let clients detect a dead server
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_deadline(q, DDS_SECS(config_.deadline_s));
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(config_.liveliness_lease_s));
  dds_entity_t topic =
      check(dds_create_topic(pp, &hapticd_HandState_desc, kHandStateTopic, q, nullptr), "create hand_state topic");
  dds->hand_writer = check(dds_create_writer(pp, topic, q, nullptr), "create hand_state writer");
  topic =
      check(dds_create_topic(pp, &hapticd_SceneState_desc, kSceneStateTopic, q, nullptr), "create scene_state topic");
  dds->scene_writer = check(dds_create_writer(pp, topic, q, nullptr), "create scene_state writer");
  dds_delete_qos(q);

  // ROS-facing topics: reliable (rviz2 and tf2 ask for it) with a short blocking time
  q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 10);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  topic = check(dds_create_topic(pp, &tf2_msgs_msg_dds__TFMessage__desc, kTfTopic, q, nullptr), "create rt/tf topic");
  dds->tf_writer = check(dds_create_writer(pp, topic, q, nullptr), "create rt/tf writer");
  topic = check(dds_create_topic(pp, &sensor_msgs_msg_dds__JointState__desc, kJointStatesTopic, q, nullptr),
                "create joint_states topic");
  dds->joint_writer = check(dds_create_writer(pp, topic, q, nullptr), "create joint_states writer");
  for (size_t h = 0; h < hand_ids_.size(); ++h) {
    const std::string prefix = "rt/hapticd/" + (hand_ids_.size() > 1 ? hand_ids_[h] + "/" : std::string());
    for (int f = 0; f < kNumFingers; ++f) {
      const std::string name = prefix + std::string(kFingerNames[static_cast<size_t>(f)]) + "/wrench";
      topic = check(dds_create_topic(pp, &geometry_msgs_msg_dds__WrenchStamped__desc, name.c_str(), q, nullptr),
                    "create wrench topic");
      dds->wrench_writers[h][static_cast<size_t>(f)] =
          check(dds_create_writer(pp, topic, q, nullptr), "create wrench writer");
    }
  }
  dds_delete_qos(q);

  // contact and grasp events: reliable, and transient-local so that a client joining late gets the last ones
  q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, kEventHistory);
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  topic = check(dds_create_topic(pp, &hapticd_ContactEvent_desc, kEventsTopic, q, nullptr), "create events topic");
  dds->events_writer = check(dds_create_writer(pp, topic, q, nullptr), "create events writer");
  dds_delete_qos(q);

  // commands in, statuses out: reliable, keep all (a keep-last reader overwrote commands in a flood, which
  // then got no status). At the resource limits the reader refuses a sample and the client's writer
  // sends it again later (reliable flow control): nothing is lost, the client slows down.
  q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(q, kCommandSamplesMax, DDS_LENGTH_UNLIMITED, kCommandSamplesMax);
  topic = check(dds_create_topic(pp, &hapticd_Command_desc, kCommandTopic, q, nullptr), "create command topic");
  dds->command_reader = check(dds_create_reader(pp, topic, q, nullptr), "create command reader");
  topic = check(dds_create_topic(pp, &hapticd_CommandStatus_desc, kCommandStatusTopic, q, nullptr),
                "create command_status topic");
  dds->status_writer = check(dds_create_writer(pp, topic, q, nullptr), "create command_status writer");
  dds_delete_qos(q);

  // preallocated samples: sequences point at our own buffers (_release = false)
  dds->hand.joint_names = {kMaxJoints, 0, dds->joint_name_ptrs.data(), false};
  dds->hand.joint_angles_rad = {kMaxJoints, 0, dds->joint_angle_buf.data(), false};
  dds->hand.sensor_status = {kMaxSensors, 0, dds->sensor_status_buf.data(), false};
  dds->hand.mag_disturbed = {kMaxSensors, 0, dds->mag_disturbed_buf.data(), false};
  dds->hand.at_rest = {kMaxSensors, 0, dds->at_rest_buf.data(), false};
  dds->hand.gyro_bias_rad_s = {3 * kMaxSensors, 0, dds->gyro_bias_buf.data(), false};
  dds->scene.objects = {kMaxObjects, 0, dds->object_buf.data(), false};
  // tf: chains along each hand's bones, world -> <hand>_palm -> <hand>_<openxr joint> (hand::xr_parent_joint)
  dds->tf_child_names.reserve(hand_ids_.size() * kOpenXrJointCount);  // the samples point into them
  for (const std::string& id : hand_ids_)
    for (int j = 0; j < kOpenXrJointCount; ++j)
      dds->tf_child_names.push_back(id + "_" + std::string(hand::xr_joint_name(j)));
  for (size_t i = 0; i < dds->tf_child_names.size(); ++i) {
    const size_t first = i - i % kOpenXrJointCount;  // this hand's first transform
    const int parent = hand::xr_parent_joint(static_cast<int>(i % kOpenXrJointCount));
    dds->tf_parent[i % kOpenXrJointCount] = parent;
    dds->tf_buf[i].header.frame_id =
        parent < 0 ? dds->world_frame : dds->tf_child_names[first + static_cast<size_t>(parent)].data();
    dds->tf_buf[i].child_frame_id = dds->tf_child_names[i].data();
  }
  dds->tf.transforms = {static_cast<uint32_t>(dds->tf_buf.size()), 0, dds->tf_buf.data(), false};
  if (hand_ids_.size() > 1) {  // hand h's joint j is joint_state_names[h * kNamedJoints + j]
    dds->joint_state_names.reserve(hand_ids_.size() * static_cast<size_t>(kNamedJoints));
    for (const std::string& id : hand_ids_)
      for (int j = 0; j < kNamedJoints; ++j)
        dds->joint_state_names.push_back(id + "_" + std::string(hand::joint_name(j)));
  }
  dds->joints.name = {static_cast<uint32_t>(dds->joint_state_name_ptrs.size()), 0, dds->joint_state_name_ptrs.data(),
                      false};
  dds->joints.position = {static_cast<uint32_t>(dds->joint_pos_buf.size()), 0, dds->joint_pos_buf.data(), false};
  dds->joints.velocity = {0, 0, nullptr, false};
  dds->joints.effort = {0, 0, nullptr, false};
  dds->joints.header.frame_id = dds->world_frame;
  for (auto& w : dds->wrench) w.header.frame_id = dds->world_frame;

  dds_ = std::move(dds);
  stop_.store(false);
  thread_ = std::thread([this] { run(); });
}

void Publisher::stop() noexcept {
  if (!thread_.joinable()) return;
  stop_.store(true);
  latest_.wake();
  thread_.join();
  write_events();  // the last ticks' events
  // readers see every hand's hand_state NOT_ALIVE_DISPOSED at once (not just liveliness lost), the
  // statuses unregistered
  for (const std::string& id : hand_ids_) {
    copy_bounded(dds_->hand.hand_id, sizeof(dds_->hand.hand_id), id.c_str());
    count_write(dds_dispose(dds_->hand_writer, &dds_->hand));
    count_write(dds_unregister_instance(dds_->hand_writer, &dds_->hand));
  }
  for (const Client& c : clients_) {
    hapticd_CommandStatus st{};
    copy_bounded(st.client_id, sizeof(st.client_id), c.id.c_str());
    count_write(dds_unregister_instance(dds_->status_writer, &st));
  }
  dds_.reset();  // deletes the participant: the writers go, clients see liveliness lost
}

PublisherStats Publisher::stats() const {
  PublisherStats s;
  s.hand_samples = hand_samples_.load();
  s.scene_samples = scene_samples_.load();
  s.ros_samples = ros_samples_.load();
  s.commands_received = commands_received_.load();
  s.commands_rejected = commands_rejected_.load();
  s.commands_queued = commands_queued_.load();
  s.commands_duplicate = commands_duplicate_.load();
  s.commands_rate_limited = commands_rate_limited_.load();
  s.statuses_sent = statuses_sent_.load();
  s.write_errors = write_errors_.load();
  s.events_sent = events_sent_.load();
  s.events_dropped = events_dropped_.load();
  return s;
}

// The publisher thread: wakes on each new snapshot (or on stop), writes what is due, serves commands.
void Publisher::run() noexcept {
  auto snap = std::make_unique<Snapshot>();
  uint32_t seen = latest_.version();
  RateGate hand_gate{1.0 / config_.hand_state_hz}, scene_gate{1.0 / config_.scene_state_hz};
  RateGate ros_gate{1.0 / config_.ros_hz};
  int64_t first_stamp_ns = 0;  // the wall clock's origin for ros_gate (stamps are ns since the epoch)

  while (!stop_.load(std::memory_order_acquire)) {
    seen = latest_.wait_for_change(seen);
    serve_commands();
    write_events();  // the events of the ticks up to this snapshot, queued before it
    if (!latest_.take(*snap)) continue;
    const int hands = std::clamp(snap->hand_count, 1, static_cast<int>(hand_ids_.size()));
    const HandSnapshot& h = snap->hands[0];
    now_s_ = h.time_s;
    if (hand_gate.due(h.time_s))
      for (int i = 0; i < hands; ++i) write_hand(snap->hands[static_cast<size_t>(i)], i);
    if (scene_gate.due(h.time_s)) write_scene(snap->scene);
    double ros_now_s = h.time_s;
    if (config_.ros_on_wall_clock && h.stamp_ns > 0) {
      if (first_stamp_ns == 0) first_stamp_ns = h.stamp_ns;
      ros_now_s = 1e-9 * static_cast<double>(h.stamp_ns - first_stamp_ns);
    }
    if (ros_gate.due(ros_now_s)) write_ros(*snap, hands);
  }
}

void Publisher::count_write(int32_t rc) noexcept {
  if (rc < 0) write_errors_.fetch_add(1, std::memory_order_relaxed);
}

// Points the name sequences of hand_state and joint_states at the snapshot's names: complete, never copied.
void Publisher::set_joint_names(const HandSnapshot& h) noexcept {
  const int nj = std::min(h.joint_count, kMaxJoints);
  for (int j = 0; j < nj; ++j)
    dds_->joint_name_ptrs[static_cast<size_t>(j)] = const_cast<char*>(h.joint_names != nullptr ? h.joint_names[j] : "");
}

void Publisher::write_hand(const HandSnapshot& h, int hand) noexcept {
  hapticd_HandState& s = dds_->hand;
  copy_bounded(s.hand_id, sizeof(s.hand_id), hand_ids_[static_cast<size_t>(hand)].c_str());
  s.tick = h.tick;
  s.time_s = h.time_s;
  s.stamp_ns = h.stamp_ns;
  s.hand_valid = h.hand_valid;
  put_pose(h.palm, s.palm_pose_W);
  const int nj = std::min(h.joint_count, kMaxJoints);
  set_joint_names(h);
  for (int j = 0; j < nj; ++j)
    dds_->joint_angle_buf[static_cast<size_t>(j)] = h.joint_angles_rad[static_cast<size_t>(j)];
  s.joint_names._length = static_cast<uint32_t>(nj);
  s.joint_angles_rad._length = static_cast<uint32_t>(nj);
  for (int i = 0; i < kOpenXrJointCount; ++i) {
    put_pose(h.openxr_pose[static_cast<size_t>(i)], s.openxr_pose_W + 7 * i);
    s.openxr_radius_m[i] = h.openxr_radius_m[static_cast<size_t>(i)];
  }
  s.contact_valid = h.contact_valid;
  for (int f = 0; f < kNumFingers; ++f) {
    const FingertipSnapshot& in = h.fingertips[static_cast<size_t>(f)];
    s.in_contact[f] = in.in_contact;
    put_vec(in.p_W_tracked, s.tip_tracked_W + 3 * f);
    put_vec(in.p_W_proxy, s.tip_proxy_W + 3 * f);
    s.depth_m[f] = in.depth_m;
    put_vec(in.f_W_n, s.force_W_n + 3 * f);
    put_vec(in.f_F_n, s.force_F_n + 3 * f);
  }
  s.device_valid = h.device_valid;
  for (int c = 0; c < kServoChannels; ++c) s.servo_pulse_us[c] = h.servo_pulse_us[static_cast<size_t>(c)];
  const int ns = std::min(h.sensor_count, kMaxSensors);
  for (int i = 0; i < ns; ++i) {
    const SensorSnapshot& in = h.sensors[static_cast<size_t>(i)];
    dds_->sensor_status_buf[static_cast<size_t>(i)] = in.raw_status;
    dds_->mag_disturbed_buf[static_cast<size_t>(i)] = in.mag_disturbed;
    dds_->at_rest_buf[static_cast<size_t>(i)] = in.at_rest;
    put_vec(in.gyro_bias_rad_s, dds_->gyro_bias_buf.data() + 3 * i);
  }
  s.sensor_status._length = s.mag_disturbed._length = s.at_rest._length = static_cast<uint32_t>(ns);
  s.gyro_bias_rad_s._length = static_cast<uint32_t>(3 * ns);
  s.tick_mean_us = h.tick_mean_us;
  s.tick_p99_us = h.tick_p99_us;
  s.tick_max_us = h.tick_max_us;
  s.deadline_misses = h.deadline_misses;
  const glove::GloveHealth& gh = h.glove_health;
  s.glove_connected = gh.connected;
  s.glove_frames_received = gh.frames_received;
  s.glove_frames_dropped = gh.frames_dropped;
  s.glove_frames_corrupt = gh.frames_corrupt;
  s.glove_bytes_discarded = gh.bytes_discarded;
  s.glove_frames_overrun = gh.frames_overrun;
  s.glove_reconnects = gh.reconnects;
  const device::DeviceHealth& dh = h.device_health;
  s.device_connected = dh.connected;
  s.device_commands_dropped = dh.commands_dropped;
  s.device_write_errors = dh.write_errors;
  s.device_reconnects = dh.reconnects;
  s.device_ack_timeouts = dh.ack_timeouts;
  s.device_rx_corrupt = dh.rx_corrupt;
  s.device_board_watchdog_trips = dh.board_watchdog_trips;
  s.devices_neutral = h.devices_neutral;
  s.devices_latched = h.devices_latched;
  s.safety_faults = h.safety_faults;
  for (int f = 0; f < kNumFingers; ++f) s.device_force_n[f] = h.device_force_n[static_cast<size_t>(f)];
  // the tick's wall-clock stamp is the sample's source timestamp: subscribers measure latency from it
  count_write(dds_write_ts(dds_->hand_writer, &s, h.stamp_ns > 0 ? h.stamp_ns : dds_time()));
  hand_samples_.fetch_add(1, std::memory_order_relaxed);
}

void Publisher::write_scene(const SceneSnapshot& sc) noexcept {
  hapticd_SceneState& s = dds_->scene;
  s.tick = sc.tick;
  s.time_s = sc.time_s;
  const int n = std::min(sc.object_count, kMaxObjects);
  for (int i = 0; i < n; ++i) {
    const ObjectSnapshot& in = sc.objects[static_cast<size_t>(i)];
    hapticd_ObjectPose& out = dds_->object_buf[static_cast<size_t>(i)];
    // the publisher's own copy of the snapshot, or the Model's names: written, never freed (no _release)
    out.name = const_cast<char*>(in.spawned_name[0] != '\0' ? in.spawned_name.data()
                                 : in.name != nullptr       ? in.name
                                                            : "");
    put_pose(in.pose, out.pose_W);
    put_vec(in.v_W, out.v_W);
    out.material = const_cast<char*>(in.material != nullptr ? in.material : "");  // as name: never freed
  }
  s.objects._length = static_cast<uint32_t>(n);
  count_write(dds_write(dds_->scene_writer, &s));
  scene_samples_.fetch_add(1, std::memory_order_relaxed);
}

void Publisher::write_ros(const Snapshot& snap, int hands) noexcept {
  const HandSnapshot& first = snap.hands[0];
  const builtin_interfaces_msg_dds__Time_ stamp = ros_time(first.stamp_ns > 0 ? first.stamp_ns : dds_time());
  // one TFMessage with every tracked hand's transforms (a reader keeping only the last message still
  // has both hands); hand h's are tf_buf[h * kOpenXrJointCount ...], so the tracked ones are contiguous
  int first_sent = -1, sent = 0;
  for (int hi = 0; hi < hands; ++hi) {
    const HandSnapshot& h = snap.hands[static_cast<size_t>(hi)];
    if (!h.hand_valid) continue;
    if (first_sent < 0) first_sent = hi;
    ++sent;
    const PoseSnapshot X_WW;  // the world's own pose: identity, the palm's parent
    geometry_msgs_msg_dds__TransformStamped_* tf = dds_->tf_buf.data() + hi * kOpenXrJointCount;
    for (int i = 0; i < kOpenXrJointCount; ++i) {
      auto& t = tf[i];
      const int parent = dds_->tf_parent[static_cast<size_t>(i)];
      t.header.stamp = stamp;
      put_tf(parent < 0 ? X_WW : h.openxr_pose[static_cast<size_t>(parent)], h.openxr_pose[static_cast<size_t>(i)],
             t.transform);
    }
  }
  if (sent > 0) {
    dds_->tf.transforms._buffer = dds_->tf_buf.data() + first_sent * kOpenXrJointCount;
    dds_->tf.transforms._length = static_cast<uint32_t>(sent * kOpenXrJointCount);
    count_write(dds_write(dds_->tf_writer, &dds_->tf));
  }
  // joint_states: one hand's joints under hand_state's names; two hands' in one message, prefixed names
  uint32_t n = 0;
  for (int hi = 0; hi < hands; ++hi) {
    const HandSnapshot& h = snap.hands[static_cast<size_t>(hi)];
    const int nj = std::min(h.joint_count, kMaxJoints);
    for (int j = 0; j < nj; ++j, ++n) {
      const size_t prefixed = static_cast<size_t>(hi * kNamedJoints + j);  // joint_state_names' layout
      if (hands == 1)
        dds_->joint_state_name_ptrs[n] = const_cast<char*>(h.joint_names != nullptr ? h.joint_names[j] : "");
      else if (j < kNamedJoints && prefixed < dds_->joint_state_names.size())
        dds_->joint_state_name_ptrs[n] = dds_->joint_state_names[prefixed].data();
      else
        break;
      dds_->joint_pos_buf[n] = h.joint_angles_rad[static_cast<size_t>(j)];
    }
  }
  dds_->joints.name._length = n;
  dds_->joints.position._length = n;
  dds_->joints.header.stamp = stamp;
  count_write(dds_write(dds_->joint_writer, &dds_->joints));
  for (int hi = 0; hi < hands; ++hi) {
    const HandSnapshot& h = snap.hands[static_cast<size_t>(hi)];
    for (int f = 0; f < kNumFingers; ++f) {
      auto& w = dds_->wrench[static_cast<size_t>(f)];
      const Vec3& fw = h.fingertips[static_cast<size_t>(f)].f_W_n;
      w.header.stamp = stamp;
      w.wrench.force = {fw.x(), fw.y(), fw.z()};
      w.wrench.torque = {0, 0, 0};
      count_write(dds_write(dds_->wrench_writers[static_cast<size_t>(hi)][static_cast<size_t>(f)], &w));
    }
  }
  ros_samples_.fetch_add(1, std::memory_order_relaxed);
}

void Publisher::write_events() noexcept {
  static constexpr hapticd_ContactEventKind kKinds[] = {hapticd_CONTACT_BEGAN, hapticd_CONTACT_BEGAN,
                                                        hapticd_CONTACT_ENDED, hapticd_GRASP_BEGAN,
                                                        hapticd_GRASP_ENDED};  // by render::ContactEventKind (1-based)
  EventSnapshot e;
  while (events_.try_pop(e)) {
    hapticd_ContactEvent s{};
    copy_bounded(s.hand_id, sizeof(s.hand_id), hand_ids_[e.hand < hand_ids_.size() ? e.hand : 0].c_str());
    s.tick = e.tick;
    s.time_s = e.time_s;
    s.stamp_ns = e.stamp_ns;
    s.kind = kKinds[e.kind < 5 ? e.kind : 0];
    const auto name = [](int f) {
      return f >= 0 && f < kNumFingers ? kFingerNames[static_cast<size_t>(f)].data() : "";
    };
    copy_bounded(s.finger, sizeof(s.finger), name(e.finger));
    copy_bounded(s.other_finger, sizeof(s.other_finger), name(e.other_finger));
    copy_bounded(s.entity, sizeof(s.entity), e.entity.data());
    count_write(dds_write_ts(dds_->events_writer, &s, e.stamp_ns > 0 ? e.stamp_ns : dds_time()));
    events_sent_.fetch_add(1, std::memory_order_relaxed);
  }
}

// Takes every command sample waiting, validates it, queues the valid ones for the loop, answers each.
void Publisher::serve_commands() noexcept {
  constexpr int kBatch = 16;
  void* ptrs[kBatch];
  dds_sample_info_t infos[kBatch];
  for (;;) {
    ptrs[0] = nullptr;  // loaned samples: Cyclone owns the unbounded strings, returned below
    const dds_return_t n = dds_take(dds_->command_reader, ptrs, infos, kBatch, kBatch);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      commands_received_.fetch_add(1, std::memory_order_relaxed);
      const hapticd_Command& c = *static_cast<const hapticd_Command*>(ptrs[i]);
      const int slot = client_slot(c.client_id);
      const uint64_t writer = infos[i].publication_handle;
      if (const CommandLedger::Entry* seen = ledger_.find(writer, slot, c.command_id)) {
        // a resend (the client had no status yet): never queued twice; answered again once it has an answer
        commands_duplicate_.fetch_add(1, std::memory_order_relaxed);
        if (seen->answered) send_status(c.client_id, c.command_id, seen->accepted, seen->reason.data(), seen->tick);
        continue;
      }
      ledger_.remember(writer, slot, c.command_id);
      if (!take_token(slot)) {
        commands_rate_limited_.fetch_add(1, std::memory_order_relaxed);
        commands_rejected_.fetch_add(1, std::memory_order_relaxed);
        ledger_.answer(slot, c.command_id, false, rate_limit_reason_.c_str(), 0);
        send_status(c.client_id, c.command_id, false, rate_limit_reason_.c_str(), 0);
        continue;
      }
      RawCommand raw;
      raw.command_id = c.command_id;
      raw.kind = static_cast<int>(c.kind);
      raw.hand_id = c.hand_id;
      raw.object_name = c.object_name != nullptr ? c.object_name : "";
      for (int k = 0; k < 3; ++k) raw.p[k] = c.pose_W[k];
      for (int k = 0; k < 4; ++k) raw.q_wxyz[k] = c.pose_W[3 + k];
      raw.calibration_step = c.calibration_step;
      raw.material = c.material;
      raw.shape = c.shape;
      for (int k = 0; k < 3; ++k) raw.size[k] = c.size_m[k];
      raw.kinematic = c.kinematic;
      raw.mesh_file = c.mesh_file;
      ClientCommand cmd;
      std::string reason = validate_command(raw, validation_, cmd);
      if (reason.empty() && validation_.prepare) reason = validation_.prepare(cmd);  // a mesh from its file
      if (reason.empty()) {
        cmd.client_slot = slot;
        if (enqueue_ && enqueue_(cmd)) {
          commit_command(cmd, validation_);  // a spawned name is taken, a removed one free, from now on
          commands_queued_.fetch_add(1, std::memory_order_relaxed);
          continue;  // answered when the loop reports it applied
        }
        reason = "the server's command queue is full; try again";
      }
      commands_rejected_.fetch_add(1, std::memory_order_relaxed);
      ledger_.answer(slot, c.command_id, false, reason.c_str(), 0);
      send_status(c.client_id, c.command_id, false, reason.c_str(), 0);
    }
    dds_return_loan(dds_->command_reader, ptrs, n);
  }
  CommandApplied done;
  while (applied_ && applied_(done)) {
    const char* client = done.client_slot >= 0 && done.client_slot < static_cast<int>(clients_.size())
                             ? clients_[static_cast<size_t>(done.client_slot)].id.c_str()
                             : "";
    // applied: "applied", or what the loop said of how (e.g. a wrist pose without hand.tracker)
    const char* reason = done.ok && done.reason[0] == '\0' ? "applied" : done.reason.data();
    contact::PreparedMeshPtr returned(done.mesh);  // freed here, off the loop thread
    ledger_.answer(done.client_slot, done.command_id, done.ok, reason, done.tick);
    send_status(client, done.command_id, done.ok, reason, done.tick);
  }
}

int Publisher::client_slot(const char* client_id) {
  for (size_t i = 0; i < clients_.size(); ++i)
    if (clients_[i].id == client_id) return static_cast<int>(i);
  clients_.push_back({client_id, config_.command_burst, now_s_});
  return static_cast<int>(clients_.size() - 1);
}

bool Publisher::take_token(int slot) noexcept {
  Client& c = clients_[static_cast<size_t>(slot)];
  const double dt_s = std::max(0.0, now_s_ - c.refilled_s);
  c.tokens = std::min(config_.command_burst, c.tokens + dt_s * config_.command_rate_hz);
  c.refilled_s = now_s_;
  if (c.tokens < 1.0) return false;
  c.tokens -= 1.0;
  return true;
}

void Publisher::send_status(const char* client_id, uint32_t command_id, bool accepted, const char* reason,
                            uint64_t tick) noexcept {
  hapticd_CommandStatus st{};
  copy_bounded(st.client_id, sizeof(st.client_id), client_id);
  st.command_id = command_id;
  st.accepted = accepted;
  copy_bounded(st.reason, sizeof(st.reason), reason);
  st.applied_at_tick = tick;
  count_write(dds_write(dds_->status_writer, &st));
  statuses_sent_.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace hapticd::publish
