// Arbitrary bytes as an OBJ and as an STL mesh: never crash; InputError is fine. Every triangle
// of an accepted mesh must index existing vertices.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "engine/scene/mesh.h"

namespace {
void check(const hapticd::scene::TriangleMesh& m) {
  for (const auto& t : m.triangles)
    for (int32_t i : t)
      if (i < 0 || static_cast<size_t>(i) >= m.vertices_m.size()) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    check(hapticd::scene::parse_obj(bytes, "fuzz.obj"));
  } catch (const hapticd::InputError&) {
  }
  try {
    check(hapticd::scene::parse_stl(bytes, "fuzz.stl"));
  } catch (const hapticd::InputError&) {
  }
  return 0;
}
