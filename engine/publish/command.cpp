#include "engine/publish/command.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>

namespace hapticd::publish {
namespace {

bool finite_all(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// A client's string quoted in a reason, clipped (at a UTF-8 character boundary) so the reason fits the status.
std::string quoted(const std::string& text) {
  constexpr size_t kMaxQuoted = 64;
  size_t n = std::min(text.size(), kMaxQuoted);
  if (n < text.size())
    while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0U) == 0x80U) --n;  // text[n] continues a character
  std::string out(1, '\'');  // appended, not `"'" + ...`: gcc 12 warns falsely (-Wrestrict) on that
  out.append(text, 0, n);
  if (n < text.size()) out.append("...");
  out.push_back('\'');
  return out;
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

// The named entity's index into out.object_index; false if the scene has none of that name.
bool find_object(const RawCommand& raw, const ValidationContext& ctx, ClientCommand& out) {
  if (raw.object_name.empty()) return false;  // free spawn slots and removed entities have no name
  const auto it = std::find(ctx.object_names.begin(), ctx.object_names.end(), raw.object_name);
  if (it == ctx.object_names.end()) return false;
  out.object_index = static_cast<int>(it - ctx.object_names.begin());
  return true;
}

// The scene's materials for a reason: "default, foam, metal" (or "none").
std::string material_list(const ValidationContext& ctx) {
  std::string known;
  for (const std::string& n : ctx.material_names) known += (known.empty() ? "" : ", ") + n;
  return known.empty() ? "none" : known;
}

// A named material's index into out.material_index, or the reason it is not one of the scene's.
std::string find_material(const std::string& name, const ValidationContext& ctx, ClientCommand& out) {
  const auto m = std::find(ctx.material_names.begin(), ctx.material_names.end(), name);
  if (m == ctx.material_names.end())
    return "unknown material " + quoted(name) + " (the scene's materials: " + material_list(ctx) + ")";
  out.material_index = static_cast<int>(m - ctx.material_names.begin());
  return "";
}

// A spawned mesh's file: relative to the scene's directory and inside it, an OBJ or STL.
std::string check_mesh_file(const std::string& file) {
  if (file.empty()) return "a mesh needs its file (mesh_file, relative to the scene's directory)";
  if (file.size() > kMaxMeshFileBytes)
    return "mesh_file is longer than " + std::to_string(kMaxMeshFileBytes) + " bytes";
  if (file.find('\0') != std::string::npos) return "mesh_file has a NUL byte";
  const std::filesystem::path p(file);
  if (p.is_absolute() || file.front() == '/')
    return "mesh_file " + quoted(file) + " is absolute: give it relative to the scene's directory";
  for (const auto& part : p)
    if (part == "..") return "mesh_file " + quoted(file) + " leaves the scene's directory ('..')";
  std::string ext = p.extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext != ".obj" && ext != ".stl") return "mesh_file " + quoted(file) + " is not an .obj or .stl file";
  return "";
}

std::string check_spawn(const RawCommand& raw, const ValidationContext& ctx, ClientCommand& out) {
  if (raw.object_name.empty()) return "a spawned entity needs a name";
  if (raw.object_name.size() >= out.name.size())
    return "entity name " + quoted(raw.object_name) + " is longer than " + std::to_string(out.name.size() - 1) +
           " bytes";
  if (raw.object_name.find('\0') != std::string::npos) return "entity name has a NUL byte";
  if (std::find(ctx.object_names.begin(), ctx.object_names.end(), raw.object_name) != ctx.object_names.end())
    return "an entity named " + quoted(raw.object_name) + " exists already";
  int sizes = 0;  // how many of size[] the shape reads
  if (raw.shape == "sphere") {
    out.shape = SpawnShape::kSphere;
    sizes = 1;
  } else if (raw.shape == "box") {
    out.shape = SpawnShape::kBox;
    sizes = 3;
  } else if (raw.shape == "capsule") {
    out.shape = SpawnShape::kCapsule;
    sizes = 2;
  } else if (raw.shape == "mesh") {
    out.shape = SpawnShape::kMesh;
    std::string reason = check_mesh_file(raw.mesh_file);
    if (!reason.empty()) return reason;
    out.mesh_file = raw.mesh_file;
  } else {
    return "unknown shape " + quoted(raw.shape) + " (sphere, box, capsule or mesh)";
  }
  if (!finite_all(raw.size, 3)) return "size_m has a NaN or Inf";
  if (out.shape == SpawnShape::kMesh) {  // size_m[0]: the scale, file units → m (0: 1, the file is in m)
    const double scale = raw.size[0] == 0.0 ? 1.0 : raw.size[0];
    if (!(scale > 0.0 && scale <= kMaxSpawnMeshScale))
      return "a mesh's scale (size_m[0]) is " + std::to_string(raw.size[0]) + ", outside (0, " +
             std::to_string(kMaxSpawnMeshScale) + "]";
    out.size_m = {scale, 0.0, 0.0};
  }
  for (int k = 0; k < sizes; ++k) {
    const bool capsule_height = out.shape == SpawnShape::kCapsule && k == 1;  // may be 0: a sphere
    const double limit = capsule_height ? 2.0 * kMaxSpawnSize_m : kMaxSpawnSize_m;
    if (!(capsule_height ? raw.size[k] >= 0.0 : raw.size[k] > 0.0) || raw.size[k] > limit)
      return "size_m[" + std::to_string(k) + "] is " + std::to_string(raw.size[k]) + " m, outside " +
             (capsule_height ? "[0, " : "(0, ") + std::to_string(limit) + "] m";
  }
  if (out.shape != SpawnShape::kMesh)
    for (int k = 0; k < 3; ++k) out.size_m[static_cast<size_t>(k)] = k < sizes ? raw.size[k] : 0.0;
  std::string reason = check_pose(raw, ctx, out);
  if (!reason.empty()) return reason;
  const bool has_default =
      std::find(ctx.material_names.begin(), ctx.material_names.end(), "default") != ctx.material_names.end();
  if (raw.material.empty() && !has_default)
    return "name a material: the scene has no 'default' one (the scene's materials: " + material_list(ctx) + ")";
  reason = find_material(raw.material.empty() ? std::string("default") : raw.material, ctx, out);
  if (!reason.empty()) return reason;
  const auto total = static_cast<int>(ctx.object_names.size());
  for (int e = ctx.scene_entities; e < total && out.object_index < 0; ++e)
    if (ctx.object_names[static_cast<size_t>(e)].empty()) out.object_index = e;
  if (out.object_index < 0)
    return "no free spawn slot: all " + std::to_string(total - ctx.scene_entities) +
           " of the scene's loop.spawn_slots hold an entity (remove one first)";
  out.kinematic = raw.kinematic;
  std::memcpy(out.name.data(), raw.object_name.data(), raw.object_name.size());
  return "";
}

// The hand a command names: one of the scene's; its index into out.hand_index.
std::string check_hand(const RawCommand& raw, const ValidationContext& ctx, ClientCommand& out) {
  if (raw.hand_id == ctx.hand_id) return "";
  if (!ctx.other_hand_id.empty() && raw.hand_id == ctx.other_hand_id) {
    out.hand_index = 1;
    return "";
  }
  return "wrong hand " + quoted(raw.hand_id) + ": this server tracks '" + ctx.hand_id + "'" +
         (ctx.other_hand_id.empty() ? "" : " and '" + ctx.other_hand_id + "'");
}

}  // namespace

std::string validate_command(const RawCommand& raw, const ValidationContext& ctx, ClientCommand& out) {
  out = ClientCommand{};
  out.command_id = raw.command_id;
  switch (raw.kind) {
    case 0: {  // SET_WRIST_POSE
      out.kind = CommandKind::kSetWristPose;
      if (std::string why = check_hand(raw, ctx, out); !why.empty()) return why;
      return check_pose(raw, ctx, out);
    }
    case 1: {  // SET_OBJECT_POSE
      out.kind = CommandKind::kSetObjectPose;
      if (!find_object(raw, ctx, out)) return "unknown object " + quoted(raw.object_name);
      const auto i = static_cast<size_t>(out.object_index);
      if (i < ctx.object_movable.size() && !ctx.object_movable[i])
        return "object " + quoted(raw.object_name) +
               " is not kinematic: only kinematic objects can be moved by clients";
      return check_pose(raw, ctx, out);
    }
    case 2: {  // CALIBRATION_STEP
      out.kind = CommandKind::kCalibrationStep;
      if (std::string why = check_hand(raw, ctx, out); !why.empty()) return why;
      if (std::find(ctx.calibration_steps.begin(), ctx.calibration_steps.end(), raw.calibration_step) ==
          ctx.calibration_steps.end())
        return "unknown calibration step " + quoted(raw.calibration_step);
      std::strncpy(out.calibration_step.data(), raw.calibration_step.c_str(), out.calibration_step.size() - 1);
      return "";
    }
    case 5: {  // SET_MATERIAL
      out.kind = CommandKind::kSetMaterial;
      if (!find_object(raw, ctx, out)) return "unknown object " + quoted(raw.object_name);
      const auto i = static_cast<size_t>(out.object_index);
      if (i < ctx.object_touchable.size() && !ctx.object_touchable[i])
        return "object " + quoted(raw.object_name) + " has no collider: nothing touches it to feel a material";
      return find_material(raw.material, ctx, out);
    }
    case 6:  // SPAWN_ENTITY
      out.kind = CommandKind::kSpawnEntity;
      return check_spawn(raw, ctx, out);
    case 7:  // REMOVE_ENTITY
      out.kind = CommandKind::kRemoveEntity;
      if (!find_object(raw, ctx, out)) return "unknown object " + quoted(raw.object_name);
      return "";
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

void commit_command(const ClientCommand& c, ValidationContext& ctx) {
  if (c.object_index < 0 || c.object_index >= static_cast<int>(ctx.object_names.size())) return;
  const auto e = static_cast<size_t>(c.object_index);
  auto set = [e](std::vector<bool>& v, bool value) {
    if (e < v.size()) v[e] = value;
  };
  if (c.kind == CommandKind::kSpawnEntity) {
    ctx.object_names[e] = c.name.data();
    set(ctx.object_movable, c.kinematic);
    set(ctx.object_touchable, true);
  } else if (c.kind == CommandKind::kRemoveEntity) {
    ctx.object_names[e].clear();  // a slot is free again; a scene entity's name is gone
    set(ctx.object_movable, false);
    set(ctx.object_touchable, false);
  }
}

CommandLedger::CommandLedger(size_t capacity) : ring_(std::max<size_t>(capacity, 1)) {}

const CommandLedger::Entry* CommandLedger::find(uint64_t writer, int client_slot, uint32_t command_id) const {
  for (size_t i = 0; i < count_; ++i) {
    const Entry& e = ring_[(next_ + ring_.size() - 1 - i) % ring_.size()];  // newest first
    if (e.command_id == command_id && e.client_slot == client_slot && e.writer == writer) return &e;
  }
  return nullptr;
}

void CommandLedger::remember(uint64_t writer, int client_slot, uint32_t command_id) {
  Entry fresh;
  fresh.writer = writer;
  fresh.client_slot = client_slot;
  fresh.command_id = command_id;
  // A pending entry (queued for the loop, not answered yet) is never forgotten: a resend of it must stay a
  // resend, or it would be answered twice. When full, it moves to the newest end and the oldest answered
  // entry is forgotten instead (all pending, which the in-flight bound of 128 rules out: the oldest).
  bool any_answered = false;
  for (size_t i = 0; i < count_ && !any_answered; ++i) any_answered = ring_[i].answered;
  for (size_t step = 0; step < ring_.size(); ++step) {
    Entry& slot = ring_[next_];
    const bool keep = any_answered && count_ == ring_.size() && !slot.answered;
    const Entry carried = slot;
    slot = fresh;
    next_ = (next_ + 1) % ring_.size();
    count_ = std::min(count_ + 1, ring_.size());
    if (!keep) return;
    fresh = carried;
  }
}

bool CommandLedger::answer(int client_slot, uint32_t command_id, bool accepted, const char* reason, uint64_t tick) {
  for (size_t i = 0; i < count_; ++i) {
    Entry& e = ring_[(next_ + ring_.size() - 1 - i) % ring_.size()];
    if (e.answered || e.command_id != command_id || e.client_slot != client_slot) continue;
    e.answered = true;
    e.accepted = accepted;
    e.tick = tick;
    const size_t n = strnlen(reason, e.reason.size() - 1);
    std::memcpy(e.reason.data(), reason, n);
    e.reason[n] = '\0';
    return true;
  }
  return false;
}

}  // namespace hapticd::publish
