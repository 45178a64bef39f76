// Scene → render parts: colliders for the contact world, materials, fingertip settings, the scripted
// fingertip trajectories. Called from the loop's compile; Data's ContactWorld is built from `colliders`.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/contact/contact_world.h"
#include "engine/render/render.h"
#include "engine/scene/spec.h"

namespace hapticd::render {

struct Compiled {
  RenderModel model;
  std::vector<contact::ColliderDesc> colliders;  // one per entity with a collider, in file order
  contact::WorldParams world;
  // Fingers this run renders: those with a device or a script; all five when the scene has neither.
  std::array<bool, kNumFingers> active{};
  // Scripted fingertip trajectories (world frame); a finger without one follows hand tracking.
  std::array<std::optional<scene::FingerScript>, kNumFingers> script;
  bool scripted = false;                // any finger scripted
  std::vector<int> collider_of_entity;  // scene entity index -> collider index (-1: no collider)
  // the entities without a collider (pure frames): name and pose, for clients' scene listings
  std::vector<std::pair<std::string, Pose>> frames;
  // model.materials[i]'s name: an entity's own material first (its name in `materials:`, "" when inline),
  // one per collider in collider order, then every entry of `materials:` (what clients may switch to)
  std::vector<std::string> material_names;
  int first_named_material = 0;  // where the `materials:` entries begin in model.materials
};

// The index in c.model.materials of the scene's named material `name` (its `materials:` entry), -1 if none.
int named_material(const Compiled& c, std::string_view name);

// Throws InputError naming the entity.
Compiled compile(const scene::SceneSpec& spec, double dt_s);

// Fills data.in[] from the scripts at time t (allocation-free). Scripted fingers: valid, q = identity.
void apply_script(const Compiled& c, double t_s, RenderData& data);

}  // namespace hapticd::render
