#include "engine/publish/command.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace hapticd::publish {
namespace {

bool finite_all(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// Pose checks shared by wrist and object commands; returns a reason or "".
std::string check_pose(const RawCommand& raw, const ValidationContext& ctx, ClientCommand& out) {
  if (!finite_all(raw.p, 3)) return "pose position has a NaN or Inf";
  if (!finite_all(raw.q_wxyz, 4)) return "pose orientation has a NaN or Inf";
  const Vec3 p(raw.p[0], raw.p[1], raw.p[2]);
  if (p.norm() > ctx.max_position_m)
    return "pose position is " + std::to_string(p.norm()) + " m from the origin, beyond the workspace limit of " +
           std::to_string(ctx.max_position_m) + " m";
  Quat q(raw.q_wxyz[0], raw.q_wxyz[1], raw.q_wxyz[2], raw.q_wxyz[3]);
  const double n = q.norm();
  if (std::abs(n - 1.0) > 1e-3) return "pose orientation is not a unit quaternion (norm " + std::to_string(n) + ")";
  q.normalize();
  out.p_W = p;
  out.q_W = q;
  return "";
}

}  // namespace

std::string validate_command(const RawCommand& raw, const ValidationContext& ctx, ClientCommand& out) {
  out = ClientCommand{};
  out.command_id = raw.command_id;
  switch (raw.kind) {
    case 0: {  // SET_WRIST_POSE
      out.kind = CommandKind::kSetWristPose;
      if (raw.hand_id != ctx.hand_id)
        return "wrong hand '" + raw.hand_id + "': this server tracks '" + ctx.hand_id + "'";
      return check_pose(raw, ctx, out);
    }
    case 1: {  // SET_OBJECT_POSE
      out.kind = CommandKind::kSetObjectPose;
      const auto it = std::find(ctx.object_names.begin(), ctx.object_names.end(), raw.object_name);
      if (it == ctx.object_names.end()) return "unknown object '" + raw.object_name + "'";
      out.object_index = static_cast<int>(it - ctx.object_names.begin());
      const auto i = static_cast<size_t>(out.object_index);
      if (i < ctx.object_movable.size() && !ctx.object_movable[i])
        return "object '" + raw.object_name + "' is not kinematic: only kinematic objects can be moved by clients";
      return check_pose(raw, ctx, out);
    }
    case 2: {  // CALIBRATION_STEP
      out.kind = CommandKind::kCalibrationStep;
      if (raw.hand_id != ctx.hand_id)
        return "wrong hand '" + raw.hand_id + "': this server tracks '" + ctx.hand_id + "'";
      if (std::find(ctx.calibration_steps.begin(), ctx.calibration_steps.end(), raw.calibration_step) ==
          ctx.calibration_steps.end())
        return "unknown calibration step '" + raw.calibration_step + "'";
      std::strncpy(out.calibration_step.data(), raw.calibration_step.c_str(), out.calibration_step.size() - 1);
      return "";
    }
    case 3:
      out.kind = CommandKind::kReset;
      return "";
    case 4:
      out.kind = CommandKind::kReloadScene;
      return "";
    default:
      return "unknown command kind " + std::to_string(raw.kind);
  }
}

}  // namespace hapticd::publish
