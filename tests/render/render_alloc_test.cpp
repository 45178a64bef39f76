// Five fingers rendering against primitives, a 5,000-triangle mesh and a dynamic body, with the
// dynamics world stepping: no heap allocation per tick once warm (Bullet included).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/render/render.h"
#include "tests/contact/test_scenes.h"
#include "tests/support/alloc_counter.h"

namespace hapticd::render {
namespace {

namespace ct = contact::test;

TEST(RenderAlloc, FiveFingersPerTickAllocateNothing) {
  RenderModel model;
  Material m;
  m.static_friction = 0.5;
  m.dynamic_friction = 0.3;
  m.damping_Ns_m = 0.5;
  model.materials = {m};
  std::vector<contact::ColliderDesc> cs = {
      ct::plane("floor", 0.0), ct::mesh("grid", ct::grid_mesh(0.1, 50), Vec3(0.2, 0, 0.001)),
      ct::box("cube", Vec3(0.02, 0.02, 0.02), Vec3(0, 0.1, 0.02), contact::Motion::kDynamic, 0.05),
      ct::box("lid", Vec3(0.02, 0.02, 0.005), Vec3(0, -0.1, 0.03), contact::Motion::kKinematic)};
  RenderData data = make_render_data(model, cs, contact::WorldParams{});
  auto tick = [&](int i) {
    const double t = i * 1e-3;
    const Vec3 starts[kNumFingers] = {Vec3(0.2, 0, 0.01), Vec3(0.21, 0.01, 0.012), Vec3(-0.03, 0.1, 0.02),
                                      Vec3(0, -0.1, 0.045), Vec3(0.05, 0.05, 0.01)};
    for (int f = 0; f < kNumFingers; ++f) {
      auto& in = data.in[static_cast<size_t>(f)];
      in.active = in.valid = true;
      in.p_W_tip = starts[f] + Vec3(0.02 * std::sin(3 * t + f), 0.01 * std::cos(2 * t), -0.006 * (1 + std::sin(5 * t)));
    }
    data.world->set_kinematic_pose(3, ct::at(Vec3(0, -0.1, 0.03 + 0.005 * std::sin(t))));
    render_fingers(model, data);
    apply_reactions_and_step(model, data);
  };
  for (int i = 0; i < 500; ++i) tick(i);
  int contacts = 0;
  hapticd::test::AllocCounter counter;
  for (int i = 500; i < 3000; ++i) {
    tick(i);
    for (const auto& o : data.out) contacts += o.contact ? 1 : 0;
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_GT(contacts, 2500);
}

}  // namespace
}  // namespace hapticd::render
