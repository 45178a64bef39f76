// O(n log n) internal-edge map; see internal_edges.h for what and why.
#include "engine/contact/internal_edges.h"

#include <LinearMath/btQuaternion.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "engine/core/error.h"

namespace hapticd::contact {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::uint64_t mix(std::uint64_t h) {  // splitmix64's finaliser
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}
std::uint64_t hash3(std::uint64_t a, std::uint64_t b, std::uint64_t c) { return mix(a ^ mix(b ^ mix(c))); }

// Open addressing over int32 ids; equality is the caller's (it knows what an id stands for).
class IdTable {
 public:
  explicit IdTable(size_t n) {
    size_t cap = 16;
    while (cap < 2 * n) cap <<= 1;
    slots_.assign(cap, -1);
    mask_ = cap - 1;
  }
  // The id already stored for which same(id) holds, else stores new_id and returns -1.
  template <typename Same>
  int32_t find_or_insert(std::uint64_t h, int32_t new_id, Same same) {
    for (size_t i = h & mask_;; i = (i + 1) & mask_) {
      if (slots_[i] < 0) {
        slots_[i] = new_id;
        return -1;
      }
      if (same(slots_[i])) return slots_[i];
    }
  }
  template <typename Same>
  int32_t find(std::uint64_t h, Same same) const {
    for (size_t i = h & mask_;; i = (i + 1) & mask_) {
      if (slots_[i] < 0) return -1;
      if (same(slots_[i])) return slots_[i];
    }
  }

 private:
  std::vector<int32_t> slots_;
  size_t mask_ = 0;
};

btVector3 vertex(std::span<const double> xyz, int i) {
  const double* p = xyz.data() + 3 * static_cast<size_t>(i);
  return btVector3(p[0], p[1], p[2]);
}

// Shared-vertex classes: cls[v] is the same for vertices Bullet would call shared (closer than
// sqrt(threshold2)), by transitivity; -1 for vertices no kept triangle uses. The per-pair test below
// still applies Bullet's exact distance test, so the classes only have to group at least those.
std::vector<int32_t> weld(std::span<const double> xyz, const std::vector<char>& used, double threshold2,
                          std::int64_t& positions) {
  const size_t nv = xyz.size() / 3;
  auto at = [&](size_t v, int c) { return xyz[3 * v + static_cast<size_t>(c)]; };
  // One grid of cell 16·radius holds the distinct positions, chained per cell: exact duplicates (an
  // STL soup repeats every position about six times) are found in their own cell's chain. Two points
  // closer than the radius are in one cell, or in neighbouring cells with both points within the
  // radius of the face (edge, corner) between them: a point probes its own cell and only the
  // neighbours it is that near to (on average 1.4 cells, not 27).
  const double radius = std::sqrt(threshold2);
  const double cell = radius > 0 ? 16 * radius : 1e-9;
  const double near = 1.01 * radius / cell;  // as a fraction of the cell; 1 % against rounding
  std::vector<int32_t> uniq_of(nv, -1);
  std::vector<int32_t> first_vertex;                 // per distinct position
  std::vector<std::array<std::int64_t, 3>> cell_of;  // per distinct position
  std::vector<std::array<std::int8_t, 3>> side;      // -1, +1: near that face of the cell; 0: neither
  std::vector<int32_t> next_in_cell;
  std::vector<int32_t> cell_head;  // the head of its cell's chain (never changes: later ones go after it)
  size_t n_used = 0;
  for (char u : used) n_used += u ? 1 : 0;
  IdTable cells(n_used);
  auto cell_hash = [](const std::array<std::int64_t, 3>& c) {
    return hash3(static_cast<std::uint64_t>(c[0]), static_cast<std::uint64_t>(c[1]), static_cast<std::uint64_t>(c[2]));
  };
  // Realistic meshes compare a handful of points per cell; thousands of distinct points packed
  // within a cell would make this quadratic, so such a mesh is refused.
  const std::int64_t budget = 64 * static_cast<std::int64_t>(n_used) + 4096;
  std::int64_t compared = 0;
  auto count = [&] {
    if (++compared > budget)
      throw InputError("mesh has too many distinct vertices within " + std::to_string(cell) +
                       " m of one another (weld or clean the mesh)");
  };
  for (size_t v = 0; v < nv; ++v) {
    if (!used[v]) continue;
    std::array<std::int64_t, 3> c{};
    std::array<std::int8_t, 3> sd{};
    for (int k = 0; k < 3; ++k) {
      const double x = at(v, k) / cell;
      const double f = std::floor(std::clamp(x, -4e18, 4e18));  // far points share clamped cells: only slower
      c[k] = static_cast<std::int64_t>(f);
      sd[k] = x - f < near ? -1 : (x - f > 1 - near ? 1 : 0);
    }
    const auto next = static_cast<int32_t>(first_vertex.size());
    const int32_t head = cells.find_or_insert(cell_hash(c), next, [&](int32_t w) { return cell_of[w] == c; });
    int32_t same = -1;
    for (int32_t w = head; w >= 0 && same < 0; w = next_in_cell[w]) {
      count();
      const auto q = static_cast<size_t>(first_vertex[w]);
      if (at(v, 0) == at(q, 0) && at(v, 1) == at(q, 1) && at(v, 2) == at(q, 2)) same = w;
    }
    if (same >= 0) {
      uniq_of[v] = same;
      continue;
    }
    uniq_of[v] = next;
    first_vertex.push_back(static_cast<int32_t>(v));
    cell_of.push_back(c);
    side.push_back(sd);
    next_in_cell.push_back(-1);
    cell_head.push_back(head >= 0 ? head : next);
    if (head >= 0) {  // into the existing chain, after its head
      next_in_cell[next] = next_in_cell[head];
      next_in_cell[head] = next;
    }
  }
  const size_t nu = first_vertex.size();
  std::vector<int32_t> parent(nu);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int32_t u) {
    while (parent[u] != u) u = parent[u] = parent[parent[u]];
    return u;
  };
  if (radius > 0) {
    for (size_t u = 0; u < nu; ++u) {
      const btVector3 p = vertex(xyz, first_vertex[u]);
      for (int k = 0; k < 8; ++k) {
        std::array<std::int64_t, 3> c = cell_of[u];
        bool probe = true;
        for (int a = 0; a < 3; ++a)
          if (k & (1 << a)) {
            probe = probe && side[u][a] != 0;
            c[a] += side[u][a];
          }
        if (!probe) continue;
        const int32_t head =
            k == 0 ? cell_head[u] : cells.find(cell_hash(c), [&](int32_t w) { return cell_of[w] == c; });
        // Each pair once, from its lower id (both points of a pair across a face are near that face).
        for (int32_t w = head; w >= 0; w = next_in_cell[w]) {
          if (w <= static_cast<int32_t>(u)) continue;
          count();
          if ((vertex(xyz, first_vertex[w]) - p).length2() < threshold2)
            parent[root(w)] = root(static_cast<int32_t>(u));
        }
      }
    }
  }
  positions = 0;
  for (size_t u = 0; u < nu; ++u) positions += root(static_cast<int32_t>(u)) == static_cast<int32_t>(u) ? 1 : 0;
  std::vector<int32_t> cls(nv, -1);
  for (size_t v = 0; v < nv; ++v)
    if (uniq_of[v] >= 0) cls[v] = root(uniq_of[v]);
  return cls;
}

// Bullet's btConnectivityProcessor::processTriangle (btInternalEdgeUtility.cpp, Bullet 3.24, zlib
// licence), ported line for line with the same btVector3 arithmetic: triangle A's entry from its
// neighbour B. `created` is set when Bullet would have inserted A's entry.
void connect(const btVector3* A, const btVector3* B, const btTriangleInfoMap& params, btTriangleInfo& info,
             bool& created) {
  int numshared = 0;
  int sharedVertsA[3] = {-1, -1, -1};
  int sharedVertsB[3] = {-1, -1, -1};
  const btScalar crossBSqr = ((B[1] - B[0]).cross(B[2] - B[0])).length2();
  if (crossBSqr < params.m_equalVertexThreshold) return;
  const btScalar crossASqr = ((A[1] - A[0]).cross(A[2] - A[0])).length2();
  if (crossASqr < params.m_equalVertexThreshold) return;
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      if ((A[i] - B[j]).length2() < params.m_equalVertexThreshold) {
        sharedVertsA[numshared] = i;
        sharedVertsB[numshared] = j;
        numshared++;
        if (numshared >= 3) return;  // degenerate
      }
    }
    if (numshared >= 3) return;
  }
  if (numshared != 2) return;  // 0, 1: no shared edge
  // the edge in the order V2V0, not V0V2, so that the signs are right
  if (sharedVertsA[0] == 0 && sharedVertsA[1] == 2) {
    sharedVertsA[0] = 2;
    sharedVertsA[1] = 0;
    std::swap(sharedVertsB[0], sharedVertsB[1]);
  }
  created = true;
  const int sumvertsA = sharedVertsA[0] + sharedVertsA[1];
  const int otherIndexA = 3 - sumvertsA;
  btVector3 edge(A[sharedVertsA[1]] - A[sharedVertsA[0]]);
  const int otherIndexB = 3 - (sharedVertsB[0] + sharedVertsB[1]);
  // btTriangleShape::calcNormal of tA(A0, A1, A2) and tB(B[s1], B[s0], B[other])
  btVector3 normalA = (A[1] - A[0]).cross(A[2] - A[0]);
  normalA.normalize();
  const btVector3 b0 = B[sharedVertsB[1]], b1 = B[sharedVertsB[0]], b2 = B[otherIndexB];
  btVector3 normalB = (b1 - b0).cross(b2 - b0);
  normalB.normalize();
  edge.normalize();
  btVector3 edgeCrossA = edge.cross(normalA).normalize();
  if (edgeCrossA.dot(A[otherIndexA] - A[sharedVertsA[0]]) < 0) edgeCrossA *= -1;
  btVector3 edgeCrossB = edge.cross(normalB).normalize();
  if (edgeCrossB.dot(B[otherIndexB] - B[sharedVertsB[0]]) < 0) edgeCrossB *= -1;

  btVector3 calculatedEdge = edgeCrossA.cross(edgeCrossB);
  const btScalar len2 = calculatedEdge.length2();
  btScalar correctedAngle(0);
  bool isConvex = false;
  if (!(len2 < params.m_planarEpsilon)) {  // Bullet's test, NaN included
    calculatedEdge.normalize();
    btVector3 calculatedNormalA = calculatedEdge.cross(edgeCrossA);
    calculatedNormalA.normalize();
    // btGetAngle(calculatedNormalA, edgeCrossA, edgeCrossB)
    const btScalar angle2 = btAtan2(edgeCrossB.dot(calculatedNormalA), edgeCrossB.dot(edgeCrossA));
    const btScalar ang4 = SIMD_PI - angle2;
    const btScalar dotA = normalA.dot(edgeCrossB);
    isConvex = (dotA < 0.);
    correctedAngle = isConvex ? ang4 : -ang4;
  }
  struct EdgeSlot {
    int from, to;  // the edge vector Bullet rotates about
    btScalar btTriangleInfo::*angle;
    int convex, swap;
  };
  static const EdgeSlot kSlots[4] = {
      {},
      {0, 1, &btTriangleInfo::m_edgeV0V1Angle, TRI_INFO_V0V1_CONVEX, TRI_INFO_V0V1_SWAP_NORMALB},
      {2, 0, &btTriangleInfo::m_edgeV2V0Angle, TRI_INFO_V2V0_CONVEX, TRI_INFO_V2V0_SWAP_NORMALB},
      {1, 2, &btTriangleInfo::m_edgeV1V2Angle, TRI_INFO_V1V2_CONVEX, TRI_INFO_V1V2_SWAP_NORMALB},
  };
  const EdgeSlot& s = kSlots[sumvertsA];  // 1: V0V1, 2: V2V0, 3: V1V2
  const btVector3 axis = A[s.from] - A[s.to];
  const btQuaternion orn(axis, -correctedAngle);
  const btVector3 computedNormalB = quatRotate(orn, normalA);
  if (computedNormalB.dot(normalB) < 0) info.m_flags |= s.swap;
  info.*s.angle = -correctedAngle;
  if (isConvex) info.m_flags |= s.convex;
}

struct EdgeRef {
  std::uint64_t key;  // the two vertex classes, lower first
  std::uint32_t tri;
  bool operator<(const EdgeRef& o) const { return key != o.key ? key < o.key : tri < o.tri; }
};

}  // namespace

InternalEdgeStats generate_internal_edge_info(std::span<const double> xyz, std::span<const int> indices,
                                              btTriangleInfoMap& map) {
  InternalEdgeStats stats;
  const size_t nt = indices.size() / 3;
  const double threshold2 = map.m_equalVertexThreshold;
  auto tri_vertices = [&](size_t t, btVector3* v) {
    for (int j = 0; j < 3; ++j) v[j] = vertex(xyz, indices[3 * t + static_cast<size_t>(j)]);
  };
  // Degenerate triangles take no part (Bullet skips them on both sides of a pair).
  auto t0 = Clock::now();
  std::vector<char> kept(nt, 0), used(xyz.size() / 3, 0);
  for (size_t t = 0; t < nt; ++t) {
    btVector3 v[3];
    tri_vertices(t, v);
    if (((v[1] - v[0]).cross(v[2] - v[0])).length2() < threshold2) continue;
    kept[t] = 1;
    for (int j = 0; j < 3; ++j) used[static_cast<size_t>(indices[3 * t + static_cast<size_t>(j)])] = 1;
  }
  const std::vector<int32_t> cls = weld(xyz, used, threshold2, stats.positions);
  stats.weld_s = seconds_since(t0);

  t0 = Clock::now();
  std::vector<EdgeRef> edges;
  edges.reserve(3 * nt);
  for (size_t t = 0; t < nt; ++t) {
    if (!kept[t]) continue;
    for (int e = 0; e < 3; ++e) {
      const auto a = static_cast<std::uint32_t>(cls[static_cast<size_t>(indices[3 * t + static_cast<size_t>(e)])]);
      const auto b =
          static_cast<std::uint32_t>(cls[static_cast<size_t>(indices[3 * t + static_cast<size_t>((e + 1) % 3)])]);
      edges.push_back({(std::uint64_t{std::min(a, b)} << 32) | std::max(a, b), static_cast<std::uint32_t>(t)});
    }
  }
  std::sort(edges.begin(), edges.end());
  std::vector<btTriangleInfo> info(nt);
  std::vector<char> created(nt, 0);
  for (size_t g = 0; g < edges.size();) {
    size_t end = g + 1;
    while (end < edges.size() && edges[end].key == edges[g].key) ++end;
    if (end - g > static_cast<size_t>(kMaxTrianglesPerEdge))
      throw InputError("mesh has an edge shared by more than " + std::to_string(kMaxTrianglesPerEdge) +
                       " triangles (at triangle " + std::to_string(edges[g].tri) + "): not a surface");
    if (end - g >= 2) ++stats.shared_edges;
    for (size_t i = g; i < end; ++i) {
      btVector3 A[3];
      tri_vertices(edges[i].tri, A);
      bool made = false;
      for (size_t j = g; j < end; ++j) {
        if (edges[j].tri == edges[i].tri) continue;
        btVector3 B[3];
        tri_vertices(edges[j].tri, B);
        connect(A, B, map, info[edges[i].tri], made);
      }
      if (made) created[edges[i].tri] = 1;
    }
    g = end;
  }
  // In triangle order, as Bullet inserts them: the same map, down to its internal layout.
  for (size_t t = 0; t < nt; ++t)
    if (created[t]) map.insert(btHashInt(static_cast<int>(t)), info[t]);
  stats.edges_s = seconds_since(t0);
  return stats;
}

}  // namespace hapticd::contact
