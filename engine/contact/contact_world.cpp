// ContactWorld: Bullet objects and the fingertip-sphere queries. See contact_world.h for the why.
#include "engine/contact/contact_world.h"

#include <BulletCollision/CollisionDispatch/btInternalEdgeUtility.h>
#include <BulletCollision/CollisionShapes/btTriangleInfoMap.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <btBulletCollisionCommon.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <future>
#include <limits>

#include "engine/contact/internal_edges.h"
#include "engine/core/error.h"

static_assert(sizeof(btScalar) == sizeof(double), "Bullet must be the double-precision build (bullet-float64)");

namespace hapticd::contact {
namespace {

btVector3 bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
Vec3 eig(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

btTransform bt(const Pose& X) {
  const Mat3 R = X.linear();
  const btMatrix3x3 B(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(B, bt(Vec3(X.translation())));
}
Pose eig(const btTransform& T) {
  Pose X = Pose::Identity();
  const btMatrix3x3& B = T.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = B[r][c];
  X.translation() = eig(T.getOrigin());
  return X;
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection §5.1.5). `region`:
// 0 face, 1 edge ab (V0V1), 2 edge bc (V1V2), 3 edge ca (V2V0), 4 vertex a, 5 vertex b, 6 vertex c.
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int& region) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) {
    region = 4;
    return a;
  }
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) {
    region = 5;
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    region = 1;
    return a + ab * (d1 / (d1 - d3));
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) {
    region = 6;
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    region = 3;
    return a + ac * (d2 / (d2 - d6));
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    region = 2;
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  region = 0;
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Keeps the `cap` nearest contacts in out[0..count).
void push_nearest(std::span<Contact> out, int& count, const Contact& c) {
  if (out.empty()) return;
  if (count < static_cast<int>(out.size())) {
    out[static_cast<size_t>(count++)] = c;
    return;
  }
  int worst = 0;
  for (int i = 1; i < count; ++i)
    if (out[static_cast<size_t>(i)].distance_m > out[static_cast<size_t>(worst)].distance_m) worst = i;
  if (c.distance_m < out[static_cast<size_t>(worst)].distance_m) out[static_cast<size_t>(worst)] = c;
}

// Bullet allocates with malloc by default; route it through the global operator new so that the
// whole process has one heap story (and tests/support's allocation counter sees Bullet too).
void* bullet_alloc(size_t size) { return ::operator new(size); }
void bullet_free(void* p) { ::operator delete(p); }
void route_bullet_allocations() {
  static const bool done = [] {
    btAlignedAllocSetCustom(bullet_alloc, bullet_free);
    return true;
  }();
  (void)done;
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A mesh as Bullet reads it: xyz per vertex, 3 indices per triangle.
void flatten(const TriangleMesh& mesh, std::vector<double>& vertices, std::vector<int>& indices) {
  vertices.reserve(mesh.vertices_m.size() * 3);
  for (const Vec3& v : mesh.vertices_m) vertices.insert(vertices.end(), {v.x(), v.y(), v.z()});
  indices.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles) indices.insert(indices.end(), {t[0], t[1], t[2]});
}

// Bullet keeps pointers into vertices and indices: they must outlive the array.
std::unique_ptr<btTriangleIndexVertexArray> index_vertex_array(const std::vector<double>& vertices,
                                                               const std::vector<int>& indices) {
  btIndexedMesh part;
  part.m_numTriangles = static_cast<int>(indices.size() / 3);
  part.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(indices.data());
  part.m_triangleIndexStride = 3 * sizeof(int);
  part.m_numVertices = static_cast<int>(vertices.size() / 3);
  part.m_vertexBase = reinterpret_cast<const unsigned char*>(vertices.data());
  part.m_vertexStride = 3 * sizeof(double);
  part.m_indexType = PHY_INTEGER;
  part.m_vertexType = PHY_DOUBLE;
  auto array = std::make_unique<btTriangleIndexVertexArray>();
  array->addIndexedMesh(part, PHY_INTEGER);
  return array;
}

// Bullet's thresholds are for metre-sized triangles (a 4 mm triangle counts as zero-area): rescaled
// to millimetre work.
void set_edge_thresholds(btTriangleInfoMap& map) {
  map.m_zeroAreaThreshold = 1e-24;     // m^4 (squared cross product)
  map.m_equalVertexThreshold = 1e-14;  // m^2: vertices within 0.1 µm are shared
}

}  // namespace

// A mesh collider's arrays (Bullet keeps pointers into them), edge map and BVH shape.
struct MeshStorage {
  std::vector<double> vertices;
  std::vector<int> indices;
  std::unique_ptr<btTriangleIndexVertexArray> array;
  std::unique_ptr<btTriangleInfoMap> edge_info;
  std::unique_ptr<btCollisionShape> shape;  // a btBvhTriangleMeshShape
  int64_t triangles = 0;
};

class PreparedMesh {
 public:
  MeshStorage storage;
};

void PreparedMeshDeleter::operator()(PreparedMesh* p) const noexcept { delete p; }

namespace {
// Builds a mesh's storage (allocates; any thread); adds its preparation times to `prep`. InputError.
void build_mesh(const TriangleMesh& mesh, MeshStorage& m, MeshPrepTimes& prep) {
  if (mesh.triangles.empty()) throw InputError("mesh has no triangles");
  const auto nv = static_cast<int32_t>(mesh.vertices_m.size());
  for (const auto& t : mesh.triangles)
    for (int32_t i : t)
      if (i < 0 || i >= nv) throw InputError("mesh triangle index out of range");
  flatten(mesh, m.vertices, m.indices);
  m.array = index_vertex_array(m.vertices, m.indices);
  m.edge_info = std::make_unique<btTriangleInfoMap>();
  set_edge_thresholds(*m.edge_info);
  // The edge map needs only the arrays: it is built on a second core while Bullet builds the BVH
  // (deferred to get(), i.e. run after the BVH, if no thread can be started).
  auto edges = std::async(std::launch::async | std::launch::deferred,
                          [&m] { return generate_internal_edge_info(m.vertices, m.indices, *m.edge_info); });
  const auto t0 = Clock::now();
  auto s = std::make_unique<btBvhTriangleMeshShape>(m.array.get(), true, true);
  prep.bvh_s += seconds_since(t0);
  s->setMargin(0.0);
  const InternalEdgeStats e = edges.get();  // rethrows its InputError
  prep.weld_s += e.weld_s;
  prep.edge_info_s += e.edges_s;
  prep.welded_positions += e.positions;
  prep.shared_edges += e.shared_edges;
  s->setTriangleInfoMap(m.edge_info.get());
  m.triangles = static_cast<int64_t>(mesh.triangles.size());
  m.shape = std::move(s);
}
}  // namespace

PreparedMeshPtr prepare_mesh(const TriangleMesh& mesh) {
  route_bullet_allocations();
  PreparedMeshPtr p(new PreparedMesh);
  MeshPrepTimes prep;
  build_mesh(mesh, p->storage, prep);
  return p;
}

int64_t mesh_triangles(const PreparedMesh& mesh) { return mesh.storage.triangles; }

double bullet_edge_info_seconds(const TriangleMesh& mesh) {
  route_bullet_allocations();
  std::vector<double> vertices;
  std::vector<int> indices;
  flatten(mesh, vertices, indices);
  const auto array = index_vertex_array(vertices, indices);
  btBvhTriangleMeshShape shape(array.get(), true, true);
  btTriangleInfoMap map;
  set_edge_thresholds(map);
  const auto t0 = Clock::now();
  btGenerateInternalEdgeInfo(&shape, &map);
  return seconds_since(t0);
}

struct ContactWorld::Impl {
  struct Collider {
    std::string name;
    ShapeType shape = ShapeType::kBox;
    Motion motion = Motion::kStatic;
    int material = 0;
    Vec3 plane_normal_C = Vec3::UnitZ();
    double plane_offset_m = 0;
    std::unique_ptr<btCollisionShape> bt_shape;  // a mesh's: in `mesh` (mesh.shape)
    std::unique_ptr<btRigidBody> body;
    MeshStorage mesh;                               // meshes only
    std::unique_ptr<btCollisionShape> placeholder;  // a spawn slot's body shape while it is not a mesh
    // the exact geometry of a sphere, box or capsule, for the closed-form query (query_primitive):
    // a core (point, box, segment along z) and the radius that rounds it (Bullet's margin)
    Vec3 core_half_extents_m = Vec3::Zero();  // box: half extents less the margin; capsule: (0, 0, half height)
    double round_m = 0.0;                     // sphere and capsule: radius; box: margin
    bool active = true;                       // false: removed, or a spare collider not spawned yet (queries skip it)
    bool spare = false;                       // a spawn slot: always the closed-form query, its box from the core
  };

  WorldParams params;
  MeshPrepTimes prep;
  std::vector<Collider> colliders;
  int first_spare = 0;  // colliders[first_spare ...]: the spawn slots
  bool moving = false;
  // rest (WorldParams rest_*): how long every moving body has been at rest, whether the world sleeps,
  // and whether a force or a kinematic move since the last step wakes it
  double rest_time_s = 0.0;
  bool asleep = false;
  bool woken = false;
  bool all_at_rest() const;
  // spawn, spawn_mesh: spare collider i if it is free and d is a body it can hold (static or kinematic,
  // finite pose, a material), else nullptr; then its name, pose, motion and material from d, active
  Collider* free_slot(int i, const SpawnDesc& d);
  void occupy(Collider& c, const SpawnDesc& d);
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};

  ~Impl() {
    for (auto& c : colliders)
      if (c.body) world.removeRigidBody(c.body.get());
  }

  void query_convex(int index, const btTransform& X_WC, const Vec3& c_W, double radius, double reach,
                    std::span<Contact> out, int& count) const;
  void query_primitive(int index, const btTransform& X_WC, const Vec3& c_W, double radius, double reach,
                       std::span<Contact> out, int& count) const;
  void query_mesh(int index, const btTransform& X_WC, const Vec3& c_W, double radius, double reach, QueryMode mode,
                  std::span<Contact> out, int& count) const;
};

ContactWorld::ContactWorld(std::span<const ColliderDesc> descs, const WorldParams& params)
    : impl_((route_bullet_allocations(), std::make_unique<Impl>())) {
  Impl& w = *impl_;
  w.params = params;
  w.world.setGravity(bt(params.gravity_W_m_s2));
  w.colliders.reserve(descs.size());
  for (const ColliderDesc& d : descs) {
    Impl::Collider c;
    c.name = d.name;
    c.shape = d.shape;
    c.motion = d.motion;
    c.material = d.material;
    auto bad = [&](const std::string& what) { throw InputError("collider '" + d.name + "': " + what); };
    switch (d.shape) {
      case ShapeType::kBox: {
        if ((d.half_extents_m.array() <= 0).any()) bad("box half extents must be > 0");
        auto s = std::make_unique<btBoxShape>(bt(d.half_extents_m));
        s->setMargin(std::min(params.margin_m, d.half_extents_m.minCoeff() * 0.5));
        c.round_m = s->getMargin();
        c.core_half_extents_m = d.half_extents_m - Vec3::Constant(c.round_m);  // Bullet's box: core ⊕ margin
        c.bt_shape = std::move(s);
        break;
      }
      case ShapeType::kSphere:
        if (d.radius_m <= 0) bad("sphere radius must be > 0");
        c.bt_shape = std::make_unique<btSphereShape>(d.radius_m);  // radius is its margin: exact
        c.round_m = d.radius_m;
        break;
      case ShapeType::kCapsule:
        if (d.radius_m <= 0 || d.height_m < 0) bad("capsule needs radius > 0 and height >= 0");
        c.bt_shape = std::make_unique<btCapsuleShapeZ>(d.radius_m, d.height_m);  // segment + margin: exact
        c.round_m = d.radius_m;
        c.core_half_extents_m = Vec3(0.0, 0.0, 0.5 * d.height_m);
        break;
      case ShapeType::kCylinder: {
        if (d.radius_m <= 0 || d.height_m <= 0) bad("cylinder needs radius > 0 and height > 0");
        auto s = std::make_unique<btCylinderShapeZ>(btVector3(d.radius_m, d.radius_m, 0.5 * d.height_m));
        s->setMargin(std::min(params.margin_m, 0.25 * std::min(d.radius_m, d.height_m)));
        c.bt_shape = std::move(s);
        break;
      }
      case ShapeType::kPlane: {
        if (d.normal.norm() < 1e-12) bad("plane normal must be non-zero");
        if (d.motion == Motion::kDynamic) bad("a plane cannot be dynamic");
        const double len = d.normal.norm();
        c.plane_normal_C = d.normal / len;
        c.plane_offset_m = d.offset_m / len;
        c.bt_shape = std::make_unique<btStaticPlaneShape>(bt(c.plane_normal_C), c.plane_offset_m);
        break;
      }
      case ShapeType::kMesh: {
        if (d.motion == Motion::kDynamic)
          bad("triangle meshes are static or kinematic only (use primitives for dynamic bodies)");
        try {
          build_mesh(d.mesh, c.mesh, w.prep);
        } catch (const InputError& e) {
          bad(e.what());
        }
        c.bt_shape = std::move(c.mesh.shape);
        break;
      }
    }
    const double mass = d.motion == Motion::kDynamic ? d.mass_kg : 0.0;
    if (d.motion == Motion::kDynamic && !(d.mass_kg > 0)) bad("dynamic bodies need mass > 0");
    btVector3 inertia(0, 0, 0);
    if (mass > 0) c.bt_shape->calculateLocalInertia(mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, c.bt_shape.get(), inertia);
    info.m_startWorldTransform = bt(d.X_WC);
    info.m_friction = params.friction;
    c.body = std::make_unique<btRigidBody>(info);
    if (d.motion == Motion::kKinematic) {
      c.body->setCollisionFlags(c.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    }
    if (d.motion != Motion::kStatic) {
      c.body->setActivationState(DISABLE_DEACTIVATION);
      w.moving = true;
    }
    w.world.addRigidBody(c.body.get());
    w.colliders.push_back(std::move(c));
  }
  w.first_spare = static_cast<int>(w.colliders.size());
  for (int k = 0; k < params.spawn_slots; ++k) {
    Impl::Collider c;
    c.name.reserve(64);  // spawn() assigns at most 63 bytes: no allocation
    c.shape = ShapeType::kSphere;
    c.motion = Motion::kStatic;
    c.active = false;
    c.spare = true;
    c.round_m = 0.001;
    c.placeholder = std::make_unique<btSphereShape>(0.001);
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, c.placeholder.get(), btVector3(0, 0, 0));
    c.body = std::make_unique<btRigidBody>(info);
    c.body->setCollisionFlags(c.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT |
                              btCollisionObject::CF_NO_CONTACT_RESPONSE);
    c.body->setActivationState(DISABLE_SIMULATION);
    // in the world (for its transform and velocity bookkeeping) but in no collision group: never paired
    w.world.addRigidBody(c.body.get(), 0, 0);
    w.colliders.push_back(std::move(c));
  }
}

ContactWorld::~ContactWorld() = default;

int ContactWorld::num_colliders() const { return static_cast<int>(impl_->colliders.size()); }
int64_t ContactWorld::num_triangles() const {
  int64_t n = 0;
  for (const auto& c : impl_->colliders) n += c.active && c.shape == ShapeType::kMesh ? c.mesh.triangles : 0;
  return n;
}
int ContactWorld::first_spawn_slot() const { return impl_->first_spare; }
bool ContactWorld::active(int i) const {
  return i >= 0 && i < num_colliders() && impl_->colliders[static_cast<size_t>(i)].active;
}

ContactWorld::Impl::Collider* ContactWorld::Impl::free_slot(int i, const SpawnDesc& d) {
  if (i < first_spare || i >= static_cast<int>(colliders.size()) || colliders[static_cast<size_t>(i)].active)
    return nullptr;
  if (d.motion == Motion::kDynamic || !d.X_WC.matrix().allFinite() || d.material < 0) return nullptr;
  return &colliders[static_cast<size_t>(i)];
}

void ContactWorld::Impl::occupy(Collider& c, const SpawnDesc& d) {
  c.motion = d.motion;
  c.material = d.material;
  c.name.assign(d.name.data(), strnlen(d.name.data(), d.name.size() - 1));
  c.body->setWorldTransform(bt(d.X_WC));
  c.body->setInterpolationWorldTransform(bt(d.X_WC));
  c.body->setLinearVelocity(btVector3(0, 0, 0));
  c.body->setAngularVelocity(btVector3(0, 0, 0));
  if (d.motion == Motion::kKinematic) {
    c.body->forceActivationState(DISABLE_DEACTIVATION);  // Bullet derives its velocity from its moves
    moving = true;
  }
  c.active = true;
  woken = true;
}

bool ContactWorld::spawn(int i, const SpawnDesc& d) {
  Impl& w = *impl_;
  Impl::Collider* slot = w.free_slot(i, d);
  if (slot == nullptr) return false;
  Impl::Collider& c = *slot;
  switch (d.shape) {
    case ShapeType::kSphere:
      if (!(d.radius_m > 0.0)) return false;
      c.core_half_extents_m.setZero();
      c.round_m = d.radius_m;
      break;
    case ShapeType::kBox:  // as the scene's boxes: a core rounded by the margin
      if (!(d.half_extents_m.minCoeff() > 0.0)) return false;
      c.round_m = std::min(w.params.margin_m, d.half_extents_m.minCoeff() * 0.5);
      c.core_half_extents_m = d.half_extents_m - Vec3::Constant(c.round_m);
      break;
    case ShapeType::kCapsule:
      if (!(d.radius_m > 0.0 && d.height_m >= 0.0)) return false;
      c.round_m = d.radius_m;
      c.core_half_extents_m = Vec3(0.0, 0.0, 0.5 * d.height_m);
      break;
    default:
      return false;
  }
  c.body->setCollisionShape(c.placeholder.get());  // a mesh spawned here before keeps its storage till the next
  c.shape = d.shape;
  w.occupy(c, d);
  return true;
}

bool ContactWorld::spawn_mesh(int i, const SpawnDesc& d, PreparedMeshPtr& mesh) {
  Impl& w = *impl_;
  Impl::Collider* slot = mesh ? w.free_slot(i, d) : nullptr;
  if (slot == nullptr) return false;
  Impl::Collider& c = *slot;
  // swaps only (no allocation): the new arrays and shape in, the slot's previous ones (or none) out in `mesh`
  MeshStorage& out = mesh->storage;
  std::swap(c.mesh, out);
  out.shape.swap(c.bt_shape);
  c.bt_shape.swap(c.mesh.shape);
  c.body->setCollisionShape(c.bt_shape.get());
  c.shape = ShapeType::kMesh;
  w.occupy(c, d);
  return true;
}

bool ContactWorld::remove(int i) {
  Impl& w = *impl_;
  if (!active(i)) return false;
  Impl::Collider& c = w.colliders[static_cast<size_t>(i)];
  c.active = false;
  if (c.spare) {
    c.body->forceActivationState(DISABLE_SIMULATION);
    return true;
  }
  // one of the scene's: out of the dynamics world too (its pairs dropped, never paired again, not moved)
  btBroadphaseProxy* proxy = c.body->getBroadphaseHandle();
  if (proxy != nullptr) {
    w.world.getBroadphase()->getOverlappingPairCache()->removeOverlappingPairsContainingProxy(proxy,
                                                                                              w.world.getDispatcher());
    proxy->m_collisionFilterGroup = 0;
    proxy->m_collisionFilterMask = 0;
  }
  c.body->setCollisionFlags(c.body->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
  c.body->setLinearVelocity(btVector3(0, 0, 0));
  c.body->setAngularVelocity(btVector3(0, 0, 0));
  c.body->forceActivationState(DISABLE_SIMULATION);
  w.woken = true;
  return true;
}

int ContactWorld::find(std::string_view name) const {
  for (size_t i = 0; i < impl_->colliders.size(); ++i)
    if (impl_->colliders[i].active && impl_->colliders[i].name == name) return static_cast<int>(i);
  return -1;
}
const std::string& ContactWorld::name(int i) const { return impl_->colliders[static_cast<size_t>(i)].name; }
Motion ContactWorld::motion(int i) const { return impl_->colliders[static_cast<size_t>(i)].motion; }
int ContactWorld::material(int i) const { return impl_->colliders[static_cast<size_t>(i)].material; }
bool ContactWorld::set_material(int i, int material) {
  if (i < 0 || i >= num_colliders() || material < 0) return false;
  impl_->colliders[static_cast<size_t>(i)].material = material;
  return true;
}
bool ContactWorld::has_moving_bodies() const { return impl_->moving; }
const MeshPrepTimes& ContactWorld::mesh_prep_times() const { return impl_->prep; }

void ContactWorld::Impl::query_convex(int index, const btTransform& X_WC, const Vec3& c_W, double radius, double reach,
                                      std::span<Contact> out, int& count) const {
  const auto& col = colliders[static_cast<size_t>(index)];
  const auto* convex = static_cast<const btConvexShape*>(col.bt_shape.get());
  btSphereShape tip(radius);
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
  btGjkPairDetector gjk(&tip, convex, &simplex, &epa);
  btGjkPairDetector::ClosestPointInput in;
  in.m_transformA.setIdentity();
  in.m_transformA.setOrigin(bt(c_W));
  in.m_transformB = X_WC;
  btPointCollector pc;
  gjk.getClosestPoints(in, pc, nullptr);
  if (!pc.m_hasResult || pc.m_distance > reach) return;
  Contact k;
  k.collider = index;
  k.distance_m = pc.m_distance;
  k.n_W = eig(pc.m_normalOnBInWorld).normalized();
  k.p_W = eig(pc.m_pointInWorld);
  push_nearest(out, count, k);
}

// Closed form for a sphere, box or capsule: the closest point of the shape's core (a point, a box, a
// segment) to the centre, then the core's rounding. The same geometry as GJK/EPA on Bullet's shapes (a
// core with a margin), without the iterations.
void ContactWorld::Impl::query_primitive(int index, const btTransform& X_WC, const Vec3& c_W, double radius,
                                         double reach, std::span<Contact> out, int& count) const {
  const auto& col = colliders[static_cast<size_t>(index)];
  const Vec3 c = eig(X_WC.invXform(bt(c_W)));  // the centre in the collider's frame
  const Vec3& e = col.core_half_extents_m;     // zero for a sphere, (0, 0, h/2) for a capsule
  const Vec3 q = c.cwiseMax(-e).cwiseMin(e);   // the core's closest point (the centre itself if inside)
  Vec3 n = c - q;
  double core_distance = n.norm();
  Vec3 p = q;
  if (core_distance > 1e-12) {
    n /= core_distance;
  } else if (col.shape == ShapeType::kBox) {  // inside the core box: out through the nearest face
    int axis = 0;
    const Vec3 depth = e - c.cwiseAbs();
    depth.minCoeff(&axis);
    const double side = c[axis] >= 0.0 ? 1.0 : -1.0;
    n = side * Vec3::Unit(axis);
    core_distance = -depth[axis];
    p[axis] = side * e[axis];
  } else {  // on the core point or segment: any direction across it
    n = col.shape == ShapeType::kSphere ? Vec3::UnitZ() : Vec3::UnitX();
    core_distance = 0.0;
  }
  const double distance = core_distance - col.round_m - radius;
  if (distance > reach) return;
  const Pose X = eig(X_WC);
  Contact k;
  k.collider = index;
  k.distance_m = distance;
  k.n_W = X.linear() * n;
  k.p_W = X * (p + col.round_m * n);
  push_nearest(out, count, k);
}

namespace {

// Walks the mesh BVH over the query box; computes exact sphere-triangle distances.
struct MeshQuery final : public btTriangleCallback {
  Vec3 c_L;  // sphere centre in the mesh frame
  double radius = 0, reach = 0;
  QueryMode mode = QueryMode::kPerCollider;
  const btTriangleInfoMap* edge_info = nullptr;
  std::span<Contact> out;
  int* count = nullptr;
  int index = -1;
  // per-collider mode: the nearest triangle
  bool have_best = false;
  double best_d = 0, best_facing = 0;
  Contact best;

  // Internal-edge fix: a closest point on an internal edge that is flat or concave (or on a vertex
  // whose two edges in this triangle are) is not a real surface feature; its neighbour's face
  // covers it. Use this triangle's face normal and plane there, as btAdjustInternalEdgeContacts does.
  bool snap_to_face(int region, int tri) const {
    if (region == 0) return true;
    if (!edge_info) return false;
    const btTriangleInfo* info = edge_info->find(btHashInt(tri));
    if (!info) return false;
    auto internal_non_convex = [&](int edge) {
      const double angle = edge == 1   ? info->m_edgeV0V1Angle
                           : edge == 2 ? info->m_edgeV1V2Angle
                                       : info->m_edgeV2V0Angle;
      const int flag = edge == 1 ? TRI_INFO_V0V1_CONVEX : edge == 2 ? TRI_INFO_V1V2_CONVEX : TRI_INFO_V2V0_CONVEX;
      if (angle == SIMD_2_PI) return false;  // boundary edge: a real edge
      return std::abs(angle) < 1e-6 || (info->m_flags & flag) == 0;
    };
    switch (region) {
      case 1:
      case 2:
      case 3:
        return internal_non_convex(region);
      case 4:
        return internal_non_convex(1) && internal_non_convex(3);
      case 5:
        return internal_non_convex(1) && internal_non_convex(2);
      case 6:
        return internal_non_convex(2) && internal_non_convex(3);
      default:
        return false;
    }
  }

  void processTriangle(btVector3* tri, int /*partId*/, int triangleIndex) override {
    const Vec3 a = eig(tri[0]), b = eig(tri[1]), c = eig(tri[2]);
    Vec3 n_face = (b - a).cross(c - a);
    const double area2 = n_face.norm();
    if (area2 < 1e-18) return;
    n_face /= area2;
    int region = 0;
    const Vec3 p = closest_on_triangle(c_L, a, b, c, region);
    const Vec3 d = c_L - p;
    const double dist = d.norm();
    const double facing = d.dot(n_face);  // > 0: in front of the face
    Contact k;
    k.collider = index;
    k.p_W = p;  // mesh frame for now; the caller transforms
    if (mode == QueryMode::kPerFeature) {
      // Two-sided triangles: the constraint keeps the sphere on the side its centre is on.
      const double side = facing >= 0 ? 1.0 : -1.0;
      if (snap_to_face(region, triangleIndex) || dist < 1e-12) {
        k.n_W = side * n_face;
        k.distance_m = std::abs(facing) - radius;
      } else {
        k.n_W = d / dist;
        k.distance_m = dist - radius;
      }
      if (k.distance_m > reach) return;
      k.feature = triangleIndex;
      push_nearest(out, *count, k);
      return;
    }
    // Per collider: the nearest triangle decides; ties (shared edges and vertices) go to the face
    // that sees the centre most squarely, which gives the face normal on internal edges.
    const double tie = 1e-12;
    if (have_best && (dist > best_d + tie || (dist > best_d - tie && std::abs(facing) <= std::abs(best_facing))))
      return;
    have_best = true;
    best_d = dist;
    best_facing = facing;
    if (facing >= 0) {  // outside: exact point normal, or the face normal where the edge is internal
      k.n_W = (snap_to_face(region, triangleIndex) || dist < 1e-12) ? n_face : Vec3(d / dist);
      k.distance_m = (snap_to_face(region, triangleIndex) ? facing : dist) - radius;
    } else {  // centre inside (behind the nearest face of a closed, outward-wound mesh)
      k.n_W = n_face;
      k.distance_m = -dist - radius;
    }
    best = k;
  }
};

}  // namespace

void ContactWorld::Impl::query_mesh(int index, const btTransform& X_WC, const Vec3& c_W, double radius, double reach,
                                    QueryMode mode, std::span<Contact> out, int& count) const {
  const auto& col = colliders[static_cast<size_t>(index)];
  MeshQuery q;
  q.c_L = eig(X_WC.invXform(bt(c_W)));
  q.radius = radius;
  q.reach = reach;
  q.mode = mode;
  q.edge_info = col.mesh.edge_info.get();
  q.out = out;
  q.count = &count;
  q.index = index;
  const int first = count;
  const double h = radius + std::max(reach, 0.0);
  const btVector3 lo = bt(q.c_L) - btVector3(h, h, h), hi = bt(q.c_L) + btVector3(h, h, h);
  static_cast<const btBvhTriangleMeshShape*>(col.bt_shape.get())->processAllTriangles(&q, lo, hi);
  if (mode == QueryMode::kPerCollider && q.have_best && q.best.distance_m <= reach) {
    push_nearest(out, count, q.best);
  }
  // mesh frame -> world
  const Pose X = eig(X_WC);
  for (int i = first; i < count; ++i) {
    Contact& k = out[static_cast<size_t>(i)];
    if (k.collider != index) continue;
    k.p_W = X * k.p_W;
    k.n_W = X.linear() * k.n_W;
  }
}

int ContactWorld::query_sphere(const Vec3& c_W, double radius_m, double reach_m, QueryMode mode,
                               std::span<Contact> out) const {
  const Impl& w = *impl_;
  int count = 0;
  const double h = radius_m + std::max(reach_m, 0.0);
  const btVector3 lo = bt(c_W) - btVector3(h, h, h), hi = bt(c_W) + btVector3(h, h, h);
  for (size_t i = 0; i < w.colliders.size(); ++i) {
    const auto& col = w.colliders[i];
    if (!col.active) continue;
    const btTransform& X_WC = col.body->getWorldTransform();
    const int index = static_cast<int>(i);
    if (col.spare && col.shape != ShapeType::kMesh) {  // its box from the core and rounding (no Bullet shape)
      const btVector3 half =
          X_WC.getBasis().absolute() * bt(col.core_half_extents_m) + btVector3(col.round_m, col.round_m, col.round_m);
      const btVector3 amin = X_WC.getOrigin() - half, amax = X_WC.getOrigin() + half;
      if (TestAabbAgainstAabb2(lo, hi, amin, amax)) w.query_primitive(index, X_WC, c_W, radius_m, reach_m, out, count);
      continue;
    }
    if (col.shape == ShapeType::kPlane) {
      const Vec3 n_W = eig(X_WC.getBasis() * bt(col.plane_normal_C));
      const Vec3 o_W = eig(X_WC * bt(col.plane_normal_C * col.plane_offset_m));
      const double s = n_W.dot(c_W - o_W);
      if (s - radius_m > reach_m) continue;
      Contact k;
      k.collider = index;
      k.distance_m = s - radius_m;
      k.n_W = n_W;
      k.p_W = c_W - s * n_W;
      push_nearest(out, count, k);
      continue;
    }
    btVector3 amin, amax;
    col.bt_shape->getAabb(X_WC, amin, amax);
    if (!TestAabbAgainstAabb2(lo, hi, amin, amax)) continue;
    if (col.shape == ShapeType::kMesh) {
      w.query_mesh(index, X_WC, c_W, radius_m, reach_m, mode, out, count);
    } else if (w.params.closed_form_primitives && col.shape != ShapeType::kCylinder) {
      w.query_primitive(index, X_WC, c_W, radius_m, reach_m, out, count);
    } else {
      w.query_convex(index, X_WC, c_W, radius_m, reach_m, out, count);
    }
  }
  return count;
}

Pose ContactWorld::pose(int i) const { return eig(impl_->colliders[static_cast<size_t>(i)].body->getWorldTransform()); }

Vec3 ContactWorld::velocity_at(int i, const Vec3& p_W) const {
  const auto& col = impl_->colliders[static_cast<size_t>(i)];
  if (col.motion == Motion::kStatic) return Vec3::Zero();
  const btRigidBody& b = *col.body;
  return eig(b.getVelocityInLocalPoint(bt(p_W) - b.getCenterOfMassPosition()));
}

bool ContactWorld::set_kinematic_pose(int i, const Pose& X_WC) {
  if (i < 0 || i >= num_colliders()) return false;
  auto& col = impl_->colliders[static_cast<size_t>(i)];
  if (col.motion != Motion::kKinematic || !col.active) return false;
  col.body->setWorldTransform(bt(X_WC));
  impl_->woken = true;
  return true;
}

void ContactWorld::apply_force(int i, const Vec3& f_W, const Vec3& p_W) {
  if (i < 0 || i >= num_colliders()) return;
  auto& col = impl_->colliders[static_cast<size_t>(i)];
  if (col.motion != Motion::kDynamic || !col.active) return;
  col.body->applyForce(bt(f_W), bt(p_W) - col.body->getCenterOfMassPosition());
  impl_->woken = true;
}

Vec3 ContactWorld::pending_force(int i) const {
  return eig(impl_->colliders[static_cast<size_t>(i)].body->getTotalForce());
}

bool ContactWorld::Impl::all_at_rest() const {
  const double v2 = params.rest_speed_m_s * params.rest_speed_m_s;
  const double w2 = params.rest_angular_rad_s * params.rest_angular_rad_s;
  for (const Collider& c : colliders) {
    if (c.motion == Motion::kStatic) continue;
    if (c.body->getLinearVelocity().length2() > v2 || c.body->getAngularVelocity().length2() > w2) return false;
  }
  return true;
}

bool ContactWorld::asleep() const { return impl_->asleep; }

void ContactWorld::step(double dt_s) {
  Impl& w = *impl_;
  if (!w.moving) return;
  if (w.woken) {
    w.asleep = false;
    w.rest_time_s = 0.0;
    w.woken = false;
  }
  if (w.asleep) return;  // nothing moves, nothing pushes: a step would only add the solver's jitter
  // maxSubSteps = 0: exactly one step of dt (the loop's fixed rate), no interpolation.
  w.world.stepSimulation(dt_s, 0);
  w.rest_time_s = w.all_at_rest() ? w.rest_time_s + dt_s : 0.0;
  if (w.rest_time_s >= w.params.rest_s) {
    w.asleep = true;
    for (Impl::Collider& c : w.colliders) {
      if (c.motion != Motion::kDynamic) continue;
      c.body->setLinearVelocity(btVector3(0, 0, 0));
      c.body->setAngularVelocity(btVector3(0, 0, 0));
    }
  }
}

}  // namespace hapticd::contact
