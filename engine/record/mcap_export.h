// `hapticd export RUN --mcap OUT.mcap`: a recorded run as an MCAP file of ROS 2 messages, the topics the
// live server publishes on rt/ (engine/publish/README.md), so Foxglove, PlotJuggler and `ros2 bag` open it:
//   /tf                          tf2_msgs/msg/TFMessage      world -> <hand>_palm -> ... -> <hand>_<digit>_tip,
//                                                            rebuilt by forward kinematics from the recorded joint
//                                                            angles, palm pose and resolved.json hand.geometry
//   /hapticd/joint_states        sensor_msgs/msg/JointState  the 20 joint angles (rad), full names
//   /hapticd/<finger>/wrench     geometry_msgs/msg/WrenchStamped  force on the finger in W (N), torque 0
//   /hapticd/ticks               JSON (jsonschema)           every ticks.bin column of the tick, by name (NaN: null)
// One message per topic every round(loop rate / rate_hz) ticks (tick 0 first), stamped with the run's start
// time (manifest.json start_time_utc) plus the tick's scene time t_s.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace hapticd::record {

struct McapExportOptions {
  double rate_hz = 100.0;  // the live ROS topics' rate; at most the loop rate (every tick)
};

struct McapExportResult {
  uint64_t ticks = 0;                                    // rows of ticks.bin
  uint64_t ticks_exported = 0;                           // the ticks that became messages
  uint64_t every_ticks = 1;                              // one exported tick every this many
  std::vector<std::pair<std::string, uint64_t>> topics;  // topic, messages
  std::vector<std::string> notes;                        // what could not be exported, and why
};

// Throws InputError naming the file when the run has no ticks.bin or its resolved.json is malformed.
McapExportResult export_mcap(const std::filesystem::path& run_dir, const std::filesystem::path& out,
                             const McapExportOptions& options);

}  // namespace hapticd::record
