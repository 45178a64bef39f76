// Limits of a scene file (engine/scene/README.md "Limits"), checked by a streaming pass over the YAML
// events before any node tree is built (yaml_reader.h, check_limits), so a hostile file costs about its
// own size in memory. The file size itself is capped by kMaxSceneFileBytes (engine/core/input_file.h).
#pragma once

#include <cstddef>

namespace hapticd::scene {

inline constexpr std::size_t kMaxSceneEntities = 10000;
inline constexpr std::size_t kMaxSceneMaterials = 1000;
inline constexpr std::size_t kMaxSceneYamlNodes = 1000000;  // scalars, lists and maps, keys included
inline constexpr std::size_t kMaxSceneDepth = 64;           // lists and maps nested in each other
inline constexpr int kMaxSpawnSlots = 64;                   // loop.spawn_slots (scene_state lists 64 objects)

}  // namespace hapticd::scene
