// Commands from clients, after validation: plain values the loop applies at the start of a tick.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/core/math.h"

namespace hapticd::contact {
class PreparedMesh;
}

namespace hapticd::publish {

enum class CommandKind : uint8_t {
  kSetWristPose,
  kSetObjectPose,
  kCalibrationStep,
  kReset,
  kReloadScene,
  kSetMaterial,
  kSpawnEntity,
  kRemoveEntity
};

// The shapes a client may spawn (contact::ShapeType values): primitives in closed form, or a mesh file.
enum class SpawnShape : uint8_t { kBox = 0, kSphere = 1, kCapsule = 2, kMesh = 5 };

struct ClientCommand {
  CommandKind kind = CommandKind::kReset;
  uint32_t command_id = 0;
  int client_slot = -1;  // index into the publisher's client table (for the status reply)
  // SET_OBJECT_POSE, SET_MATERIAL, REMOVE_ENTITY: index in ValidationContext::object_names (loop::Command's
  // entity numbering); SPAWN_ENTITY: the spawn slot's entry there
  int object_index = -1;
  int material_index = -1;  // SET_MATERIAL, SPAWN_ENTITY: index in ValidationContext::material_names
  int hand_index = 0;       // SET_WRIST_POSE, CALIBRATION_STEP: 0 = ValidationContext::hand_id, 1 = other_hand_id
  // SPAWN_ENTITY
  SpawnShape shape = SpawnShape::kSphere;
  std::array<double, 3> size_m{};  // sphere: radius; box: half extents; capsule: radius, height; mesh: scale
  bool kinematic = false;
  std::array<char, 64> name{};  // NUL-terminated
  Vec3 p_W = Vec3::Zero();      // SET_WRIST_POSE / SET_OBJECT_POSE
  Quat q_W = Quat::Identity();
  std::array<char, 32> calibration_step{};  // NUL-terminated
  std::string mesh_file;                    // a mesh: its file, relative to the scene's directory
  // a mesh, loaded and built by ValidationContext::prepare; owned by whoever holds the command until the
  // loop takes it (engine/publish/dds_sink.cpp frees one that never gets there)
  contact::PreparedMesh* mesh = nullptr;
};

// What a command is checked against. Built from the Model before the run starts.
struct ValidationContext {
  std::string hand_id = "right";  // the scene's (first) hand
  std::string other_hand_id;      // a two-hand scene's second hand ("" with one hand)
  // every entity of the scene, then one entry per spawn slot ("" while free; a removed entity's is "" too):
  // the index is loop::Command's entity index
  std::vector<std::string> object_names;
  int scene_entities = 0;                   // object_names[scene_entities ...] are the spawn slots
  std::vector<bool> object_movable;         // per entity: kinematic, so a client may move it
  std::vector<bool> object_touchable;       // per entity: it has a collider, so its material can change
  std::vector<std::string> material_names;  // the scene's `materials:` names, in their (sorted) order
  double max_position_m = 10.0;             // |p| beyond this is rejected (out of the workspace)
  std::vector<std::string> calibration_steps = {"still", "zero-pose", "pinch"};
  // Run on the publisher thread after a command passed validate_command: loads what it needs from files
  // (a spawned mesh: ClientCommand::mesh). Returns why it cannot be done ("" when done). Optional.
  std::function<std::string(ClientCommand&)> prepare;
};

// Raw fields of a command sample as received (independent of the DDS type, so it can be tested).
struct RawCommand {
  uint32_t command_id = 0;
  int kind = 0;  // wire enum value
  std::string hand_id;
  std::string object_name;
  double p[3] = {0, 0, 0};
  double q_wxyz[4] = {1, 0, 0, 0};
  std::string calibration_step;
  std::string material;
  std::string shape;  // SPAWN_ENTITY: "sphere", "box", "capsule" or "mesh"
  std::string mesh_file;
  double size[3] = {0, 0, 0};
  bool kinematic = false;
};

// Validates a command; on success fills out and returns an empty string, else returns the reason.
std::string validate_command(const RawCommand& raw, const ValidationContext& ctx, ClientCommand& out);
// What an accepted command changes in the context, once it is queued for the loop: a spawned entity's name
// (and whether it can be moved), a removed one's gone. Commands queue in order, so the loop applies them in
// the order the context saw them.
void commit_command(const ClientCommand& c, ValidationContext& ctx);

inline constexpr double kMaxSpawnSize_m = 1.0;        // radius or half extent of a spawned entity (capsule height: 2×)
inline constexpr double kMaxSpawnMeshScale = 1000.0;  // a spawned mesh's scale (file units → m)
inline constexpr size_t kMaxMeshFileBytes = 255;      // the length of its path

// Room for a status reason, as the IDL's CommandStatus::reason (string<256>) holds it.
inline constexpr size_t kReasonCapacity = 257;

// The recent commands and the answers they got, so that a resent command is applied once and answered
// again. Clients resend a command until they get its status (delivery is at least once: a sample or a
// status can be lost while discovery is still one-sided); a resend is the same client slot and command_id
// from the same DDS writer. Bounded and preallocated (the oldest entry is forgotten); publisher thread only.
class CommandLedger {
 public:
  struct Entry {
    uint64_t writer = 0;  // the DDS writer's instance handle: a restarted client's reused ids are new commands
    int client_slot = -1;
    uint32_t command_id = 0;
    bool answered = false;  // false: queued for the loop, its status comes when it is applied
    bool accepted = false;
    uint64_t tick = 0;
    std::array<char, kReasonCapacity> reason{};  // NUL-terminated
  };

  explicit CommandLedger(size_t capacity);
  // The entry of this command if it was seen recently, else nullptr.
  const Entry* find(uint64_t writer, int client_slot, uint32_t command_id) const;
  // Records a command seen for the first time as pending (forgets the oldest answered entry when full;
  // a pending one is kept).
  void remember(uint64_t writer, int client_slot, uint32_t command_id);
  // Records the answer of the newest pending entry for (client_slot, command_id); false if it is not there.
  bool answer(int client_slot, uint32_t command_id, bool accepted, const char* reason, uint64_t tick);
  size_t size() const { return count_; }

 private:
  std::vector<Entry> ring_;
  size_t next_ = 0, count_ = 0;
};

// The loop reports each applied command back with the tick it took effect at.
struct CommandApplied {
  uint32_t command_id = 0;
  int client_slot = -1;
  uint64_t tick = 0;
  bool ok = true;
  std::array<char, 96> reason{};          // set when the loop could not apply it
  contact::PreparedMesh* mesh = nullptr;  // a mesh the loop gave back: the publisher thread frees it
};

}  // namespace hapticd::publish
