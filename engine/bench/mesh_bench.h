// `hapticd bench mesh`: the start-up cost of a large mesh collider, per phase (read+parse, weld, BVH,
// internal-edge map), next to Bullet's own btGenerateInternalEdgeInfo on a size where it finishes.
// The meshes are generated, so the bench needs no input files:
//  - blob: a closed bumpy sphere (the radial bumps of cmake/make-blob-mesh.py) as a latitude-longitude
//    grid, any triangle count; radius 0.5 m so that 2 M triangles stay above Bullet's zero-area test;
//  - fan: one planar polygon of N vertices on a 1 m circle, as an OBJ `f` record (the loader
//    fan-triangulates it into N - 2 triangles that all share vertex 1: every triangle's box overlaps).
#pragma once

#include <cstdint>
#include <string>

#include "engine/contact/shape.h"

namespace hapticd::bench {

std::string blob_obj(std::int64_t triangles, double radius_m = 0.5);  // about `triangles` (exact if 4k²-friendly)
std::string fan_obj(std::int64_t vertices, double radius_m = 1.0);

struct MeshBenchConfig {
  std::string shape = "blob";            // blob | fan
  std::int64_t triangles = 1'000'000;    // blob: triangles; fan: polygon vertices (triangles + 2)
  std::int64_t reference_triangles = 0;  // size for Bullet's edge map side by side; 0 = per shape default
};

struct MeshBenchResult {
  std::string shape;
  std::int64_t triangles = 0, vertices = 0, file_bytes = 0;
  double parse_s = 0;              // read_input_file + parse_obj + scale and query-cost checks
  double triangles_per_query = 0;  // scene::triangles_per_query: over kMaxMeshTrianglesPerQuery, scenes refuse it
  double weld_s = 0, bvh_s = 0, edge_info_s = 0;
  double startup_s = 0;      // parse + the whole ContactWorld construction (wall clock)
  double startup_cpu_s = 0;  // the same in process CPU time (what a loaded machine does not inflate)
  std::int64_t welded_positions = 0, shared_edges = 0;
  // Bullet's btGenerateInternalEdgeInfo against ours on the same, smaller mesh
  std::int64_t reference_triangles = 0;
  double reference_bullet_s = 0, reference_ours_s = 0;
};

MeshBenchResult run_mesh_bench(const MeshBenchConfig& config);

}  // namespace hapticd::bench
