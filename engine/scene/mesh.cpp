#include "engine/scene/mesh.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace hapticd::scene {

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLocation{path, 0, 0}, "cannot open mesh file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

bool finite_vertex(const Vec3& v) { return v.allFinite(); }

}  // namespace

TriangleMesh parse_obj(const std::string& text, const std::string& name) {
  TriangleMesh m;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::vector<int32_t> face;
  while (std::getline(in, line)) {
    ++line_no;
    const SourceLocation at{name, line_no, 0};
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      Vec3 v;
      if (!(ls >> v.x() >> v.y() >> v.z()) || !finite_vertex(v))
        throw InputError(at, "expected 'v x y z' with three finite numbers");
      m.vertices_m.push_back(v);
    } else if (tag == "f") {
      face.clear();
      std::string ref;
      while (ls >> ref) {
        // "i", "i/t", "i//n", "i/t/n": only the vertex index matters.
        const std::string idx = ref.substr(0, ref.find('/'));
        char* end = nullptr;
        const long long i = std::strtoll(idx.c_str(), &end, 10);
        if (idx.empty() || *end != '\0') throw InputError(at, "bad face index '" + ref + "'");
        const long long n = static_cast<long long>(m.vertices_m.size());
        const long long k = i > 0 ? i - 1 : n + i;  // OBJ is 1-based; negative counts back from the last vertex
        if (i == 0 || k < 0 || k >= n)
          throw InputError(at, "face index " + idx + " out of range (" + std::to_string(n) + " vertices so far)");
        face.push_back(static_cast<int32_t>(k));
      }
      if (face.size() < 3) throw InputError(at, "a face needs at least 3 vertices");
      for (size_t j = 1; j + 1 < face.size(); ++j) m.triangles.push_back({face[0], face[j], face[j + 1]});
    }
    // Other records (vn, vt, o, g, s, usemtl, mtllib, l, ...) do not matter for collision.
  }
  if (m.triangles.empty()) throw InputError(SourceLocation{name, 0, 0}, "mesh has no faces");
  return m;
}

TriangleMesh parse_stl(const std::string& bytes, const std::string& name) {
  TriangleMesh m;
  // Binary: 80-byte header, uint32 count, 50 bytes per triangle. Some binary files start with "solid"
  // too, so the size decides.
  if (bytes.size() >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50ull * n) {
      if (n == 0) throw InputError(SourceLocation{name, 0, 0}, "mesh has no faces");
      m.vertices_m.reserve(3ull * n);
      m.triangles.reserve(n);
      for (uint32_t t = 0; t < n; ++t) {
        const char* rec = bytes.data() + 84 + 50ull * t + 12;  // skip the normal
        for (int c = 0; c < 3; ++c) {
          float xyz[3];
          std::memcpy(xyz, rec + 12 * c, 12);
          const Vec3 v(static_cast<double>(xyz[0]), static_cast<double>(xyz[1]), static_cast<double>(xyz[2]));
          if (!finite_vertex(v))
            throw InputError(SourceLocation{name, 0, 0}, "triangle " + std::to_string(t) + " has a non-finite vertex");
          m.vertices_m.push_back(v);
        }
        const auto i = static_cast<int32_t>(3 * t);
        m.triangles.push_back({i, i + 1, i + 2});
      }
      return m;
    }
  }
  const auto first = bytes.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || bytes.compare(first, 5, "solid") != 0)
    throw InputError(SourceLocation{name, 0, 0},
                     "not an STL file (neither ASCII 'solid ...' nor a binary STL of consistent size)");
  std::istringstream in(bytes);
  std::string line;
  int line_no = 0;
  int in_facet = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag)) continue;
    if (tag == "vertex") {
      Vec3 v;
      if (!(ls >> v.x() >> v.y() >> v.z()) || !finite_vertex(v))
        throw InputError(SourceLocation{name, line_no, 0}, "expected 'vertex x y z' with three finite numbers");
      m.vertices_m.push_back(v);
      ++in_facet;
    } else if (tag == "endloop") {
      if (in_facet != 3)
        throw InputError(SourceLocation{name, line_no, 0},
                         "a facet needs exactly 3 vertices, got " + std::to_string(in_facet));
      const auto i = static_cast<int32_t>(m.vertices_m.size() - 3);
      m.triangles.push_back({i, i + 1, i + 2});
      in_facet = 0;
    }
  }
  if (m.triangles.empty()) throw InputError(SourceLocation{name, 0, 0}, "mesh has no faces");
  return m;
}

TriangleMesh load_obj(const std::string& path) { return parse_obj(read_file(path), path); }
TriangleMesh load_stl(const std::string& path) { return parse_stl(read_file(path), path); }

TriangleMesh load_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == "obj") return load_obj(path);
  if (ext == "stl") return load_stl(path);
  throw InputError(SourceLocation{path, 0, 0}, "unsupported mesh format '." + ext + "': expected .obj or .stl");
}

}  // namespace hapticd::scene
