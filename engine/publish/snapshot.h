// What one tick hands to the DDS publisher: a fixed-size copy of the state clients see.
// Filled by the loop's snapshot stage from Data; no DDS types here so the loop needn't include Cyclone.
// Fields of a stage that has not run keep these defaults ("not tracked"): zeros and *_valid = false.
#pragma once

#include <array>
#include <cstdint>

#include "engine/core/device_driver.h"
#include "engine/core/finger.h"
#include "engine/core/glove_driver.h"
#include "engine/core/glove_frame.h"
#include "engine/core/math.h"

namespace hapticd::publish {

inline constexpr int kMaxJoints = 32;
inline constexpr int kOpenXrJointCount = 26;
inline constexpr int kMaxObjects = 64;        // objects in SceneState; more are not published
inline constexpr int kServoChannels = 15;     // 5 devices x 3 servos
inline constexpr int kMaxPublishedHands = 2;  // a scene's hands (engine/loop/data.h kMaxHands)

// A hand's id on every topic (HandState and ContactEvent hand_id, the tf frame prefix): its side.
inline const char* hand_id(HandSide side) { return side == HandSide::kLeft ? "left" : "right"; }

struct PoseSnapshot {
  Vec3 p_W = Vec3::Zero();
  Quat q_W = Quat::Identity();
};

struct FingertipSnapshot {
  Vec3 p_W_tracked = Vec3::Zero();
  Vec3 p_W_proxy = Vec3::Zero();
  bool in_contact = false;
  double depth_m = 0.0;
  Vec3 f_W_n = Vec3::Zero();
  Vec3 f_F_n = Vec3::Zero();
};

struct SensorSnapshot {
  uint8_t raw_status = 0;
  bool mag_disturbed = false;
  bool at_rest = false;
  Vec3 gyro_bias_rad_s = Vec3::Zero();
};

struct HandSnapshot {
  HandSide side = HandSide::kRight;
  uint64_t tick = 0;
  double time_s = 0.0;
  int64_t stamp_ns = 0;  // wall clock at tick start (ns since the epoch)

  bool hand_valid = false;
  PoseSnapshot palm;  // X_WP
  int joint_count = 0;
  const char* const* joint_names = nullptr;  // static names owned by the hand model, joint_count long
  std::array<double, kMaxJoints> joint_angles_rad{};
  std::array<PoseSnapshot, kOpenXrJointCount> openxr_pose{};
  std::array<double, kOpenXrJointCount> openxr_radius_m{};
  // OpenXR joint j is named hand::xr_joint_name(j) (XR_HAND_JOINT_*_EXT order, lower case).

  bool contact_valid = false;
  std::array<FingertipSnapshot, kNumFingers> fingertips{};

  bool device_valid = false;
  std::array<uint16_t, kServoChannels> servo_pulse_us{};
  // What the devices were told, beside the rendered force above: neutral this tick (watchdog, tracking
  // lost, driver fault, latched), and per finger the force its platform was commanded to press with
  bool devices_neutral = true;
  bool devices_latched = false;
  uint32_t safety_faults = 0;                        // device::DeviceFault bits of this tick
  std::array<double, kNumFingers> device_force_n{};  // 0 when neutral or no device on that finger

  int sensor_count = 0;
  std::array<SensorSnapshot, kMaxSensors> sensors{};

  double tick_mean_us = 0.0, tick_p99_us = 0.0, tick_max_us = 0.0;
  uint64_t deadline_misses = 0;

  glove::GloveHealth glove_health{};     // Data::glove_health (zeros without a glove)
  device::DeviceHealth device_health{};  // Data::device_health, summed over the device drivers
};

struct ObjectSnapshot {
  const char* name = nullptr;           // a scene entity's name, owned by the contact world (never changes)
  std::array<char, 64> spawned_name{};  // a spawned entity's, copied (its slot may be reused); "" otherwise
  PoseSnapshot pose;
  Vec3 v_W = Vec3::Zero();
  const char* material = "";  // its material's name now (owned by the sink)
};

struct SceneSnapshot {
  uint64_t tick = 0;
  double time_s = 0.0;
  int object_count = 0;
  std::array<ObjectSnapshot, kMaxObjects> objects{};
};

// One contact or grasp event (engine/render/contact_events.h), queued by the loop for hapticd/events.
struct EventSnapshot {
  uint64_t tick = 0;
  double time_s = 0.0;
  int64_t stamp_ns = 0;
  uint8_t kind = 0;               // render::ContactEventKind
  int8_t finger = 0;              // Finger index
  int8_t other_finger = -1;       // grasp began: the first other finger on the object
  uint8_t hand = 0;               // which of the scene's hands (Snapshot::hands index)
  std::array<char, 64> entity{};  // the entity's name (copied, as ObjectSnapshot::name)
};

// Everything handed over in one tick: each hand's state (the scene's hands in file order) and the one world.
struct Snapshot {
  std::array<HandSnapshot, kMaxPublishedHands> hands{};
  int hand_count = 1;
  SceneSnapshot scene;
};

}  // namespace hapticd::publish
