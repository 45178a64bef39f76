// ContactWorld: the scene's colliders in Bullet (double precision), queried by fingertip spheres.
//
// This header is Bullet-free: Bullet stays inside engine/contact/*.cpp. A ContactWorld is mutable
// state (poses of kinematic and dynamic bodies change every tick), so it belongs in the per-run Data,
// not in the immutable Model. It is built once, at compile time; queries and steps then allocate
// nothing (proved by tests/contact/contact_alloc_test.cpp).
//
// Query path (why not btCollisionWorld::contactTest): contactTest walks the broadphase with
// btDbvt::collideTV, which builds a heap stack on every call, and reports through manifolds. Instead:
//  - convex primitives (box, sphere, capsule, cylinder): btGjkPairDetector + btGjkEpaPenetrationDepthSolver
//    (both on the stack) between a btSphereShape and the collider shape -> distance, normal, point;
//  - static triangle meshes: btBvhTriangleMeshShape::processAllTriangles over the query box (the BVH
//    walk is stackless) and an exact sphere-triangle closest point per triangle; the internal-edge
//    fix uses Bullet's btTriangleInfoMap, filled by internal_edges.h in O(n log n) (Bullet's own
//    btGenerateInternalEdgeInfo is quadratic on some meshes) (see query notes in contact_world.cpp);
//  - planes: closed form (btStaticPlaneShape is concave and has no GJK support).
// A brute-force AABB test over the colliders replaces the broadphase: scenes have tens of colliders.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/contact/shape.h"
#include "engine/core/math.h"

namespace hapticd::contact {

// One collider; shapes are centred on the collider frame C, capsule/cylinder axes along C's z.
struct ColliderDesc {
  std::string name;
  ShapeType shape = ShapeType::kBox;
  Vec3 half_extents_m = Vec3::Zero();  // box
  double radius_m = 0.0;               // sphere, capsule, cylinder
  double height_m = 0.0;               // cylinder: full height; capsule: distance between cap centres
  Vec3 normal = Vec3::UnitZ();         // plane: points x (frame C) with normal·x = offset_m
  double offset_m = 0.0;
  TriangleMesh mesh;  // mesh (static only)
  Pose X_WC = Pose::Identity();
  Motion motion = Motion::kStatic;
  double mass_kg = 0.0;  // dynamic only
  int material = 0;      // index into the caller's material table
};

struct WorldParams {
  // Collision margin of boxes and cylinders (Bullet rounds their edges by it; faces stay exact).
  // Bullet's default is 4 cm; millimetre work wants well under a millimetre.
  double margin_m = 0.0002;
  Vec3 gravity_W_m_s2 = Vec3(0.0, 0.0, -9.81);
  double friction = 0.6;  // body-body friction in the dynamics world (fingertips use the materials)
  // Rest: once every moving body has stayed below these speeds for rest_s, with no force applied and no
  // kinematic body moved, the world sleeps (its bodies' velocities zeroed, step() skips Bullet) until a
  // force or a kinematic move wakes it. A resting world then costs nothing per tick.
  double rest_speed_m_s = 1e-3;
  double rest_angular_rad_s = 1e-2;
  double rest_s = 0.5;
  // Sphere queries against spheres, boxes and capsules in closed form (the same rounded shapes as
  // Bullet's); false: GJK/EPA on Bullet's shapes, as cylinders always are (the two agree to 1e-9 m).
  bool closed_form_primitives = true;
  // Spare colliders for entities that clients spawn while the loop runs (spawn()), after the scene's own.
  int spawn_slots = 0;
};

// What spawn() puts into a spare collider: a sphere, box or capsule (closed-form queries), static or
// kinematic. Plain values, so it travels in a loop command.
struct SpawnDesc {
  ShapeType shape = ShapeType::kSphere;
  Vec3 half_extents_m = Vec3::Zero();  // box
  double radius_m = 0.0;               // sphere, capsule
  double height_m = 0.0;               // capsule: distance between the cap centres
  Pose X_WC = Pose::Identity();
  Motion motion = Motion::kStatic;  // static or kinematic
  int material = 0;
  std::array<char, 64> name{};  // NUL-terminated, at most 63 bytes
};

// One contact of a query sphere with a collider (or, in per-feature mode, with one mesh triangle).
struct Contact {
  int collider = -1;
  int feature = -1;          // triangle index for meshes in per-feature mode, else -1
  double distance_m = 0;     // signed surface distance: > 0 separated, < 0 penetrating (depth = -distance)
  Vec3 n_W = Vec3::UnitZ();  // unit normal on the collider, pointing from the collider to the sphere
  Vec3 p_W = Vec3::Zero();   // closest point on the collider surface
};

// A mesh collider's arrays, edge map and Bullet BVH, built by prepare_mesh() on any thread (it allocates)
// and handed to ContactWorld::spawn_mesh() on the loop thread (which does not); what spawn_mesh() gives
// back is freed off the loop thread too.
class PreparedMesh;
struct PreparedMeshDeleter {
  void operator()(PreparedMesh* p) const noexcept;
};
using PreparedMeshPtr = std::unique_ptr<PreparedMesh, PreparedMeshDeleter>;
// Throws InputError (no triangles, an index out of range, a degenerate mesh the edge map refuses).
PreparedMeshPtr prepare_mesh(const TriangleMesh& mesh);
int64_t mesh_triangles(const PreparedMesh& mesh);  // what it holds (0: an empty one handed back)

// Where a ContactWorld's start-up went, summed over its mesh colliders (for `hapticd bench mesh`).
struct MeshPrepTimes {
  double bvh_s = 0;        // btBvhTriangleMeshShape: quantized AABB tree
  double weld_s = 0;       // shared-vertex classes
  double edge_info_s = 0;  // internal-edge map (edge sort, angles)
  int64_t welded_positions = 0;
  int64_t shared_edges = 0;
};

// Bullet's own btGenerateInternalEdgeInfo on `mesh` (what the ContactWorld used before; quadratic when
// triangle boxes overlap): seconds, BVH build excluded. For the bench's before/after ratio only.
double bullet_edge_info_seconds(const TriangleMesh& mesh);

enum class QueryMode {
  kPerCollider,  // one contact per collider: the deepest (meshes: nearest triangle, sign from its face)
  kPerFeature,   // meshes report one contact per triangle in reach (convex pieces for proxy constraints)
};

class ContactWorld {
 public:
  ContactWorld(std::span<const ColliderDesc> colliders, const WorldParams& params);  // throws InputError
  ~ContactWorld();
  ContactWorld(const ContactWorld&) = delete;
  ContactWorld& operator=(const ContactWorld&) = delete;

  int num_colliders() const;              // the scene's and the spare ones (active or not)
  int64_t num_triangles() const;          // over all mesh colliders
  int find(std::string_view name) const;  // -1 if absent (or removed)
  const std::string& name(int collider) const;
  Motion motion(int collider) const;
  int material(int collider) const;
  // The collider's material from now on (an index into the caller's table, which the caller checks).
  // False if there is no such collider. Allocation-free: a client's material change, between ticks.
  bool set_material(int collider, int material);

  // Entities clients add and remove while the loop runs. Allocation-free (the spare colliders are built
  // with the world). A removed or spare collider is not touched by queries and is out of the dynamics
  // world (other bodies pass through it); its name stays until a spawn reuses it. Spawned colliders are
  // not part of Bullet's dynamics: the scene's dynamic bodies do not collide with them.
  int first_spawn_slot() const;  // collider index of the first spare collider (= the scene's colliders)
  bool active(int collider) const;
  // Puts d into spare collider `collider` (first_spawn_slot() <= collider < num_colliders(), inactive).
  // False (and nothing changes) otherwise, or when d is not a positive-sized sphere, box or capsule.
  bool spawn(int collider, const SpawnDesc& d);
  // The same with a mesh built by prepare_mesh() (d's shape and sizes are not read). The mesh is taken and
  // `mesh` gets back what the slot held before (an earlier spawned mesh's storage, or an empty one), for
  // the caller to free off the loop thread; on false, `mesh` is left as it was.
  bool spawn_mesh(int collider, const SpawnDesc& d, PreparedMeshPtr& mesh);
  // Takes a collider (the scene's or a spawned one) out of the world. False if it is not active.
  bool remove(int collider);
  bool has_moving_bodies() const;
  const MeshPrepTimes& mesh_prep_times() const;

  // Contacts of the sphere (centre c_W, radius) with every collider whose surface is within `reach`
  // of the sphere (distance_m <= reach; reach = 0 gives touching/penetrating only). Writes at most
  // out.size() contacts (when full, keeps the nearest) and returns how many. Allocation-free.
  int query_sphere(const Vec3& c_W, double radius_m, double reach_m, QueryMode mode, std::span<Contact> out) const;

  Pose pose(int collider) const;
  // Velocity of the material point of a collider at p_W (zero for static colliders).
  Vec3 velocity_at(int collider, const Vec3& p_W) const;
  // Moves a kinematic body (its velocity is derived by Bullet at the next step). False if the
  // collider is not kinematic.
  bool set_kinematic_pose(int collider, const Pose& X_WC);
  bool set_kinematic_pose(std::string_view name, const Pose& X_WC) { return set_kinematic_pose(find(name), X_WC); }
  // Force on a dynamic body at a world point, accumulated until the next step(). No-op otherwise.
  void apply_force(int collider, const Vec3& f_W, const Vec3& p_W);
  Vec3 pending_force(int collider) const;  // accumulated force not yet stepped (for tests)
  // Advances the dynamics world by dt (one fixed step; nothing happens without moving bodies, or while
  // the world sleeps: WorldParams rest_*).
  void step(double dt_s);
  bool asleep() const;  // every moving body at rest and nothing woke it: steps are skipped

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hapticd::contact
