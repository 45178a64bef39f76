// Triangle-mesh loaders for mesh colliders: Wavefront OBJ (v and f records; polygons are fan-
// triangulated; texture/normal indices ignored; negative indices count from the end) and STL (binary
// and ASCII, told apart by size). Errors throw InputError naming the file (and line for text formats).
// Files are read through engine/core/input_file.h (regular files of at most kMaxMeshFileBytes), and the
// counts below are checked while parsing, so a hostile file is refused before it can take the memory.
#pragma once

#include <cstdint>
#include <string>

#include "engine/scene/spec.h"

namespace hapticd::scene {

// Documented limits (engine/scene/README.md "Meshes"). A binary STL holds 3 vertices per triangle.
inline constexpr std::int64_t kMaxMeshTriangles = 2'000'000;
inline constexpr std::int64_t kMaxMeshVertices = 3 * kMaxMeshTriangles;
inline constexpr double kMaxMeshExtent_m = 1000.0;  // |x|, |y|, |z| of every vertex after scaling
// A fingertip query visits every triangle whose box overlaps its own (about 2 cm): a mesh of long,
// overlapping triangles (a fan-triangulated polygon of 200k vertices: ~10^5 per query) would make
// every tick cost seconds, so it is refused at load.
inline constexpr double kMeshQueryBox_m = 0.02;
inline constexpr double kMaxMeshTrianglesPerQuery = 2048;

TriangleMesh load_mesh(const std::string& path);  // by extension: .obj or .stl (any case)
TriangleMesh load_obj(const std::string& path);
TriangleMesh load_stl(const std::string& path);

// load_mesh, then every vertex times `scale` (file units → m), each scaled vertex checked finite and
// within kMaxMeshExtent_m of the mesh origin (a file vertex at 10 with scale 1e308 is refused here),
// then the query cost checked (check_query_cost). What a scene's `file:` and `scale:` go through.
TriangleMesh load_mesh(const std::string& path, double scale);
void scale_mesh(TriangleMesh& mesh, double scale, const std::string& name);

// The mean number of triangles whose bounding box overlaps a kMeshQueryBox_m cube placed uniformly in
// the mesh's bounding box: Σ vol(box_t ⊕ q) / vol(box ⊕ q). O(n). About 34 for the demo's blob.
double triangles_per_query(const TriangleMesh& mesh);
// Throws InputError (naming `name`) if triangles_per_query exceeds kMaxMeshTrianglesPerQuery.
void check_query_cost(const TriangleMesh& mesh, const std::string& name);

// From memory; `name` is used in messages.
TriangleMesh parse_obj(const std::string& text, const std::string& name);
TriangleMesh parse_stl(const std::string& bytes, const std::string& name);

}  // namespace hapticd::scene
