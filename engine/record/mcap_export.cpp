#include "engine/record/mcap_export.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <ctime>
#include <optional>

#include "engine/core/error.h"
#include "engine/core/finger.h"
#include "engine/core/input_file.h"
#include "engine/core/version.h"
#include "engine/hand/kinematics.h"
#include "engine/record/hand_geometry.h"
#include "engine/record/log_file.h"
#include "engine/record/mcap_writer.h"
#include "engine/record/ros2_messages.h"

namespace hapticd::record {

namespace fs = std::filesystem;

namespace {

constexpr const char* kWorldFrame = "world";  // as on rt/tf (engine/publish/publisher.cpp)

std::optional<nlohmann::json> read_json(const fs::path& p) {
  if (!fs::exists(p)) return std::nullopt;
  try {
    return nlohmann::json::parse(read_input_file(p.string(), "recording's JSON", kMaxSmallFileBytes));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(p.string() + ": " + e.what());
  }
}

// manifest.json start_time_utc ("2026-12-17T21:14:12Z") in ns since the epoch; 0 when absent.
uint64_t start_time_ns(const std::optional<nlohmann::json>& manifest) {
  if (!manifest || !manifest->contains("start_time_utc") || !(*manifest)["start_time_utc"].is_string()) return 0;
  std::tm tm{};
  const std::string s = (*manifest)["start_time_utc"].get<std::string>();
  if (strptime(s.c_str(), "%Y-%m-%dT%H:%M:%SZ", &tm) == nullptr) return 0;
  const std::time_t t = timegm(&tm);
  return t > 0 ? static_cast<uint64_t>(t) * 1000000000ull : 0;
}

// The ticks.bin columns one topic needs, looked up once; a topic whose columns are missing is not written.
struct Columns {
  const Log& log;
  std::vector<int> idx;
  bool complete = true;
  Columns(const Log& l, const std::vector<std::string>& names) : log(l) {
    for (const std::string& n : names) {
      idx.push_back(l.column_index(n));
      complete = complete && idx.back() >= 0;
    }
  }
  double at(uint64_t row, size_t k) const {
    return log.values[row * log.header.columns.size() + static_cast<size_t>(idx[k])];
  }
};

std::vector<std::string> xyz(const std::string& prefix, const std::string& suffix) {
  return {prefix + "x" + suffix, prefix + "y" + suffix, prefix + "z" + suffix};
}

Pose pose_from(const Quat& q, const Vec3& p) {
  Pose X = Pose::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = p;
  return X;
}

nlohmann::ordered_json ticks_schema(const Log& log) {
  nlohmann::ordered_json props = nlohmann::ordered_json::object();
  for (const LogColumn& c : log.header.columns) {
    std::string what = c.description;
    if (!c.unit.empty()) what += " [" + c.unit + "]";
    props[c.name] = {{"type", {"number", "null"}}, {"description", what}};
  }
  return {{"title", "hapticd/Tick"},
          {"description", "one row of a recording's ticks.bin (engine/record/README.md); null stands for NaN"},
          {"type", "object"},
          {"properties", props}};
}

}  // namespace

McapExportResult export_mcap(const fs::path& run_dir, const fs::path& out, const McapExportOptions& options) {
  const fs::path ticks_path = run_dir / "ticks.bin";
  if (!fs::exists(ticks_path))
    throw InputError(ticks_path.string() + ": no recording here (record a run with hapticd run --record DIR)");
  const Log log = read_log(ticks_path);
  const std::optional<nlohmann::json> resolved = read_json(run_dir / "resolved.json");
  const uint64_t t0_ns = start_time_ns(read_json(run_dir / "manifest.json"));

  McapExportResult result;
  result.ticks = log.rows;
  const double loop_hz = log.header.rate_hz;
  if (!(options.rate_hz > 0.0) || !(loop_hz > 0.0))
    throw InputError("export --rate-hz must be positive (the recording's loop runs at " + std::to_string(loop_hz) +
                     " Hz)");
  result.every_ticks = static_cast<uint64_t>(std::max(1.0, std::round(loop_hz / options.rate_hz)));
  if (t0_ns == 0) result.notes.push_back("manifest.json has no start_time_utc: stamps count from 0 (scene time)");

  // the hand: joint angles, palm pose, and the geometry forward kinematics needs for tf
  std::vector<std::string> joint_names;
  for (int j = 0; j < hand::kNumJoints; ++j) joint_names.emplace_back(hand::joint_name(j));
  const Columns joints(log, joint_names);
  std::vector<std::string> palm_names = xyz("p_W_palm_", "_m");
  for (const char* c : {"q_WP_w", "q_WP_x", "q_WP_y", "q_WP_z", "hand_valid"}) palm_names.emplace_back(c);
  const Columns palm(log, palm_names);
  std::optional<hand::HandModel> model;
  std::string hand_id = "right";
  if (resolved && resolved->contains("hand") && (*resolved)["hand"].contains("geometry")) {
    const nlohmann::json& h = (*resolved)["hand"];
    if (h.value("side", "right") == "left") hand_id = "left";
    model = hand_geometry_from_json(h["geometry"], hand_id == "left" ? HandSide::kLeft : HandSide::kRight,
                                    (run_dir / "resolved.json").string());
  }
  const bool with_hand = joints.complete && palm.complete;
  if (!with_hand) result.notes.push_back("the run tracked no hand (no joint columns): no /tf, no joint_states");
  if (with_hand && !model)
    result.notes.push_back("resolved.json has no hand.geometry (recorded before hand.geometry was written): no /tf");

  McapWriter mcap(out, "ros2", std::string("hapticd ") + kVersion);
  uint16_t tf_ch = 0, joint_ch = 0;
  std::vector<std::pair<uint16_t, Columns>> wrench_ch;
  std::vector<std::string> topics;
  if (with_hand && model) {
    tf_ch =
        mcap.add_channel(mcap.add_schema(ros2::kTfMessageName, "ros2msg", ros2::tf_message_definition()), "/tf", "cdr");
    topics.emplace_back("/tf");
  }
  if (with_hand) {
    joint_ch = mcap.add_channel(mcap.add_schema(ros2::kJointStateName, "ros2msg", ros2::joint_state_definition()),
                                "/hapticd/joint_states", "cdr");
    topics.emplace_back("/hapticd/joint_states");
  }
  uint16_t wrench_schema = 0;
  for (int f = 0; f < kNumFingers; ++f) {
    const std::string finger(kFingerNames[static_cast<size_t>(f)]);
    Columns force(log, xyz("f_W_" + finger + "_", "_N"));
    if (!force.complete) continue;
    if (wrench_schema == 0)
      wrench_schema = mcap.add_schema(ros2::kWrenchStampedName, "ros2msg", ros2::wrench_stamped_definition());
    const std::string topic = "/hapticd/" + finger + "/wrench";
    wrench_ch.emplace_back(mcap.add_channel(wrench_schema, topic, "cdr"), force);
    topics.push_back(topic);
  }
  const uint16_t ticks_ch = mcap.add_channel(mcap.add_schema("hapticd/Tick", "jsonschema", ticks_schema(log).dump()),
                                             "/hapticd/ticks", "json");
  topics.emplace_back("/hapticd/ticks");

  std::vector<ros2::Transform> tf(hand::kNumXrJoints);
  for (int i = 0; i < hand::kNumXrJoints; ++i) {
    const int parent = hand::xr_parent_joint(i);
    tf[static_cast<size_t>(i)].child_frame_id = hand_id + "_" + std::string(hand::xr_joint_name(i));
    tf[static_cast<size_t>(i)].frame_id =
        parent < 0 ? kWorldFrame : hand_id + "_" + std::string(hand::xr_joint_name(parent));
  }
  const int t_col = log.column_index("t_s");
  const size_t width = log.header.columns.size();
  std::vector<uint8_t> bytes;
  std::vector<double> position(hand::kNumJoints);
  hand::HandPose pose;
  for (uint64_t row = 0; row < log.rows; row += result.every_ticks) {
    const double t_s =
        t_col >= 0 ? log.values[row * width + static_cast<size_t>(t_col)] : static_cast<double>(row) / loop_hz;
    const uint64_t stamp_ns = t0_ns + static_cast<uint64_t>(std::llround(std::max(0.0, t_s) * 1e9));
    const ros2::Stamp stamp = ros2::stamp_from_ns(stamp_ns);
    if (with_hand) {
      hand::JointAngles q;
      for (int j = 0; j < hand::kNumJoints; ++j) q.rad[static_cast<size_t>(j)] = joints.at(row, static_cast<size_t>(j));
      std::copy(q.rad.begin(), q.rad.end(), position.begin());
      ros2::encode_joint_state(stamp, kWorldFrame, joint_names, position, bytes);
      mcap.write_message(joint_ch, stamp_ns, stamp_ns, bytes);
      if (model && palm.at(row, 7) == 1.0) {  // tf only while the hand is tracked, as live
        const Quat q_WP = Quat(palm.at(row, 3), palm.at(row, 4), palm.at(row, 5), palm.at(row, 6)).normalized();
        hand::forward_kinematics(*model, q, pose_from(q_WP, Vec3(palm.at(row, 0), palm.at(row, 1), palm.at(row, 2))),
                                 pose);
        for (int i = 0; i < hand::kNumXrJoints; ++i) {
          const int parent = hand::xr_parent_joint(i);
          const Pose X_parent_child =
              (parent < 0 ? Pose::Identity() : pose.X_W_xr[static_cast<size_t>(parent)]).inverse() *
              pose.X_W_xr[static_cast<size_t>(i)];
          ros2::Transform& t = tf[static_cast<size_t>(i)];
          t.translation = X_parent_child.translation();
          t.rotation = Quat(X_parent_child.linear()).normalized();
        }
        ros2::encode_tf_message(stamp, tf, bytes);
        mcap.write_message(tf_ch, stamp_ns, stamp_ns, bytes);
      }
    }
    for (const auto& [ch, force] : wrench_ch) {
      ros2::encode_wrench_stamped(stamp, kWorldFrame, Vec3(force.at(row, 0), force.at(row, 1), force.at(row, 2)),
                                  Vec3::Zero(), bytes);
      mcap.write_message(ch, stamp_ns, stamp_ns, bytes);
    }
    nlohmann::ordered_json tick = nlohmann::ordered_json::object();
    for (size_t c = 0; c < width; ++c) {
      const double v = log.values[row * width + c];
      tick[log.header.columns[c].name] = std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
    }
    const std::string text = tick.dump();
    bytes.assign(text.begin(), text.end());
    mcap.write_message(ticks_ch, stamp_ns, stamp_ns, bytes);
    ++result.ticks_exported;
  }
  mcap.close();
  const auto counts = mcap.channel_message_counts();
  for (size_t i = 0; i < topics.size(); ++i) result.topics.emplace_back(topics[i], counts[i]);
  return result;
}

}  // namespace hapticd::record
