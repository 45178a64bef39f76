// Small collider sets shared by the contact and render tests.
#pragma once

#include <vector>

#include "engine/contact/contact_world.h"

namespace hapticd::contact::test {

inline Pose at(const Vec3& p) {
  Pose X = Pose::Identity();
  X.translation() = p;
  return X;
}

// Closed box surface (12 triangles, outward), half extents h, centred at the frame origin.
inline TriangleMesh box_mesh(const Vec3& h) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices_m.push_back(Vec3((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z()));
  // faces as quads (v0 v1 v2 v3 counter-clockwise seen from outside), split along v0-v2
  const int quads[6][4] = {{4, 5, 7, 6}, {0, 2, 3, 1}, {1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3}, {0, 1, 5, 4}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

// Flat grid z = 0 over [-a, a]², n×n cells, 2n² triangles, normal +z.
inline TriangleMesh grid_mesh(double a, int n) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices_m.push_back(Vec3(-a + 2 * a * i / n, -a + 2 * a * j / n, 0.0));
  auto v = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  return m;
}

// UV sphere surface (outward), radius r: 2·stacks·slices triangles (minus the degenerate pole ones).
inline TriangleMesh sphere_mesh(double r, int stacks, int slices) {
  TriangleMesh m;
  for (int s = 0; s <= stacks; ++s) {
    const double th = kPi * s / stacks;
    for (int k = 0; k < slices; ++k) {
      const double ph = 2 * kPi * k / slices;
      m.vertices_m.push_back(r * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
  }
  auto v = [slices](int s, int k) { return s * slices + (k % slices); };
  for (int s = 0; s < stacks; ++s)
    for (int k = 0; k < slices; ++k) {
      if (s > 0) m.triangles.push_back({v(s, k), v(s + 1, k), v(s, k + 1)});
      if (s < stacks - 1) m.triangles.push_back({v(s, k + 1), v(s + 1, k), v(s + 1, k + 1)});
    }
  return m;
}

inline ColliderDesc box(const std::string& name, const Vec3& half, const Vec3& p, Motion motion = Motion::kStatic,
                        double mass = 0.0) {
  ColliderDesc d;
  d.name = name;
  d.shape = ShapeType::kBox;
  d.half_extents_m = half;
  d.X_WC = at(p);
  d.motion = motion;
  d.mass_kg = mass;
  return d;
}

inline ColliderDesc plane(const std::string& name, double z) {
  ColliderDesc d;
  d.name = name;
  d.shape = ShapeType::kPlane;
  d.normal = Vec3::UnitZ();
  d.offset_m = z;
  return d;
}

inline ColliderDesc mesh(const std::string& name, TriangleMesh m, const Vec3& p) {
  ColliderDesc d;
  d.name = name;
  d.shape = ShapeType::kMesh;
  d.mesh = std::move(m);
  d.X_WC = at(p);
  return d;
}

}  // namespace hapticd::contact::test
