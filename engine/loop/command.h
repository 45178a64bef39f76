// Commands from clients (VR tracker wrist pose, object poses and materials, calibration steps). They arrive on a
// network thread (engine/publish), cross into the loop through a CommandQueue, and are handed to the
// stages at the start of the next tick in Data::commands. Fixed size, so the queue never allocates.
#pragma once

#include <array>
#include <cstdint>

#include "engine/core/spsc_ring.h"

namespace hapticd::contact {
class PreparedMesh;
}

namespace hapticd::loop {

enum class CommandType : std::uint8_t {
  kNone = 0,
  kWristPose = 1,        // pose of the wrist/palm in W from a tracker: p_W, q_W
  kObjectPose = 2,       // pose of a kinematic entity (target = entity index): p_W, q_W
  kCalibrationStep = 3,  // start calibration step `target` (meaning defined by the calibrate stage)
  kSetMaterial = 4,      // entity `target`'s collider feels like material `material` from now on
  kSpawnEntity = 5,      // a new entity in spawn slot `target`: shape, size_m, kinematic, name, material, p_W, q_W
  kRemoveEntity = 6,     // entity `target` (the scene's or a spawned one) leaves the world
};

// Entity indices of object commands: the scene's entities first (0 … entities − 1, file order), then the
// spawn slots (entities + slot), so that a spawned entity is addressed like the scene's own.

struct Command {
  CommandType type = CommandType::kNone;
  std::uint32_t target = 0;               // entity index, calibration step, ... (by type)
  double client_time_s = 0.0;             // sender's timestamp, for latency figures
  std::array<double, 3> p_W{};            // position in W, m
  std::array<double, 4> q_W{1, 0, 0, 0};  // orientation in W, scalar-first (w, x, y, z)
  std::uint32_t material = 0;             // kSetMaterial, kSpawnEntity: index into render.model.materials
  std::uint8_t shape = 0;                 // kSpawnEntity: contact::ShapeType (sphere, box or capsule)
  bool kinematic = false;                 // kSpawnEntity: clients may move it (else static)
  std::array<double, 3> size_m{};         // kSpawnEntity: sphere radius; box half extents; capsule radius, height
  std::array<char, 64> name{};            // kSpawnEntity: its name, NUL-terminated
  // kSpawnEntity of a mesh (shape = contact::ShapeType::kMesh): built off the loop thread; the loop takes
  // it and hands back what the slot held in Data::command_returned_mesh, to be freed off the loop thread
  contact::PreparedMesh* mesh = nullptr;
  std::uint32_t command_id = 0;   // the client's id, echoed in its status reply (engine/publish)
  std::int32_t client_slot = -1;  // which client sent it (engine/publish's table), -1: local
  std::uint8_t hand = 0;          // kWristPose: which of the scene's hands (Data::hand_index; 0: the first)
};

// Bounded, lock-free; the producer is the command source, the consumer the loop.
using CommandQueue = SpscRing<Command>;

// At most this many commands are moved into Data per tick; the rest wait for the next tick.
inline constexpr int kMaxCommandsPerTick = 32;

}  // namespace hapticd::loop
