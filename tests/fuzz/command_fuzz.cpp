// Fuzz target: the DDS command validator (engine/publish/command.h, validate_command), which every
// client command passes before it reaches the loop. The input's bytes become the raw fields of one
// command against a fixed scene context. A rejection must say why; an accepted command must be one the
// loop can apply blindly: its kind, hand, object (known and kinematic), calibration step (known,
// NUL-terminated), pose (finite, inside the workspace, unit quaternion), material (the scene's) and a
// spawn's slot (free), name (new, NUL-terminated), shape and sizes checked here again.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "engine/publish/command.h"

namespace {

using hapticd::publish::ClientCommand;
using hapticd::publish::CommandKind;
using hapticd::publish::RawCommand;
using hapticd::publish::SpawnShape;
using hapticd::publish::ValidationContext;

// Reads the input front to back; past its end every field is zero.
class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : p_(data), n_(size) {}
  uint8_t u8() { return n_ > 0 ? (--n_, *p_++) : 0; }
  uint32_t u32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(u8()) << (8 * i);
    return v;
  }
  // flag set: any IEEE double (NaN, Inf, subnormals); else a short fixed-point value, so that valid
  // poses (|p| ≤ 10 m, unit quaternions) are within the fuzzer's reach.
  double number(bool raw, double scale) {
    if (raw) {
      uint64_t bits = 0;
      for (int i = 0; i < 8; ++i) bits |= static_cast<uint64_t>(u8()) << (8 * i);
      double v = 0;
      std::memcpy(&v, &bits, sizeof v);
      return v;
    }
    const auto v = static_cast<int16_t>(u8() | (u8() << 8));
    return v * scale;
  }
  std::string text() {
    std::string s(u8() % 48, '\0');  // past the 32-byte calibration step buffer too
    for (char& c : s) c = static_cast<char>(u8());
    return s;
  }

 private:
  const uint8_t* p_;
  size_t n_;
};

const ValidationContext& context() {
  static const ValidationContext ctx = [] {
    ValidationContext c;
    c.object_names = {"table", "cup", "ball", "", ""};  // two free spawn slots after the scene's three
    c.scene_entities = 3;
    c.object_movable = {false, true, true};  // shorter than the names: the slots have no entry
    c.object_touchable = {true, true, true};
    c.material_names = {"default", "metal"};
    return c;
  }();
  return ctx;
}

void check_pose(const RawCommand& raw, const ClientCommand& out, const ValidationContext& ctx) {
  if (!out.p_W.allFinite() || !out.q_W.coeffs().allFinite()) __builtin_trap();
  if (out.p_W.norm() > ctx.max_position_m) __builtin_trap();
  if (std::abs(out.q_W.norm() - 1.0) > 1e-9) __builtin_trap();
  for (int i = 0; i < 3; ++i)
    if (out.p_W[i] != raw.p[i]) __builtin_trap();
  // the same rotation as sent: q_W is the normalized raw quaternion (same sign)
  const double w = raw.q_wxyz[0], x = raw.q_wxyz[1], y = raw.q_wxyz[2], z = raw.q_wxyz[3];
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  if (std::abs(out.q_W.w() - w / n) > 1e-9 || std::abs(out.q_W.x() - x / n) > 1e-9 ||
      std::abs(out.q_W.y() - y / n) > 1e-9 || std::abs(out.q_W.z() - z / n) > 1e-9)
    __builtin_trap();
}

// an existing entity, by its (non-empty) name
void check_named_entity(const RawCommand& raw, const ClientCommand& out, const ValidationContext& ctx) {
  const auto i = static_cast<size_t>(out.object_index);
  if (out.object_index < 0 || i >= ctx.object_names.size() || ctx.object_names[i] != raw.object_name ||
      raw.object_name.empty())
    __builtin_trap();
}

void check_material(const std::string& name, const ClientCommand& out, const ValidationContext& ctx) {
  const auto m = static_cast<size_t>(out.material_index);
  if (out.material_index < 0 || m >= ctx.material_names.size() || ctx.material_names[m] != name) __builtin_trap();
}

void check_spawn(const RawCommand& raw, const ClientCommand& out, const ValidationContext& ctx) {
  const auto i = static_cast<size_t>(out.object_index);
  if (out.object_index < ctx.scene_entities || i >= ctx.object_names.size() || !ctx.object_names[i].empty())
    __builtin_trap();  // not a free spawn slot
  if (std::memchr(out.name.data(), '\0', out.name.size()) == nullptr || raw.object_name != out.name.data() ||
      raw.object_name.empty())
    __builtin_trap();
  for (const std::string& n : ctx.object_names)
    if (n == raw.object_name) __builtin_trap();  // a name taken
  int sizes = 0;
  if (out.shape == SpawnShape::kSphere && raw.shape == "sphere") sizes = 1;
  if (out.shape == SpawnShape::kBox && raw.shape == "box") sizes = 3;
  if (out.shape == SpawnShape::kCapsule && raw.shape == "capsule") sizes = 2;
  if (out.shape == SpawnShape::kMesh && raw.shape == "mesh") {
    // a relative .obj/.stl path that stays inside the scene's directory, and its scale
    if (out.mesh_file != raw.mesh_file || out.mesh_file.empty() || out.mesh_file.front() == '/' || out.mesh != nullptr)
      __builtin_trap();
    for (const auto& part : std::filesystem::path(out.mesh_file))
      if (part == "..") __builtin_trap();
    const double scale = raw.size[0] == 0.0 ? 1.0 : raw.size[0];
    if (out.size_m[0] != scale || !(scale > 0.0) || scale > hapticd::publish::kMaxSpawnMeshScale ||
        out.size_m[1] != 0.0 || out.size_m[2] != 0.0)
      __builtin_trap();
    sizes = -1;
  }
  if (sizes == 0) __builtin_trap();
  for (int k = 0; k < 3 && sizes > 0; ++k) {
    const double v = out.size_m[static_cast<size_t>(k)];
    if (k >= sizes) {
      if (v != 0.0) __builtin_trap();
      continue;
    }
    const bool height = out.shape == SpawnShape::kCapsule && k == 1;
    if (v != raw.size[k] || !std::isfinite(v) || (height ? v < 0.0 : !(v > 0.0)) ||
        v > (height ? 2.0 : 1.0) * hapticd::publish::kMaxSpawnSize_m)
      __builtin_trap();
  }
  if (out.kinematic != raw.kinematic) __builtin_trap();
  check_pose(raw, out, ctx);
  check_material(raw.material.empty() ? std::string("default") : raw.material, out, ctx);
}

void check_accepted(const RawCommand& raw, const ClientCommand& out, const ValidationContext& ctx) {
  if (out.command_id != raw.command_id) __builtin_trap();
  switch (raw.kind) {
    case 0:
      if (out.kind != CommandKind::kSetWristPose || raw.hand_id != ctx.hand_id) __builtin_trap();
      check_pose(raw, out, ctx);
      break;
    case 1: {
      if (out.kind != CommandKind::kSetObjectPose) __builtin_trap();
      const auto i = static_cast<size_t>(out.object_index);
      if (out.object_index < 0 || i >= ctx.object_names.size() || ctx.object_names[i] != raw.object_name)
        __builtin_trap();
      if (i < ctx.object_movable.size() && !ctx.object_movable[i]) __builtin_trap();
      check_pose(raw, out, ctx);
      break;
    }
    case 2: {
      if (out.kind != CommandKind::kCalibrationStep || raw.hand_id != ctx.hand_id) __builtin_trap();
      const char* step = out.calibration_step.data();
      if (std::memchr(step, '\0', out.calibration_step.size()) == nullptr) __builtin_trap();
      if (raw.calibration_step != step) __builtin_trap();
      bool known = false;
      for (const auto& s : ctx.calibration_steps) known = known || s == step;
      if (!known) __builtin_trap();
      break;
    }
    case 3:
      if (out.kind != CommandKind::kReset) __builtin_trap();
      break;
    case 4:
      if (out.kind != CommandKind::kReloadScene) __builtin_trap();
      break;
    case 5:
      if (out.kind != CommandKind::kSetMaterial) __builtin_trap();
      check_named_entity(raw, out, ctx);
      check_material(raw.material, out, ctx);
      break;
    case 6:
      if (out.kind != CommandKind::kSpawnEntity) __builtin_trap();
      check_spawn(raw, out, ctx);
      break;
    case 7:
      if (out.kind != CommandKind::kRemoveEntity) __builtin_trap();
      check_named_entity(raw, out, ctx);
      break;
    default:
      __builtin_trap();  // an unknown kind was accepted
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  const uint8_t flags = in.u8();
  RawCommand raw;
  raw.kind = static_cast<int8_t>(in.u8());  // -128…127: the wire enum is an int
  raw.command_id = in.u32();
  // bit 0: a string of the context (else arbitrary bytes), so the checks after the name are reached
  const ValidationContext& ctx = context();
  raw.hand_id = (flags & 1) != 0 ? ctx.hand_id : in.text();
  raw.object_name = (flags & 2) != 0 ? ctx.object_names[in.u8() % ctx.object_names.size()] : in.text();
  raw.calibration_step = (flags & 4) != 0 ? ctx.calibration_steps[in.u8() % ctx.calibration_steps.size()] : in.text();
  const bool raw_numbers = (flags & 8) != 0;
  for (double& v : raw.p) v = in.number(raw_numbers, 1e-3);       // ±32.8 m
  for (double& v : raw.q_wxyz) v = in.number(raw_numbers, 1e-4);  // ±3.28
  // bit 4: a material of the scene (else bytes); bit 5: a shape it can spawn; bit 6: kinematic
  static const char* const kShapes[] = {"sphere", "box", "capsule", "mesh"};
  raw.material = (flags & 16) != 0 ? ctx.material_names[in.u8() % ctx.material_names.size()] : in.text();
  raw.shape = (flags & 32) != 0 ? std::string(kShapes[in.u8() % 4]) : in.text();
  for (double& v : raw.size) v = in.number(raw_numbers, 1e-4);  // ±3.28 m
  raw.kinematic = (flags & 64) != 0;
  // bit 7: a plausible mesh file (else bytes)
  static const char* const kFiles[] = {"meshes/blob.obj", "a/../b.stl", "/abs.obj", "x.STL", "y.ply"};
  raw.mesh_file = (flags & 128) != 0 ? std::string(kFiles[in.u8() % 5]) : in.text();
  ClientCommand out;
  const std::string reason = hapticd::publish::validate_command(raw, ctx, out);
  if (reason.empty()) check_accepted(raw, out, ctx);
  return 0;
}
