// Sphere queries against every collider type, checked against closed-form depth and normal.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <random>

#include "engine/contact/contact_world.h"
#include "engine/core/error.h"
#include "tests/contact/test_scenes.h"

namespace hapticd::contact {
namespace {

using test::at;

constexpr double kTol_m = 1e-5;  // 0.01 mm, the bound
constexpr double kNormalTol = 1e-6;
constexpr double kR = 0.008;

struct One {
  int n = 0;
  Contact c;
};

One query(const ContactWorld& w, const Vec3& p, double reach = 0.0, double r = kR) {
  std::array<Contact, 8> out{};
  One o;
  o.n = w.query_sphere(p, r, reach, QueryMode::kPerCollider, out);
  if (o.n > 0) o.c = out[0];
  return o;
}

void expect_contact(const One& o, double depth, const Vec3& n, const Vec3& p_surface) {
  ASSERT_EQ(o.n, 1);
  EXPECT_NEAR(-o.c.distance_m, depth, kTol_m);
  EXPECT_NEAR((o.c.n_W - n).norm(), 0.0, kNormalTol) << o.c.n_W.transpose();
  EXPECT_NEAR((o.c.p_W - p_surface).norm(), 0.0, kTol_m) << o.c.p_W.transpose();
}

class BoxTest : public ::testing::TestWithParam<double> {};

TEST_P(BoxTest, FaceEdgeCornerAndDeepInside) {
  WorldParams params;
  params.margin_m = GetParam();
  const ColliderDesc d = test::box("box", Vec3(0.05, 0.04, 0.02), Vec3(0.1, 0.2, 0.3));
  ContactWorld w(std::span(&d, 1), params);
  const Vec3 o(0.1, 0.2, 0.3);
  // face: 5 mm above the top face -> 3 mm deep
  expect_contact(query(w, o + Vec3(0.01, 0.005, 0.025)), 0.003, Vec3::UnitZ(), o + Vec3(0.01, 0.005, 0.02));
  // side face
  expect_contact(query(w, o + Vec3(0.055, 0.01, 0.0)), 0.003, Vec3::UnitX(), o + Vec3(0.05, 0.01, 0.0));
  // centre inside, 5 mm under the top face: depth = 5 + 8 mm (EPA)
  expect_contact(query(w, o + Vec3(0.0, 0.0, 0.015)), 0.013, Vec3::UnitZ(), o + Vec3(0.0, 0.0, 0.02));
  // separated: nothing without reach, the distance with it
  EXPECT_EQ(query(w, o + Vec3(0, 0, 0.03)).n, 0);
  const One far = query(w, o + Vec3(0, 0, 0.03), 0.005);
  ASSERT_EQ(far.n, 1);
  EXPECT_NEAR(far.c.distance_m, 0.002, kTol_m);
  if (GetParam() == 0.0) {  // sharp edges only without a margin (a margin rounds them by its size)
    expect_contact(query(w, o + Vec3(0.053, 0.0, 0.024)), 0.003, Vec3(0.6, 0, 0.8), o + Vec3(0.05, 0.0, 0.02));
    const Vec3 corner = o + Vec3(0.05, 0.04, 0.02);
    const Vec3 dir = Vec3(1, 2, 2) / 3.0;
    expect_contact(query(w, corner + 0.006 * dir), 0.002, dir, corner);
  }
}

INSTANTIATE_TEST_SUITE_P(Margins, BoxTest, ::testing::Values(0.0, 0.0002, 0.001));

TEST(ContactQuery, Plane) {
  const ColliderDesc d = test::plane("floor", 0.01);
  ContactWorld w(std::span(&d, 1), WorldParams{});
  expect_contact(query(w, Vec3(1.0, 2.0, 0.015)), 0.003, Vec3::UnitZ(), Vec3(1.0, 2.0, 0.01));
  expect_contact(query(w, Vec3(-3.0, 0.0, -0.5)), 0.518, Vec3::UnitZ(),
                 Vec3(-3.0, 0.0, 0.01));  // half-space: any depth
  EXPECT_EQ(query(w, Vec3(0, 0, 0.019)).n, 0);
}

TEST(ContactQuery, Sphere) {
  ColliderDesc d;
  d.name = "ball";
  d.shape = ShapeType::kSphere;
  d.radius_m = 0.02;
  d.X_WC = at(Vec3(0.0, 0.1, 0.0));
  ContactWorld w(std::span(&d, 1), WorldParams{});
  const Vec3 dir = Vec3(1, 2, 2) / 3.0;
  const Vec3 c(0.0, 0.1, 0.0);
  expect_contact(query(w, c + 0.024 * dir), 0.004, dir, c + 0.02 * dir);
  expect_contact(query(w, c + 0.005 * dir), 0.023, dir, c + 0.02 * dir);  // centre inside
}

TEST(ContactQuery, CapsuleSideAndCap) {
  ColliderDesc d;
  d.name = "cap";
  d.shape = ShapeType::kCapsule;
  d.radius_m = 0.01;
  d.height_m = 0.04;
  ContactWorld w(std::span(&d, 1), WorldParams{});
  expect_contact(query(w, Vec3(0.015, 0.0, 0.01)), 0.003, Vec3::UnitX(), Vec3(0.01, 0.0, 0.01));
  expect_contact(query(w, Vec3(0.0, 0.0, 0.035)), 0.003, Vec3::UnitZ(), Vec3(0.0, 0.0, 0.03));
  const Vec3 dir = Vec3(0.6, 0.0, 0.8);
  expect_contact(query(w, Vec3(0, 0, 0.02) + 0.016 * dir), 0.002, dir, Vec3(0, 0, 0.02) + 0.01 * dir);
}

// The closed-form queries of spheres, boxes and capsules (WorldParams::closed_form_primitives) against
// GJK/EPA on the same Bullet shapes, at random centres around turned colliders, outside and inside.
TEST(ContactQuery, ClosedFormPrimitivesAgreeWithGjk) {
  std::array<ColliderDesc, 3> d;
  d[0] = test::box("box", Vec3(0.05, 0.03, 0.01), Vec3(0.1, 0.2, 0.3));
  d[1].name = "ball";
  d[1].shape = ShapeType::kSphere;
  d[1].radius_m = 0.02;
  d[2].name = "cap";
  d[2].shape = ShapeType::kCapsule;
  d[2].radius_m = 0.015;
  d[2].height_m = 0.06;
  const Quat turn(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  for (ColliderDesc& c : d) c.X_WC.linear() = turn.toRotationMatrix();
  WorldParams gjk_params;
  gjk_params.closed_form_primitives = false;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.07, 0.07);
  for (const ColliderDesc& c : d) {
    const ContactWorld closed(std::span(&c, 1), WorldParams{});
    const ContactWorld gjk(std::span(&c, 1), gjk_params);
    double worst_distance = 0.0, worst_normal = 0.0, worst_point = 0.0;
    int inside = 0, compared = 0;
    for (int i = 0; i < 3000; ++i) {
      const Vec3 p = c.X_WC.translation() + Vec3(u(rng), u(rng), u(rng));
      const One a = query(closed, p, 0.05), b = query(gjk, p, 0.05);
      ASSERT_EQ(a.n, b.n) << c.name << " at " << p.transpose();
      if (a.n == 0) continue;
      ++compared;
      inside += a.c.distance_m < -kR;
      worst_distance = std::max(worst_distance, std::abs(a.c.distance_m - b.c.distance_m));
      worst_normal = std::max(worst_normal, (a.c.n_W - b.c.n_W).norm());
      worst_point = std::max(worst_point, (a.c.p_W - b.c.p_W).norm());
    }
    std::printf(
        "[ figure ] %s: closed form vs GJK/EPA over %d centres (%d inside): distance %.2e m, normal %.2e, "
        "point %.2e m\n",
        c.name.c_str(), compared, inside, worst_distance, worst_normal, worst_point);
    EXPECT_GT(compared, 500);
    EXPECT_GT(inside, 10);
    EXPECT_LT(worst_distance, 1e-9) << c.name;
    EXPECT_LT(worst_normal, 1e-6) << c.name;
    EXPECT_LT(worst_point, 1e-6) << c.name;
  }
}

TEST(ContactQuery, CylinderSideAndTop) {
  ColliderDesc d;
  d.name = "cyl";
  d.shape = ShapeType::kCylinder;
  d.radius_m = 0.02;
  d.height_m = 0.04;
  ContactWorld w(std::span(&d, 1), WorldParams{});
  expect_contact(query(w, Vec3(0.0, 0.025, 0.0)), 0.003, Vec3::UnitY(), Vec3(0.0, 0.02, 0.0));
  expect_contact(query(w, Vec3(0.005, 0.0, 0.026)), 0.002, Vec3::UnitZ(), Vec3(0.005, 0.0, 0.02));
}

TEST(ContactQuery, BoxMeshMatchesBoxIncludingInternalEdges) {
  const Vec3 h(0.05, 0.04, 0.02), o(0.0, 0.0, 0.1);
  const ColliderDesc d = test::mesh("boxmesh", test::box_mesh(h), o);
  ContactWorld w(std::span(&d, 1), WorldParams{});
  EXPECT_EQ(w.num_triangles(), 12);
  expect_contact(query(w, o + Vec3(0.01, 0.005, 0.025)), 0.003, Vec3::UnitZ(), o + Vec3(0.01, 0.005, 0.02));
  // right above the top face's internal diagonal (from (-x,-y) to (+x,+y)) and one of its vertices
  const Vec3 diag = Vec3(0.025, 0.02, 0.02);
  expect_contact(query(w, o + diag + Vec3(0, 0, 0.004)), 0.004, Vec3::UnitZ(), o + diag);
  // centre inside, 5 mm under the top face
  expect_contact(query(w, o + Vec3(0.001, 0.002, 0.015)), 0.013, Vec3::UnitZ(), o + Vec3(0.001, 0.002, 0.02));
  // centre inside right under the diagonal: the face normal, not an edge normal
  expect_contact(query(w, o + diag - Vec3(0, 0, 0.002)), 0.010, Vec3::UnitZ(), o + diag);
  // a real (convex, external) edge keeps its point normal
  expect_contact(query(w, o + Vec3(0.053, 0.0, 0.024)), 0.003, Vec3(0.6, 0, 0.8), o + Vec3(0.05, 0.0, 0.02));
}

TEST(ContactQuery, FineGridMeshIsAFlatFloorEverywhere) {
  const ColliderDesc d = test::mesh("grid", test::grid_mesh(0.1, 50), Vec3(0, 0, 0));
  ContactWorld w(std::span(&d, 1), WorldParams{});
  EXPECT_EQ(w.num_triangles(), 5000);
  // on a vertex, on an edge, inside a cell; above and below the surface
  for (const Vec3& xy :
       {Vec3(0.004, 0.008, 0), Vec3(0.004, 0.005, 0), Vec3(0.0051, 0.0067, 0), Vec3(0.0123, -0.0311, 0)}) {
    expect_contact(query(w, xy + Vec3(0, 0, 0.005)), 0.003, Vec3::UnitZ(), xy);
  }
  // per-feature mode: every triangle under the sphere, each one with the face normal
  std::array<Contact, 64> out{};
  const int n = w.query_sphere(Vec3(0.004, 0.008, 0.005), kR, 0.0, QueryMode::kPerFeature, out);
  EXPECT_GT(n, 4);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR((out[static_cast<size_t>(i)].n_W - Vec3::UnitZ()).norm(), 0.0, kNormalTol)
        << out[static_cast<size_t>(i)].feature << " " << out[static_cast<size_t>(i)].p_W.transpose();
    EXPECT_NEAR(out[static_cast<size_t>(i)].distance_m, -0.003, kTol_m);
  }
}

TEST(ContactQuery, SphereMeshOutsideDistanceIsToTheFacets) {
  // faceted sphere: from outside along a vertex direction, distance is to that vertex exactly
  const double R = 0.03;
  const ColliderDesc d = test::mesh("ball", test::sphere_mesh(R, 40, 64), Vec3(0, 0, 0));
  ContactWorld w(std::span(&d, 1), WorldParams{});
  EXPECT_GT(w.num_triangles(), 5000 - 200);
  const One o = query(w, Vec3(R + 0.005, 0, 0));  // the equator vertex at (R, 0, 0)
  expect_contact(o, 0.003, Vec3::UnitX(), Vec3(R, 0, 0));
}

TEST(ContactQuery, SeveralCollidersAtOnce) {
  std::vector<ColliderDesc> ds = {test::plane("floor", 0.0),
                                  test::box("wall", Vec3(0.01, 0.1, 0.1), Vec3(0.015, 0, 0.1))};
  ContactWorld w(ds, WorldParams{});
  std::array<Contact, 8> out{};
  // in the corner between floor and wall: 2 mm into each
  const int n = w.query_sphere(Vec3(-0.001, 0.0, 0.006), kR, 0.0, QueryMode::kPerCollider, out);
  ASSERT_EQ(n, 2);
  for (int i = 0; i < 2; ++i) {
    const Contact& c = out[static_cast<size_t>(i)];
    if (c.collider == 0) {
      EXPECT_NEAR(c.distance_m, -0.002, kTol_m);
      EXPECT_NEAR((c.n_W - Vec3::UnitZ()).norm(), 0, kNormalTol);
    } else {
      EXPECT_NEAR(c.distance_m, -0.002, kTol_m);
      EXPECT_NEAR((c.n_W + Vec3::UnitX()).norm(), 0, kNormalTol);
    }
  }
  EXPECT_EQ(w.find("wall"), 1);
  EXPECT_EQ(w.find("nope"), -1);
}

TEST(ContactWorld, RejectsBadColliders) {
  ColliderDesc d = test::box("b", Vec3(0, 1, 1), Vec3::Zero());
  EXPECT_THROW(ContactWorld(std::span(&d, 1), WorldParams{}), InputError);
  d = test::box("b", Vec3(1, 1, 1), Vec3::Zero(), Motion::kDynamic, 0.0);
  EXPECT_THROW(ContactWorld(std::span(&d, 1), WorldParams{}), InputError);
}

TEST(ContactWorld, KinematicPoseMovesTheCollider) {
  ColliderDesc d = test::box("lid", Vec3(0.05, 0.05, 0.01), Vec3::Zero(), Motion::kKinematic);
  ContactWorld w(std::span(&d, 1), WorldParams{});
  EXPECT_EQ(query(w, Vec3(0, 0, 0.115)).n, 0);
  EXPECT_TRUE(w.set_kinematic_pose(0, at(Vec3(0, 0, 0.1))));
  expect_contact(query(w, Vec3(0, 0, 0.115)), 0.003, Vec3::UnitZ(), Vec3(0, 0, 0.11));
  w.step(0.001);
  EXPECT_NEAR(w.velocity_at(0, Vec3(0, 0, 0.11)).z(), 0.1 / 0.001, 1e-6);
}

// A crate dropped on a table comes to rest, the world sleeps (steps skipped: the pose is frozen, not
// jittering), a push wakes it and moves it, and a kinematic move wakes it too; a falling body never sleeps.
TEST(ContactWorld, ARestingWorldSleepsUntilAForceOrAKinematicMoveWakesIt) {
  std::vector<ColliderDesc> ds = {test::plane("floor", 0.0),
                                  test::box("crate", Vec3(0.02, 0.02, 0.02), Vec3(0, 0, 0.021), Motion::kDynamic, 0.1),
                                  test::box("lid", Vec3(0.02, 0.02, 0.005), Vec3(0.3, 0, 0.2), Motion::kKinematic)};
  WorldParams params;
  ContactWorld w(ds, params);
  int steps = 0;
  while (!w.asleep() && steps < 5000) {
    w.step(0.001);
    ++steps;
  }
  ASSERT_TRUE(w.asleep()) << "the crate never came to rest";
  EXPECT_GE(steps, static_cast<int>(params.rest_s / 0.001));
  const Pose X_rest = w.pose(1);
  EXPECT_NEAR(X_rest.translation().z(), 0.02, 1e-3);
  for (int k = 0; k < 1000; ++k) w.step(0.001);
  EXPECT_TRUE(w.asleep());
  EXPECT_EQ(w.pose(1).matrix(), X_rest.matrix()) << "asleep: the steps are skipped";
  EXPECT_EQ(w.velocity_at(1, X_rest.translation()), Vec3::Zero());

  // a push along x wakes it: it slides
  for (int k = 0; k < 100; ++k) {
    w.apply_force(1, Vec3(2.0, 0, 0), X_rest.translation());
    w.step(0.001);
  }
  EXPECT_FALSE(w.asleep());
  EXPECT_GT(w.pose(1).translation().x() - X_rest.translation().x(), 1e-4);

  // asleep again, then a kinematic move wakes the world (the lid's velocity is derived at that step)
  while (!w.asleep() && steps < 20000) {
    w.step(0.001);
    ++steps;
  }
  ASSERT_TRUE(w.asleep());
  EXPECT_TRUE(w.set_kinematic_pose(2, at(Vec3(0.3, 0, 0.21))));
  w.step(0.001);
  EXPECT_FALSE(w.asleep());
  EXPECT_NEAR(w.velocity_at(2, Vec3(0.3, 0, 0.21)).z(), 0.01 / 0.001, 1e-6);
}

TEST(ContactWorld, AFallingBodyDoesNotSleep) {
  ColliderDesc d = test::box("crate", Vec3(0.02, 0.02, 0.02), Vec3(0, 0, 100.0), Motion::kDynamic, 0.1);
  ContactWorld w(std::span(&d, 1), WorldParams{});
  for (int k = 0; k < 2000; ++k) w.step(0.001);
  EXPECT_FALSE(w.asleep());
  EXPECT_LT(w.pose(0).translation().z(), 100.0 - 10.0);  // 2 s of free fall: 19.6 m
}

}  // namespace
}  // namespace hapticd::contact
