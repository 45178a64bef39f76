// ROS 2 messages as bytes, for recordings in the ecosystem's format (mcap_export): the CDR that ROS 2
// middlewares put on the wire (XCDR1, little-endian, 4-byte encapsulation header 00 01 00 00; each
// primitive aligned to its size from the end of that header) and the concatenated .msg definitions
// that MCAP's "ros2msg" schema encoding expects. The same messages the live server writes on rt/
// (engine/publish/idl): tf2_msgs/msg/TFMessage, sensor_msgs/msg/JointState, geometry_msgs/msg/WrenchStamped.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/math.h"

namespace hapticd::record::ros2 {

struct Stamp {
  int32_t sec = 0;
  uint32_t nanosec = 0;
};
Stamp stamp_from_ns(uint64_t ns);

struct Transform {  // geometry_msgs/TransformStamped
  std::string frame_id, child_frame_id;
  Vec3 translation = Vec3::Zero();
  Quat rotation = Quat::Identity();
};

// CDR encoders: `out` is cleared and filled with the whole serialized message, header included.
void encode_tf_message(const Stamp& stamp, const std::vector<Transform>& transforms, std::vector<uint8_t>& out);
void encode_joint_state(const Stamp& stamp, std::string_view frame_id, const std::vector<std::string>& names,
                        const std::vector<double>& position, std::vector<uint8_t>& out);
void encode_wrench_stamped(const Stamp& stamp, std::string_view frame_id, const Vec3& force, const Vec3& torque,
                           std::vector<uint8_t>& out);

// Schema names and their ros2msg texts (the message's own definition, then each type it uses).
inline constexpr std::string_view kTfMessageName = "tf2_msgs/msg/TFMessage";
inline constexpr std::string_view kJointStateName = "sensor_msgs/msg/JointState";
inline constexpr std::string_view kWrenchStampedName = "geometry_msgs/msg/WrenchStamped";
std::string tf_message_definition();
std::string joint_state_definition();
std::string wrench_stamped_definition();

}  // namespace hapticd::record::ros2
