// The per-tick query path allocates nothing: GJK/EPA live on the stack, the mesh BVH walk is
// stackless, and no broadphase or manifold is involved. A kinematic step after warm-up neither.
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <vector>

#include "engine/contact/contact_world.h"
#include "tests/contact/test_scenes.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::contact {
namespace {

TEST(ContactAlloc, QueriesAndKinematicStepsAllocateNothing) {
  std::vector<ColliderDesc> ds = {test::plane("floor", 0.0),
                                  test::box("box", Vec3(0.02, 0.02, 0.02), Vec3(0.05, 0, 0.02)),
                                  test::mesh("grid", test::grid_mesh(0.1, 50), Vec3(0, 0, 0.001)),
                                  test::box("lid", Vec3(0.02, 0.02, 0.005), Vec3(-0.05, 0, 0.05), Motion::kKinematic)};
  uint64_t setup_allocations = 0;
  std::unique_ptr<ContactWorld> world;
  {
    hapticd::test::AllocCounter setup;
    world = std::make_unique<ContactWorld>(ds, WorldParams{});
    setup_allocations = setup.allocations();
  }
  // Bullet's own allocations (BVH, bodies) are visible to the counter; the internal-edge map is built on
  // another thread, which this thread's counter does not see.
  EXPECT_GT(setup_allocations, 50u);
  ContactWorld& w = *world;
  std::array<Contact, 32> out{};
  auto tick = [&](int i) {
    const double s = 0.001 * (i % 100);
    int n = 0;
    n += w.query_sphere(Vec3(0.03 + s, 0.0, 0.01), 0.008, 0.002, QueryMode::kPerCollider, out);
    n += w.query_sphere(Vec3(-0.05, s, 0.06), 0.008, 0.002, QueryMode::kPerFeature, out);
    n += w.query_sphere(Vec3(s, 0.01, 0.004), 0.008, 0.002, QueryMode::kPerFeature, out);
    w.set_kinematic_pose(3, test::at(Vec3(-0.05, 0, 0.05 + 0.1 * s)));
    w.step(0.001);
    return n;
  };
  for (int i = 0; i < 200; ++i) tick(i);  // warm-up (Bullet's profiler nodes, pair cache capacity)
  int total = 0;
  hapticd::test::AllocCounter counter;
  for (int i = 0; i < 2000; ++i) total += tick(i);
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_GT(total, 0);
}

}  // namespace
}  // namespace hapticd::contact
