// The internal-edge map of a triangle mesh (Bullet's btTriangleInfoMap: per triangle, the angle and
// convexity of each edge shared with a neighbour), computed in O(n log n) instead of by
// btGenerateInternalEdgeInfo, which queries the BVH with every triangle's box and so is quadratic
// when boxes overlap (a 200k-vertex fan-triangulated polygon never finished; a 2 M-triangle blob took
// minutes). Bullet-internal: used by contact_world.cpp and tests/contact only.
//
// Same content as btGenerateInternalEdgeInfo, entry for entry (tests/contact/internal_edges_test.cpp):
//  - vertices closer than sqrt(m_equalVertexThreshold) are shared, so STL triangle soups connect; they
//    are welded by hashing positions (exact duplicates) and then a grid of that cell size (near ones);
//  - triangles whose squared cross product is under m_equalVertexThreshold are skipped, as Bullet does;
//  - every pair of triangles sharing a welded edge goes through the per-pair computation of Bullet's
//    btConnectivityProcessor (ported line by line, same btVector3 arithmetic, so the same bits).
// Where Bullet's answer depends on its BVH walk order (an edge shared by 3 or more triangles: the
// last neighbour's angle wins) the neighbours are taken in triangle order instead.
#pragma once

#include <BulletCollision/CollisionShapes/btTriangleInfoMap.h>

#include <cstdint>
#include <span>

namespace hapticd::contact {

// Bounds that keep the work O(n log n); a mesh beyond them is refused (InputError) with the reason.
inline constexpr int kMaxTrianglesPerEdge = 32;  // non-manifold edges: all pairs are compared

struct InternalEdgeStats {
  double weld_s = 0;              // shared-vertex classes (hashing)
  double edges_s = 0;             // edge sort, angles and the map
  std::int64_t positions = 0;     // distinct welded positions
  std::int64_t shared_edges = 0;  // edge groups of two or more triangles
};

// Fills the empty `map` (thresholds already set by the caller, as for btGenerateInternalEdgeInfo) for
// the triangles `indices` (3 per triangle) over `xyz` (3 doubles per vertex). Needs no BVH, so it can
// run while Bullet builds one; the caller then attaches the map to the shape (setTriangleInfoMap), as
// btGenerateInternalEdgeInfo does. Throws InputError if a bound above is exceeded.
InternalEdgeStats generate_internal_edge_info(std::span<const double> xyz, std::span<const int> indices,
                                              btTriangleInfoMap& map);

}  // namespace hapticd::contact
