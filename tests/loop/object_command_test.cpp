// Client object commands in the act half: a material change takes effect at the tick it is handed in,
// with no allocation, and only for the entity it names.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "engine/loop/data.h"
#include "engine/loop/model.h"
#include "engine/loop/step.h"
#include "engine/render/compile.h"
#include "engine/scene/scene.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::loop {
namespace {

// The index finger presses 3 mm into a static slab's top (z = 0.8 m) and back, every 2 s; the slab
// starts soft (0.3 N at the deepest; the hard material's 0.9 N stays below the force law's knee at 1.2 N).
// A pressed finger sits at the same depth at t = 1 s and t = 3 s (the press's deepest).
constexpr const char* kScene =
    "format: hapticd-scene/1\n"
    "glove: {driver: none}\n"
    "materials:\n"
    "  soft: {stiffness: 100, damping: 0, static_friction: 0, dynamic_friction: 0}\n"
    "  hard: {stiffness: 300, damping: 0, static_friction: 0, dynamic_friction: 0}\n"
    "entities:\n"
    "  - name: slab\n"
    "    collider: {type: box, half_extents: [0.1, 0.1, 0.01]}\n"
    "    transform: {position: [0, 0, 0.79]}\n"
    "    material: soft\n"
    "  - name: post\n"
    "    collider: {type: box, half_extents: [0.01, 0.01, 0.01]}\n"
    "    transform: {position: [0.5, 0, 0.79]}\n"
    "    material: soft\n"
    "script: {index: {motion: press, start: [0, 0, 0.808], depth_m: 0.003, period_s: 2}}\n"
    "loop: {rate_hz: 1000, clock: offline, duration_s: 4}\n";

int entity(const scene::SceneSpec& spec, const std::string& name) {
  for (size_t i = 0; i < spec.entities.size(); ++i)
    if (spec.entities[i].name == name) return static_cast<int>(i);
  return -1;
}

// kScene with the index finger pressing on empty air at x = 0.3 m (where the spawn tests put things)
scene::SceneSpec scene_pressing_air() {
  std::string yaml = kScene;
  yaml.replace(yaml.find("start: [0, 0, 0.808]"), 20, "start: [0.3, 0, 0.808]");
  return scene::parse_scene(yaml, "inline.yaml", ".");
}

void tick(const Model& m, Data& d, std::uint64_t k) {
  d.tick = k;
  d.t_s = static_cast<double>(k) * m.dt_s;
  step_sense(m, d);
  step_act(m, d);
}

TEST(ObjectCommands, AMaterialChangeIsFeltFromItsTickWithoutAllocating) {
  const scene::SceneSpec spec = scene::parse_scene(kScene, "inline.yaml", ".");
  const Model m = compile(spec);
  Data d = make_data(m);
  const int hard = render::named_material(m.render, "hard");
  ASSERT_GE(hard, m.render.first_named_material);
  EXPECT_EQ(render::named_material(m.render, "glass"), -1);
  const auto index = static_cast<size_t>(Finger::kIndex);
  const int slab = m.render.collider_of_entity[static_cast<size_t>(entity(spec, "slab"))];
  const int post = m.render.collider_of_entity[static_cast<size_t>(entity(spec, "post"))];

  for (std::uint64_t k = 0; k <= 1000; ++k) tick(m, d, k);
  const double soft_N = d.render.out[index].f_W.norm();
  ASSERT_TRUE(d.render.out[index].contact);
  EXPECT_NEAR(soft_N, 100.0 * d.render.out[index].depth_m, 1e-9);  // the soft slab's spring

  for (std::uint64_t k = 1001; k < 1500; ++k) tick(m, d, k);
  d.command_count = 1;
  Command& c = d.commands[0];
  c.type = CommandType::kSetMaterial;
  c.target = static_cast<std::uint32_t>(entity(spec, "slab"));
  c.material = static_cast<std::uint32_t>(hard);
  {
    test::AllocCounter counter;
    tick(m, d, 1500);
    EXPECT_EQ(counter.allocations(), 0u);
  }
  EXPECT_EQ(d.render.world->material(slab), hard);
  EXPECT_NE(d.render.world->material(post), hard);  // only the entity it names
  d.command_count = 0;

  for (std::uint64_t k = 1501; k <= 3000; ++k) tick(m, d, k);
  const double hard_N = d.render.out[index].f_W.norm();
  EXPECT_NEAR(hard_N, 300.0 * d.render.out[index].depth_m, 1e-9);
  EXPECT_NEAR(hard_N / soft_N, 3.0, 1e-6);  // the same depth, three times as stiff

  // an index beyond the material table is ignored (the publisher validates; the stage does not trust it)
  d.command_count = 1;
  c.material = static_cast<std::uint32_t>(m.render.model.materials.size());
  tick(m, d, 3001);
  EXPECT_EQ(d.render.world->material(slab), hard);
}

// The index finger presses on empty air at x = 0.3 m; a client spawns a box under it, then removes it.
TEST(ObjectCommands, ASpawnedBoxIsFeltFromItsTickAndARemovedOneNoMore) {
  const scene::SceneSpec spec = scene_pressing_air();
  const Model m = compile(spec);
  Data d = make_data(m);
  ASSERT_EQ(m.render.world.spawn_slots, 16);  // the default
  const auto index = static_cast<size_t>(Finger::kIndex);
  for (std::uint64_t k = 0; k <= 900; ++k) tick(m, d, k);
  EXPECT_FALSE(d.render.out[index].contact);  // nothing there yet

  // slot 2: the box's top at z = 0.8 m, as the slab's at x = 0
  d.command_count = 2;
  Command& box = d.commands[0];
  box.type = CommandType::kSpawnEntity;
  box.target = 2;
  box.shape = static_cast<std::uint8_t>(contact::ShapeType::kBox);
  box.size_m = {0.05, 0.05, 0.01};
  box.p_W = {0.3, 0.0, 0.79};
  box.material = static_cast<std::uint32_t>(render::named_material(m.render, "hard"));
  std::strncpy(box.name.data(), "spawned_box", box.name.size() - 1);
  Command& bad = d.commands[1];  // a slot beyond the scene's spawn_slots: refused, and said so
  bad = box;
  bad.target = 16;
  {
    test::AllocCounter counter;
    tick(m, d, 901);
    EXPECT_EQ(counter.allocations(), 0u);
  }
  EXPECT_FALSE(d.command_refused[0]);
  EXPECT_TRUE(d.command_refused[1]);
  const int collider = d.render.world->find("spawned_box");
  EXPECT_EQ(collider, d.render.world->first_spawn_slot() + 2);
  d.command_count = 0;
  for (std::uint64_t k = 902; k <= 1000; ++k) tick(m, d, k);
  ASSERT_TRUE(d.render.out[index].contact);
  EXPECT_EQ(d.render.out[index].collider, collider);
  EXPECT_NEAR(d.render.out[index].f_W.norm(), 300.0 * d.render.out[index].depth_m, 1e-9);  // hard

  // removed by its entity number (the scene's entities, then the slots: loop/command.h)
  d.command_count = 1;
  Command& remove = d.commands[0];
  remove = Command{};
  remove.type = CommandType::kRemoveEntity;
  remove.target = static_cast<std::uint32_t>(spec.entities.size() + 2);
  tick(m, d, 1001);
  EXPECT_FALSE(d.command_refused[0]);
  d.command_count = 0;
  for (std::uint64_t k = 1002; k <= 1010; ++k) tick(m, d, k);
  EXPECT_FALSE(d.render.out[index].contact);
  EXPECT_EQ(d.render.out[index].f_W.norm(), 0.0);
  EXPECT_EQ(d.render.world->find("spawned_box"), -1);
  d.command_count = 1;
  tick(m, d, 1011);  // removing it again: refused
  EXPECT_TRUE(d.command_refused[0]);
}

// A mesh built off the loop thread (as engine/publish does) is spawned under the finger; the slot's previous
// storage comes back in command_returned_mesh, for the publisher to free.
TEST(ObjectCommands, ASpawnedMeshIsTakenWithoutAllocatingAndWhatTheSlotHeldComesBack) {
  const scene::SceneSpec spec = scene_pressing_air();
  const Model m = compile(spec);
  Data d = make_data(m);
  contact::TriangleMesh tile;  // a 10 cm square at z = 0, two triangles, facing up
  tile.vertices_m = {Vec3(-0.05, -0.05, 0), Vec3(0.05, -0.05, 0), Vec3(0.05, 0.05, 0), Vec3(-0.05, 0.05, 0)};
  tile.triangles = {{0, 1, 2}, {0, 2, 3}};
  d.command_count = 1;
  Command& c = d.commands[0];
  c.type = CommandType::kSpawnEntity;
  c.shape = static_cast<std::uint8_t>(contact::ShapeType::kMesh);
  c.p_W = {0.3, 0.0, 0.8};
  c.material = static_cast<std::uint32_t>(render::named_material(m.render, "hard"));
  std::strncpy(c.name.data(), "tile", c.name.size() - 1);
  c.mesh = contact::prepare_mesh(tile).release();
  {
    test::AllocCounter counter;
    tick(m, d, 0);
    EXPECT_EQ(counter.allocations(), 0u);
  }
  EXPECT_FALSE(d.command_refused[0]);
  EXPECT_EQ(c.mesh, nullptr);  // taken
  contact::PreparedMeshPtr back(d.command_returned_mesh[0]);
  ASSERT_TRUE(back);
  EXPECT_EQ(contact::mesh_triangles(*back), 0);  // the slot held no mesh before
  d.command_count = 0;
  for (std::uint64_t k = 1; k <= 1000; ++k) tick(m, d, k);
  const auto index = static_cast<size_t>(Finger::kIndex);
  ASSERT_TRUE(d.render.out[index].contact);
  EXPECT_EQ(d.render.out[index].collider, d.render.world->find("tile"));
  EXPECT_NEAR(d.render.out[index].f_W.norm(), 300.0 * d.render.out[index].depth_m, 1e-9);
}

}  // namespace
}  // namespace hapticd::loop
