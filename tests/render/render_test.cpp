// Proxy rendering: analytic forces, no pop-through, friction thresholds, continuity and saturation,
// equal and opposite reactions, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "engine/render/render.h"
#include "tests/contact/test_scenes.h"

namespace hapticd::render {
namespace {

using contact::ColliderDesc;
using contact::Motion;
namespace ct = contact::test;

constexpr double kR = 0.008;
constexpr double kK = 500.0;

struct Rig {
  RenderModel model;
  RenderData data;
  Rig(std::vector<ColliderDesc> colliders, Material m = Material{}, RenderParams p = RenderParams{}) {
    model.params = p;
    model.materials = {m};
    data = make_render_data(model, colliders, contact::WorldParams{});
  }
  // one tick with finger 1 (index) at p
  const FingerOutput& tick(const Vec3& p, int finger = 1) {
    auto& in = data.in[static_cast<size_t>(finger)];
    in.active = true;
    in.valid = true;
    in.p_W_tip = p;
    render_fingers(model, data);
    apply_reactions_and_step(model, data);
    return data.out[static_cast<size_t>(finger)];
  }
  // glide from a to b over `ticks` ticks, then hold at b for `hold` ticks
  const FingerOutput& move(const Vec3& a, const Vec3& b, int ticks, int hold = 0,
                           const std::function<void(const FingerOutput&, const Vec3&)>& check = nullptr) {
    for (int i = 1; i <= ticks + hold; ++i) {
      const Vec3 p = a + (b - a) * std::min(1.0, static_cast<double>(i) / ticks);
      const FingerOutput& o = tick(p);
      if (check) check(o, p);
    }
    return data.out[1];
  }
};

// ≤ 1 % force error against closed-form cases (after the onset ramp)
void expect_force(const Vec3& f, const Vec3& expected) {
  EXPECT_LE((f - expected).norm(), 0.01 * expected.norm()) << f.transpose() << " vs " << expected.transpose();
}

TEST(Render, PressOnPlaneBoxMeshAndSphereGivesSpringForce) {
  RenderParams p;
  p.max_force_N = 100.0;                        // keep the knee out of the way
  for (double depth : {0.0005, 0.002, 0.02}) {  // 20 mm: deeper than the fingertip radius
    {
      Rig rig({ct::plane("floor", 0.0)}, Material{}, p);
      const auto& o = rig.move(Vec3(0, 0, 0.02), Vec3(0.001, 0.002, kR - depth), 100, 50);
      EXPECT_TRUE(o.contact);
      expect_force(o.f_W, Vec3(0, 0, kK * depth));
      EXPECT_NEAR(o.depth_m, depth, 1e-9);
      EXPECT_NEAR(o.p_W_proxy.z(), kR, 1e-9);
    }
    {
      Rig rig({ct::box("box", Vec3(0.05, 0.05, 0.03), Vec3(0, 0, -0.03))}, Material{}, p);
      expect_force(rig.move(Vec3(0.01, 0, 0.02), Vec3(0.01, 0, kR - depth), 100, 50).f_W, Vec3(0, 0, kK * depth));
    }
    {
      Rig rig({ct::mesh("grid", ct::grid_mesh(0.1, 50), Vec3::Zero())}, Material{}, p);
      expect_force(rig.move(Vec3(0.004, 0.008, 0.02), Vec3(0.004, 0.008, kR - depth), 100, 50).f_W,
                   Vec3(0, 0, kK * depth));
    }
    {
      ColliderDesc ball;
      ball.name = "ball";
      ball.shape = contact::ShapeType::kSphere;
      ball.radius_m = 0.03;
      Rig rig({ball}, Material{}, p);
      const Vec3 dir = Vec3(1, 2, 2) / 3.0;
      const Vec3 target = (0.03 + kR - depth) * dir;
      const auto& o = rig.move(0.06 * dir, target, 100, 50);
      expect_force(o.f_W, kK * depth * dir);
      EXPECT_NEAR(o.p_W_proxy.norm(), 0.03 + kR, 1e-6);
    }
  }
}

TEST(Render, ConcaveCornerBetweenTwoObjects) {
  RenderParams p;
  p.max_force_N = 100.0;
  // floor z = 0 and a wall box whose face is at x = 0.03
  Rig rig({ct::plane("floor", 0.0), ct::box("wall", Vec3(0.01, 0.1, 0.1), Vec3(0.04, 0, 0.1))}, Material{}, p);
  const Vec3 target(0.03 - kR + 0.003, 0.0, kR - 0.002);
  const auto& o = rig.move(Vec3(0.0, 0.0, 0.03), target, 200, 50);
  EXPECT_EQ(o.num_constraints, 2);
  expect_force(o.f_W, kK * Vec3(-0.003, 0, 0.002));
}

TEST(Render, StaysOnTheSurfaceItTouchedWhenSinkingDeep) {
  RenderParams p;
  p.max_force_N = 1e6;
  Rig rig({ct::box("block", Vec3(0.05, 0.05, 0.05), Vec3(0, 0, -0.05))}, Material{}, p);
  // 9 cm into a 10 cm block: a penalty method would have flipped to the bottom face
  const auto& o = rig.move(Vec3(0.01, 0.0, 0.02), Vec3(0.01, 0.0, -0.09 + kR), 300, 20);
  EXPECT_NEAR(o.p_W_proxy.z(), kR, 1e-9);
  EXPECT_GT(o.f_W.z(), 0.0);
  expect_force(o.f_W, Vec3(0, 0, kK * 0.09));
}

class PopThrough : public ::testing::TestWithParam<std::tuple<bool, double>> {};

TEST_P(PopThrough, ThinPlateHoldsAtHighSpeed) {
  const auto [use_mesh, speed] = GetParam();
  const Vec3 half(0.05, 0.05, 0.0015);  // 3 mm plate, top face at z = 0.003
  const Vec3 centre(0, 0, 0.0015);
  ColliderDesc plate = use_mesh ? ct::mesh("plate", ct::box_mesh(half), centre) : ct::box("plate", half, centre);
  Rig rig({plate});
  const double dt = rig.model.dt_s;
  const Vec3 start(0.002, 0.003, 0.05);
  int below = 0;
  for (int i = 0; i < 200; ++i) {  // straight down at `speed`, far through the plate
    const Vec3 tip = start - Vec3(0, 0, speed * dt * i);
    const auto& o = rig.tick(tip);
    EXPECT_GE(o.p_W_proxy.z(), 0.003 + kR - 1e-9) << "tick " << i;
    if (tip.z() < 0.0) {
      ++below;
      EXPECT_TRUE(o.contact);
      EXPECT_GT(o.f_W.z(), 0.0);
      EXPECT_NEAR(o.f_W.norm(), rig.model.params.max_force_N, 0.02);
      EXPECT_LE(o.f_W.norm(), rig.model.params.max_force_N);
    }
  }
  EXPECT_GT(below, 20);
}

INSTANTIATE_TEST_SUITE_P(BoxAndMesh, PopThrough, ::testing::Combine(::testing::Bool(), ::testing::Values(2.0, 10.0)));

TEST(Render, FrictionSticksBelowMuStaticAndSlidesAtMuDynamic) {
  Material m;
  m.static_friction = 0.6;
  m.dynamic_friction = 0.4;
  RenderParams p;
  p.max_force_N = 100.0;
  Rig rig({ct::plane("floor", 0.0)}, m, p);
  const double depth = 0.002;  // f_n = 1 N
  const Vec3 down(0, 0, kR - depth);
  rig.move(Vec3(0, 0, 0.02), down, 100, 50);
  const Vec3 stuck = rig.data.out[1].p_W_proxy;
  // slide slowly along +x (0.1 mm per tick, offsets 0.05, 0.15, ... mm) for 5 mm
  double peak_ratio = 0.0, first_slip_offset = -1.0;
  double ratio_at_end = 0.0;
  for (int i = 0; i < 50; ++i) {
    const double offset = 1e-4 * i + 5e-5;
    const auto& o = rig.tick(down + Vec3(offset, 0, 0));
    const double fn = o.f_W.z(), ft = std::hypot(o.f_W.x(), o.f_W.y());
    EXPECT_NEAR(fn, kK * depth, 1e-6);
    EXPECT_LE(o.f_W.x(), 0.0);  // friction opposes the motion
    if (!o.slipping) {
      EXPECT_LE(ft / fn, 0.6 + 1e-9);
      EXPECT_NEAR((o.p_W_proxy - stuck).norm(), 0.0, 1e-12);  // sticking: the proxy does not move
      peak_ratio = std::max(peak_ratio, ft / fn);
    } else if (first_slip_offset < 0) {
      first_slip_offset = offset;
    }
    ratio_at_end = ft / fn;
  }
  // sticks while the offset is under μ_s·depth = 1.2 mm, slips at the first offset above it
  EXPECT_NEAR(first_slip_offset, 0.00125, 1e-9);
  EXPECT_NEAR(peak_ratio, 0.575, 1e-9);  // the last sticking offset, 1.15 mm
  EXPECT_NEAR(ratio_at_end, 0.4, 0.4 * 0.01);
  // stop: it sticks again where it is
  const auto& o = rig.move(rig.data.in[1].p_W_tip, rig.data.in[1].p_W_tip, 1, 5);
  EXPECT_FALSE(o.slipping);
}

TEST(Render, ForceIsContinuousAndSaturatesSmoothly) {
  Rig rig({ct::plane("floor", 0.0)});
  const RenderParams& p = rig.model.params;
  double prev = 0.0, max_jump = 0.0;
  bool reached_knee = false;
  // from 5 mm above to 10 mm deep at 10 mm/s
  rig.move(Vec3(0, 0, kR + 0.005), Vec3(0, 0, kR - 0.010), 1500, 0, [&](const FingerOutput& o, const Vec3&) {
    const double f = o.f_W.norm();
    EXPECT_LE(f, p.max_force_N);
    EXPECT_GE(f, prev - 1e-12);  // monotonic while pressing
    max_jump = std::max(max_jump, f - prev);
    reached_knee = reached_knee || o.saturated;
    prev = f;
  });
  EXPECT_TRUE(reached_knee);
  EXPECT_LE(max_jump, 0.02);  // no jumps: the onset ramp plus the spring's k·Δx per tick
  EXPECT_GT(prev, 0.99 * p.max_force_N);
  // the knee itself: identity below, C¹ at the knee, bounded
  const double fk = p.knee_fraction * p.max_force_N;
  EXPECT_EQ(saturate(Vec3(0, 0, fk), p).z(), fk);
  const double h = 1e-6;
  const double slope = (saturate(Vec3(0, 0, fk + h), p).z() - saturate(Vec3(0, 0, fk), p).z()) / h;
  EXPECT_NEAR(slope, 1.0, 1e-4);
  EXPECT_LE(saturate(Vec3(0, 0, 1e9), p).z(), p.max_force_N);
  EXPECT_EQ(onset_gain(0.0, 0.005), 0.0);
  EXPECT_EQ(onset_gain(0.005, 0.005), 1.0);
}

TEST(Render, ForceInFingertipFrame) {
  RenderParams p;
  p.max_force_N = 100.0;
  Rig rig({ct::plane("floor", 0.0)}, Material{}, p);
  // fingertip frame rotated 90° about x: world +z is fingertip +y
  rig.data.in[1].q_W_tip = Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitX()));
  const auto& o = rig.move(Vec3(0, 0, 0.02), Vec3(0, 0, kR - 0.001), 50, 20);
  EXPECT_NEAR((o.f_G - Vec3(0, kK * 0.001, 0)).norm(), 0.0, 1e-9);
}

TEST(Render, ReactionOnDynamicBodyIsEqualAndOpposite) {
  ColliderDesc cube = ct::box("cube", Vec3(0.02, 0.02, 0.02), Vec3(0, 0, 0.02), Motion::kDynamic, 0.05);
  Rig rig({ct::plane("floor", 0.0), cube});
  // push the cube's -x face toward +x
  Vec3 tip(-0.02 - kR - 0.005, 0, 0.02);
  double x_start = rig.data.world->pose(1).translation().x();
  for (int i = 0; i < 400; ++i) {
    tip.x() += 0.0001;
    auto& in = rig.data.in[1];
    in.active = in.valid = true;
    in.p_W_tip = tip;
    render_fingers(rig.model, rig.data);
    apply_reactions(rig.data);
    const FingerOutput& o = rig.data.out[1];
    if (o.contact && o.collider == 1) {
      EXPECT_NEAR((rig.data.world->pending_force(1) + o.f_W).norm(), 0.0, 1e-12);
    }
    rig.data.world->step(rig.model.dt_s);
  }
  EXPECT_GT(rig.data.world->pose(1).translation().x() - x_start, 0.005);  // it was pushed along
}

TEST(Render, TwoFingersLiftALightObject) {
  Material m;
  m.stiffness_N_m = 500;
  m.static_friction = 1.0;
  m.dynamic_friction = 0.8;
  ColliderDesc cube = ct::box("cube", Vec3(0.015, 0.015, 0.015), Vec3(0, 0, 0.015), Motion::kDynamic, 0.02);
  Rig rig({ct::plane("floor", 0.0), cube}, m);
  auto set = [&](int f, const Vec3& p) {
    auto& in = rig.data.in[static_cast<size_t>(f)];
    in.active = in.valid = true;
    in.p_W_tip = p;
  };
  const double squeeze = 0.002;  // each finger 2 mm into its face: 1 N grip per side
  for (int i = 0; i <= 1500; ++i) {
    const double close = std::min(1.0, i / 300.0);                       // approach and squeeze
    const double lift = std::clamp((i - 500) / 700.0, 0.0, 1.0) * 0.03;  // then lift 3 cm
    const double x = 0.015 + kR + 0.01 * (1 - close) - squeeze * close;
    set(0, Vec3(-x, 0, 0.015 + lift));  // thumb
    set(1, Vec3(x, 0, 0.015 + lift));   // index
    render_fingers(rig.model, rig.data);
    apply_reactions_and_step(rig.model, rig.data);
  }
  const double z = rig.data.world->pose(1).translation().z();
  EXPECT_GT(z, 0.015 + 0.02) << "the cube should have been lifted by ~3 cm, z = " << z;
}

TEST(Render, Deterministic) {
  auto run = [] {
    ColliderDesc cube = ct::box("cube", Vec3(0.02, 0.02, 0.02), Vec3(0, 0, 0.02), Motion::kDynamic, 0.05);
    Material m;
    m.static_friction = 0.5;
    m.dynamic_friction = 0.3;
    m.damping_Ns_m = 1.0;
    Rig rig({ct::plane("floor", 0.0), cube, ct::mesh("grid", ct::grid_mesh(0.05, 20), Vec3(0.1, 0, 0.001))}, m);
    std::vector<double> trace;
    for (int i = 0; i < 600; ++i) {
      const double t = i * 1e-3;
      rig.tick(Vec3(-0.035 + 0.03 * t, 0.01 * std::sin(10 * t), 0.02 - 0.005 * t), 1);
      rig.tick(Vec3(0.1 + 0.02 * std::sin(5 * t), 0, 0.012 - 0.01 * t), 2);
      for (int f : {1, 2})
        for (int k = 0; k < 3; ++k) trace.push_back(rig.data.out[static_cast<size_t>(f)].f_W(k));
    }
    return trace;
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;  // bitwise
}

TEST(Render, TrackingLossGivesZeroForce) {
  Rig rig({ct::plane("floor", 0.0)});
  rig.move(Vec3(0, 0, 0.02), Vec3(0, 0, kR - 0.002), 50, 20);
  EXPECT_GT(rig.data.out[1].f_W.norm(), 0.5);
  rig.data.in[1].valid = false;
  render_fingers(rig.model, rig.data);
  EXPECT_EQ(rig.data.out[1].f_W.norm(), 0.0);
}

}  // namespace
}  // namespace hapticd::render
