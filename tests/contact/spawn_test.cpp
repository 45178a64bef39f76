// Entities added and removed while the loop runs: spare colliders become spheres, boxes and capsules
// that queries touch exactly as the scene's own, a removed one is touched by nothing (and leaves the
// dynamics world), and none of it allocates.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <memory>
#include <vector>

#include "engine/contact/contact_world.h"
#include "engine/core/error.h"
#include "tests/contact/test_scenes.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::contact {
namespace {

SpawnDesc spawn_desc(const char* name, ShapeType shape, const Pose& X_WC, Motion motion = Motion::kStatic) {
  SpawnDesc d;
  std::strncpy(d.name.data(), name, d.name.size() - 1);
  d.shape = shape;
  d.X_WC = X_WC;
  d.motion = motion;
  return d;
}

// The nearest contact of a sphere at c (radius 8 mm, reach 5 mm), or distance +inf if none.
Contact nearest(const ContactWorld& w, const Vec3& c) {
  std::array<Contact, 8> out{};
  const int n = w.query_sphere(c, 0.008, 0.005, QueryMode::kPerCollider, out);
  Contact best;
  best.distance_m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i)
    if (out[static_cast<size_t>(i)].distance_m < best.distance_m) best = out[static_cast<size_t>(i)];
  return best;
}

TEST(Spawn, ASpawnedPrimitiveIsTouchedAsTheScenesOwnAndARemovedOneByNothing) {
  // the scene's box, and the same box spawned 0.3 m along x: the same queries see the same contacts
  const Vec3 half(0.02, 0.03, 0.01);
  std::vector<ColliderDesc> ds = {test::box("crate", half, Vec3(0, 0, 0.01))};
  WorldParams params;
  params.spawn_slots = 3;
  ContactWorld w(ds, params);
  ASSERT_EQ(w.num_colliders(), 4);
  ASSERT_EQ(w.first_spawn_slot(), 1);
  EXPECT_FALSE(w.active(1));
  EXPECT_EQ(w.find(""), -1);  // spare colliders have no name to find

  SpawnDesc box = spawn_desc("twin", ShapeType::kBox, test::at(Vec3(0.3, 0, 0.01)));
  box.half_extents_m = half;
  box.material = 2;
  SpawnDesc ball = spawn_desc("ball", ShapeType::kSphere, test::at(Vec3(-0.3, 0, 0.05)), Motion::kKinematic);
  ball.radius_m = 0.02;
  SpawnDesc pill = spawn_desc("pill", ShapeType::kCapsule, test::at(Vec3(0, 0.3, 0.05)));
  pill.radius_m = 0.01;
  pill.height_m = 0.04;
  {
    hapticd::test::AllocCounter counter;
    EXPECT_TRUE(w.spawn(1, box));
    EXPECT_TRUE(w.spawn(2, ball));
    EXPECT_TRUE(w.spawn(3, pill));
    EXPECT_EQ(counter.allocations(), 0u);
  }
  EXPECT_FALSE(w.spawn(2, ball));  // taken
  EXPECT_FALSE(w.spawn(0, ball));  // the scene's own collider is not a spare one
  EXPECT_EQ(w.find("twin"), 1);
  EXPECT_EQ(w.name(2), "ball");
  EXPECT_EQ(w.material(1), 2);
  EXPECT_EQ(w.motion(2), Motion::kKinematic);

  for (const Vec3& offset : {Vec3(0.005, 0.01, 0.021), Vec3(0.021, -0.02, 0.015), Vec3(-0.025, 0.035, 0.0)}) {
    const Contact a = nearest(w, Vec3(0, 0, 0.01) + offset), b = nearest(w, Vec3(0.3, 0, 0.01) + offset);
    ASSERT_EQ(a.collider, 0);
    ASSERT_EQ(b.collider, 1);
    EXPECT_NEAR(a.distance_m, b.distance_m, 1e-12);
    EXPECT_NEAR((a.n_W - b.n_W).norm(), 0.0, 1e-12);
  }
  // sphere and capsule: exact distances to their surfaces
  EXPECT_NEAR(nearest(w, Vec3(-0.3, 0, 0.05 + 0.03)).distance_m, 0.03 - 0.02 - 0.008, 1e-12);
  EXPECT_NEAR(nearest(w, Vec3(0, 0.3 + 0.02, 0.05 + 0.02)).distance_m, 0.02 - 0.01 - 0.008, 1e-12);
  // a spawned kinematic body moves like the scene's
  EXPECT_TRUE(w.set_kinematic_pose(2, test::at(Vec3(-0.3, 0.1, 0.05))));
  EXPECT_EQ(nearest(w, Vec3(-0.3, 0, 0.08)).collider, -1);
  EXPECT_NEAR(nearest(w, Vec3(-0.3, 0.1, 0.08)).distance_m, 0.002, 1e-12);

  // removed: touched by nothing, not found, not movable; the slot can be spawned again
  {
    hapticd::test::AllocCounter counter;
    EXPECT_TRUE(w.remove(0));
    EXPECT_TRUE(w.remove(2));
    EXPECT_EQ(counter.allocations(), 0u);
  }
  EXPECT_FALSE(w.remove(0));
  EXPECT_EQ(nearest(w, Vec3(0, 0, 0.03)).collider, -1);
  EXPECT_EQ(w.find("crate"), -1);
  EXPECT_FALSE(w.set_kinematic_pose(2, test::at(Vec3::Zero())));
  SpawnDesc again = spawn_desc("ball2", ShapeType::kSphere, test::at(Vec3(-0.3, 0, 0.05)));
  again.radius_m = 0.02;
  EXPECT_TRUE(w.spawn(2, again));
  EXPECT_EQ(w.find("ball2"), 2);
  EXPECT_NEAR(nearest(w, Vec3(-0.3, 0, 0.08)).distance_m, 0.002, 1e-12);
}

TEST(Spawn, AMeshBuiltOffTheLoopIsTouchedAsTheScenesAndHandedBackWhenReplaced) {
  const TriangleMesh grid = test::grid_mesh(0.1, 20);
  std::vector<ColliderDesc> ds = {test::mesh("ground", grid, Vec3(0, 0, 0))};
  WorldParams params;
  params.spawn_slots = 1;
  ContactWorld w(ds, params);
  PreparedMeshPtr mesh = prepare_mesh(grid);  // on any thread: it allocates
  ASSERT_TRUE(mesh);
  SpawnDesc d = spawn_desc("tile", ShapeType::kMesh, test::at(Vec3(0.5, 0, 0)), Motion::kKinematic);
  {
    hapticd::test::AllocCounter counter;
    ASSERT_TRUE(w.spawn_mesh(1, d, mesh));
    EXPECT_EQ(counter.allocations(), 0u);
  }
  ASSERT_TRUE(mesh);  // holding the slot's previous storage (none), to free off the loop thread
  EXPECT_EQ(mesh_triangles(*mesh), 0);
  EXPECT_EQ(w.num_triangles(), 2 * static_cast<int64_t>(grid.triangles.size()));
  for (const Vec3& offset : {Vec3(0.01, 0.02, 0.005), Vec3(-0.03, 0.01, -0.004), Vec3(0.002, -0.04, 0.009)}) {
    const Contact a = nearest(w, offset), b = nearest(w, Vec3(0.5, 0, 0) + offset);
    ASSERT_EQ(a.collider, 0);
    ASSERT_EQ(b.collider, 1);
    EXPECT_NEAR(a.distance_m, b.distance_m, 1e-12);
    EXPECT_NEAR((a.n_W - b.n_W).norm(), 0.0, 1e-12);
  }
  EXPECT_TRUE(w.set_kinematic_pose(1, test::at(Vec3(0.5, 0, 0.1))));  // a kinematic mesh moves
  EXPECT_NEAR(nearest(w, Vec3(0.5, 0, 0.105)).distance_m, 0.005 - 0.008, 1e-12);

  // removed, then a second mesh into the same slot: the first one's storage comes back
  ASSERT_TRUE(w.remove(1));
  EXPECT_EQ(w.num_triangles(), static_cast<int64_t>(grid.triangles.size()));
  PreparedMeshPtr second = prepare_mesh(test::grid_mesh(0.05, 4));
  ASSERT_TRUE(w.spawn_mesh(1, d, second));
  ASSERT_TRUE(second);
  EXPECT_EQ(mesh_triangles(*second), static_cast<int64_t>(grid.triangles.size()));  // the first mesh, back
  EXPECT_THROW(prepare_mesh(TriangleMesh{}), InputError);
  PreparedMeshPtr none;
  EXPECT_FALSE(w.spawn_mesh(1, d, none));
}

TEST(Spawn, RefusesWhatItCannotBuild) {
  WorldParams params;
  params.spawn_slots = 1;
  ContactWorld w(std::vector<ColliderDesc>{}, params);
  SpawnDesc d = spawn_desc("x", ShapeType::kSphere, Pose::Identity());
  d.radius_m = 0.0;
  EXPECT_FALSE(w.spawn(0, d));  // no size
  d.radius_m = 0.01;
  d.motion = Motion::kDynamic;
  EXPECT_FALSE(w.spawn(0, d));  // dynamic bodies are the scene's only
  d.motion = Motion::kStatic;
  d.shape = ShapeType::kMesh;
  EXPECT_FALSE(w.spawn(0, d));
  d.shape = ShapeType::kSphere;
  d.X_WC.translation().x() = std::nan("");
  EXPECT_FALSE(w.spawn(0, d));
  EXPECT_FALSE(w.active(0));
  d.X_WC = Pose::Identity();
  EXPECT_TRUE(w.spawn(0, d));
}

TEST(Spawn, ARemovedDynamicBodyStopsAndOthersPassThroughWhereItWas) {
  // a box resting on a static slab; the slab is removed: the box falls through where it stood
  std::vector<ColliderDesc> ds = {test::box("slab", Vec3(0.1, 0.1, 0.01), Vec3(0, 0, 0)),
                                  test::box("box", Vec3(0.02, 0.02, 0.02), Vec3(0, 0, 0.03), Motion::kDynamic)};
  ds[1].mass_kg = 0.1;
  ContactWorld w(ds, WorldParams{});
  for (int i = 0; i < 300; ++i) w.step(0.001);
  EXPECT_NEAR(w.pose(1).translation().z(), 0.03, 1e-3);  // held by the slab
  ASSERT_TRUE(w.remove(0));
  for (int i = 0; i < 300; ++i) w.step(0.001);
  EXPECT_LT(w.pose(1).translation().z(), 0.0);  // fell through (0.3 s of free fall: 0.44 m)
  const double z = w.pose(1).translation().z();
  ASSERT_TRUE(w.remove(1));
  for (int i = 0; i < 100; ++i) w.step(0.001);
  EXPECT_EQ(w.pose(1).translation().z(), z);  // removed: no longer moves
}

}  // namespace
}  // namespace hapticd::contact
