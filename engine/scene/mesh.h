// Triangle-mesh loaders for mesh colliders: Wavefront OBJ (v and f records; polygons are fan-
// triangulated; texture/normal indices ignored; negative indices count from the end) and STL (binary
// and ASCII, told apart by size). Errors throw InputError naming the file (and line for text formats).
#pragma once

#include <string>

#include "engine/scene/spec.h"

namespace hapticd::scene {

TriangleMesh load_mesh(const std::string& path);  // by extension: .obj or .stl (any case)
TriangleMesh load_obj(const std::string& path);
TriangleMesh load_stl(const std::string& path);

// From memory; `name` is used in messages.
TriangleMesh parse_obj(const std::string& text, const std::string& name);
TriangleMesh parse_stl(const std::string& bytes, const std::string& name);

}  // namespace hapticd::scene
