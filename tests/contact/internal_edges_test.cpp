// The project's internal-edge map against the ground truth, Bullet's btGenerateInternalEdgeInfo: the
// same entries, the same flags and the same angles (within 1e-6; in practice the same bits) on the
// scenes' mesh, its STL-soup form (every triangle with its own vertices: welding), the soup with
// sub-threshold jitter (near welding), generated blobs and a fan polygon, a flat grid, a box.
#include <BulletCollision/CollisionDispatch/btInternalEdgeUtility.h>
#include <btBulletCollisionCommon.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/bench/mesh_bench.h"
#include "engine/contact/internal_edges.h"
#include "engine/core/error.h"
#include "engine/scene/mesh.h"
#include "tests/contact/test_scenes.h"

namespace hapticd::contact {
namespace {

struct Built {
  std::vector<double> xyz;
  std::vector<int> indices;
  btTriangleIndexVertexArray array;
  std::unique_ptr<btBvhTriangleMeshShape> shape;
  btTriangleInfoMap map;
  explicit Built(const TriangleMesh& m) {
    for (const Vec3& v : m.vertices_m) xyz.insert(xyz.end(), {v.x(), v.y(), v.z()});
    for (const auto& t : m.triangles) indices.insert(indices.end(), {t[0], t[1], t[2]});
    btIndexedMesh part;
    part.m_numTriangles = static_cast<int>(m.triangles.size());
    part.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(indices.data());
    part.m_triangleIndexStride = 3 * sizeof(int);
    part.m_numVertices = static_cast<int>(m.vertices_m.size());
    part.m_vertexBase = reinterpret_cast<const unsigned char*>(xyz.data());
    part.m_vertexStride = 3 * sizeof(double);
    part.m_indexType = PHY_INTEGER;
    part.m_vertexType = PHY_DOUBLE;
    array.addIndexedMesh(part, PHY_INTEGER);
    shape = std::make_unique<btBvhTriangleMeshShape>(&array, true, true);
    map.m_zeroAreaThreshold = 1e-24;  // as contact_world.cpp sets them
    map.m_equalVertexThreshold = 1e-14;
  }
};

// Runs both and compares every triangle's entry; returns the number of entries.
int expect_same_as_bullet(const TriangleMesh& m, const char* what) {
  Built bullet(m), ours(m);
  btGenerateInternalEdgeInfo(bullet.shape.get(), &bullet.map);
  generate_internal_edge_info(ours.xyz, ours.indices, ours.map);
  EXPECT_EQ(ours.map.size(), bullet.map.size()) << what;
  double worst = 0;
  int mismatches = 0;
  for (int t = 0; t < static_cast<int>(m.triangles.size()); ++t) {
    const btTriangleInfo* b = bullet.map.find(btHashInt(t));
    const btTriangleInfo* o = ours.map.find(btHashInt(t));
    if ((b == nullptr) != (o == nullptr) || (b && b->m_flags != o->m_flags)) {
      if (++mismatches <= 5)
        ADD_FAILURE() << what << ": triangle " << t << " bullet " << (b ? b->m_flags : -1) << " ours "
                      << (o ? o->m_flags : -1);
      continue;
    }
    if (!b) continue;
    worst = std::max({worst, std::abs(b->m_edgeV0V1Angle - o->m_edgeV0V1Angle),
                      std::abs(b->m_edgeV1V2Angle - o->m_edgeV1V2Angle),
                      std::abs(b->m_edgeV2V0Angle - o->m_edgeV2V0Angle)});
  }
  EXPECT_EQ(mismatches, 0) << what;
  EXPECT_LE(worst, 1e-6) << what;
  return bullet.map.size();
}

TriangleMesh soup(const TriangleMesh& m, double jitter_m) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-jitter_m, jitter_m);
  TriangleMesh s;
  for (const auto& t : m.triangles) {
    const auto i = static_cast<int32_t>(s.vertices_m.size());
    for (int32_t k : t) s.vertices_m.push_back(m.vertices_m[static_cast<size_t>(k)] + Vec3(u(rng), u(rng), u(rng)));
    s.triangles.push_back({i, i + 1, i + 2});
  }
  return s;
}

TriangleMesh scene_blob() {
  return scene::load_mesh(std::string(std::getenv("HAPTICD_SOURCE_DIR")) + "/scenes/meshes/blob.obj");
}

TEST(InternalEdges, SceneBlobMatchesBullet) {
  const TriangleMesh blob = scene_blob();
  // A closed manifold mesh: every triangle has three neighbours, so every triangle has an entry.
  EXPECT_EQ(expect_same_as_bullet(blob, "blob.obj"), static_cast<int>(blob.triangles.size()));
}

TEST(InternalEdges, StlSoupsAreWelded) {
  const TriangleMesh blob = scene_blob();
  EXPECT_EQ(expect_same_as_bullet(soup(blob, 0.0), "blob soup"), static_cast<int>(blob.triangles.size()));
  // copies up to 2e-8 m apart per axis (under the 1e-7 m threshold): still shared
  EXPECT_EQ(expect_same_as_bullet(soup(blob, 2e-8), "jittered blob soup"), static_cast<int>(blob.triangles.size()));
}

TEST(InternalEdges, GeneratedMeshesMatchBullet) {
  for (const double radius_m : {0.05, 0.5}) {  // at 5 cm many triangles fall under Bullet's area test
    const TriangleMesh blob = scene::parse_obj(bench::blob_obj(20'000, radius_m), "blob");
    expect_same_as_bullet(blob, "generated blob");
  }
  expect_same_as_bullet(scene::parse_obj(bench::fan_obj(3000), "fan"), "fan polygon");
  expect_same_as_bullet(test::grid_mesh(0.1, 40), "flat grid");
  expect_same_as_bullet(test::box_mesh(Vec3(0.02, 0.03, 0.04)), "box");
}

TEST(InternalEdges, DegenerateAndDuplicateTriangles) {
  TriangleMesh m = test::box_mesh(Vec3(0.02, 0.02, 0.02));
  m.triangles.push_back(m.triangles[3]);  // a duplicate face (Bullet: three shared vertices, skipped)
  m.vertices_m.push_back(m.vertices_m[0]);
  m.triangles.push_back({0, 1, static_cast<int32_t>(m.vertices_m.size() - 1)});  // zero area
  expect_same_as_bullet(m, "box with duplicate and degenerate faces");
}

TEST(InternalEdges, PathologicalMeshesAreRefused) {
  // 40 triangles on one edge: not a surface, and all pairs would be compared.
  TriangleMesh book;
  book.vertices_m = {Vec3(0, 0, 0), Vec3(0, 0, 0.1)};
  for (int i = 0; i < 40; ++i) {
    const double a = 2 * M_PI * i / 40;
    book.vertices_m.push_back(Vec3(0.1 * std::cos(a), 0.1 * std::sin(a), 0.05));
    book.triangles.push_back({0, 1, static_cast<int32_t>(book.vertices_m.size() - 1)});
  }
  Built b(book);
  try {
    generate_internal_edge_info(b.xyz, b.indices, b.map);
    FAIL() << "expected a refusal";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 32 triangles"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hapticd::contact
