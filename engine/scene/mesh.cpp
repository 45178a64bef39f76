#include "engine/scene/mesh.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string_view>

#include "engine/core/input_file.h"

namespace hapticd::scene {

namespace {

std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

bool finite_vertex(const Vec3& v) { return v.allFinite(); }

// Text formats are read line by line and token by token from the file's bytes (no stream per line:
// a 2 M-triangle OBJ is parsed in about a second).
class Lines {
 public:
  explicit Lines(std::string_view text) : rest_(text) {}
  bool next(std::string_view& line) {
    if (rest_.empty()) return false;
    const size_t nl = rest_.find('\n');
    line = rest_.substr(0, nl);
    rest_ = nl == std::string_view::npos ? std::string_view() : rest_.substr(nl + 1);
    ++number_;
    return true;
  }
  int number() const { return number_; }

 private:
  std::string_view rest_;
  int number_ = 0;
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// The next whitespace-separated token of `line` (empty at the end); consumes it.
std::string_view next_token(std::string_view& line) {
  size_t b = 0;
  while (b < line.size() && is_space(line[b])) ++b;
  size_t e = b;
  while (e < line.size() && !is_space(line[e])) ++e;
  const std::string_view token = line.substr(b, e - b);
  line.remove_prefix(e);
  return token;
}

template <typename T>
bool parse_whole(std::string_view token, T& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);  // from_chars takes no '+'
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

// Three numbers from `line` into v: false if any is missing, malformed or not finite.
bool read_vertex(std::string_view& line, Vec3& v) {
  for (int i = 0; i < 3; ++i)
    if (!parse_whole(next_token(line), v[i])) return false;
  return finite_vertex(v);
}

[[noreturn]] void too_many(const SourceLocation& at, const char* what, std::int64_t limit) {
  throw InputError(at, std::string("more than ") + std::to_string(limit) + " " + what +
                           " (the limit for a mesh collider; split or decimate the mesh)");
}

void add_vertex(TriangleMesh& m, const Vec3& v, const SourceLocation& at) {
  if (static_cast<std::int64_t>(m.vertices_m.size()) >= kMaxMeshVertices) too_many(at, "vertices", kMaxMeshVertices);
  m.vertices_m.push_back(v);
}

void check_triangle_room(const TriangleMesh& m, std::int64_t more, const SourceLocation& at) {
  if (static_cast<std::int64_t>(m.triangles.size()) + more > kMaxMeshTriangles)
    too_many(at, "triangles", kMaxMeshTriangles);
}

}  // namespace

TriangleMesh parse_obj(const std::string& text, const std::string& name) {
  TriangleMesh m;
  Lines lines(text);
  std::string_view line;
  std::vector<int32_t> face;
  while (lines.next(line)) {
    const SourceLocation at{name, lines.number(), 0};
    const std::string_view tag = next_token(line);
    if (tag.empty() || tag[0] == '#') continue;
    if (tag == "v") {
      Vec3 v;
      if (!read_vertex(line, v)) throw InputError(at, "expected 'v x y z' with three finite numbers");
      add_vertex(m, v, at);
    } else if (tag == "f") {
      face.clear();
      for (std::string_view ref = next_token(line); !ref.empty(); ref = next_token(line)) {
        // "i", "i/t", "i//n", "i/t/n": only the vertex index matters.
        const std::string_view idx = ref.substr(0, ref.find('/'));
        long long i = 0;
        if (!parse_whole(idx, i)) throw InputError(at, "bad face index '" + std::string(ref) + "'");
        const auto n = static_cast<long long>(m.vertices_m.size());
        const long long k = i > 0 ? i - 1 : n + i;  // OBJ is 1-based; negative counts back from the last vertex
        if (i == 0 || k < 0 || k >= n)
          throw InputError(
              at, "face index " + std::string(idx) + " out of range (" + std::to_string(n) + " vertices so far)");
        face.push_back(static_cast<int32_t>(k));
      }
      if (face.size() < 3) throw InputError(at, "a face needs at least 3 vertices");
      check_triangle_room(m, static_cast<std::int64_t>(face.size()) - 2, at);
      for (size_t j = 1; j + 1 < face.size(); ++j) m.triangles.push_back({face[0], face[j], face[j + 1]});
    }
    // Other records (vn, vt, o, g, s, usemtl, mtllib, l, ...) do not matter for collision.
  }
  if (m.triangles.empty()) throw InputError(SourceLocation{name, 0, 0}, "mesh has no faces");
  return m;
}

TriangleMesh parse_stl(const std::string& bytes, const std::string& name) {
  TriangleMesh m;
  const SourceLocation file{name, 0, 0};
  // Binary: 80-byte header, uint32 count, 50 bytes per triangle. Some binary files start with "solid"
  // too, so the size decides. The count is checked against the cap before anything is allocated.
  if (bytes.size() >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50ull * n) {
      if (n == 0) throw InputError(file, "mesh has no faces");
      check_triangle_room(m, n, file);
      m.vertices_m.reserve(3ull * n);
      m.triangles.reserve(n);
      for (uint32_t t = 0; t < n; ++t) {
        const char* rec = bytes.data() + 84 + 50ull * t + 12;  // skip the normal
        for (int c = 0; c < 3; ++c) {
          float xyz[3];
          std::memcpy(xyz, rec + 12 * c, 12);
          const Vec3 v(static_cast<double>(xyz[0]), static_cast<double>(xyz[1]), static_cast<double>(xyz[2]));
          if (!finite_vertex(v)) throw InputError(file, "triangle " + std::to_string(t) + " has a non-finite vertex");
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
    throw InputError(file, "not an STL file (neither ASCII 'solid ...' nor a binary STL of consistent size)");
  Lines lines(bytes);
  std::string_view line;
  int in_facet = 0;
  while (lines.next(line)) {
    const SourceLocation at{name, lines.number(), 0};
    const std::string_view tag = next_token(line);
    if (tag == "vertex") {
      Vec3 v;
      if (!read_vertex(line, v)) throw InputError(at, "expected 'vertex x y z' with three finite numbers");
      add_vertex(m, v, at);
      ++in_facet;
    } else if (tag == "endloop") {
      if (in_facet != 3) throw InputError(at, "a facet needs exactly 3 vertices, got " + std::to_string(in_facet));
      check_triangle_room(m, 1, at);
      const auto i = static_cast<int32_t>(m.vertices_m.size() - 3);
      m.triangles.push_back({i, i + 1, i + 2});
      in_facet = 0;
    }
  }
  if (m.triangles.empty()) throw InputError(file, "mesh has no faces");
  return m;
}

TriangleMesh load_obj(const std::string& path) {
  return parse_obj(read_input_file(path, "mesh", kMaxMeshFileBytes), path);
}
TriangleMesh load_stl(const std::string& path) {
  return parse_stl(read_input_file(path, "mesh", kMaxMeshFileBytes), path);
}

TriangleMesh load_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == "obj") return load_obj(path);
  if (ext == "stl") return load_stl(path);
  throw InputError(SourceLocation{path, 0, 0}, "unsupported mesh format '." + ext + "': expected .obj or .stl");
}

void scale_mesh(TriangleMesh& mesh, double scale, const std::string& name) {
  for (size_t i = 0; i < mesh.vertices_m.size(); ++i) {
    Vec3& v = mesh.vertices_m[i];
    v *= scale;
    // Checked after scaling: a finite file vertex can overflow (10 × 1e308), and a vertex kilometres
    // away is a unit mistake that would also wreck the BVH's quantisation of the mesh.
    if (!finite_vertex(v) || v.cwiseAbs().maxCoeff() > kMaxMeshExtent_m) {
      std::ostringstream why;
      why << "vertex " << i + 1 << " times scale " << scale << " is at (" << v.x() << ", " << v.y() << ", " << v.z()
          << ") m: every vertex must be finite and within " << kMaxMeshExtent_m << " m of the mesh origin";
      throw InputError(SourceLocation{name, 0, 0}, why.str());
    }
  }
}

double triangles_per_query(const TriangleMesh& mesh) {
  if (mesh.vertices_m.empty()) return 0;
  const double q = kMeshQueryBox_m;
  auto inflated_volume = [q](const Vec3& lo, const Vec3& hi) { return ((hi - lo).array() + q).prod(); };
  Vec3 lo = mesh.vertices_m[0], hi = lo;
  for (const Vec3& v : mesh.vertices_m) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  double sum = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices_m[static_cast<size_t>(t[0])];
    const Vec3& b = mesh.vertices_m[static_cast<size_t>(t[1])];
    const Vec3& c = mesh.vertices_m[static_cast<size_t>(t[2])];
    sum += inflated_volume(a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c));
  }
  return sum / inflated_volume(lo, hi);
}

void check_query_cost(const TriangleMesh& mesh, const std::string& name) {
  const double n = triangles_per_query(mesh);
  if (n <= kMaxMeshTrianglesPerQuery) return;
  std::ostringstream why;
  why << "a fingertip query (a " << kMeshQueryBox_m * 100 << " cm box) would test about " << std::llround(n)
      << " triangles (at most " << kMaxMeshTrianglesPerQuery
      << "): the mesh has long overlapping triangles (a large polygon, fan-triangulated?) or is too dense"
         " for its size; re-triangulate or decimate it";
  throw InputError(SourceLocation{name, 0, 0}, why.str());
}

TriangleMesh load_mesh(const std::string& path, double scale) {
  TriangleMesh m = load_mesh(path);
  scale_mesh(m, scale, path);
  check_query_cost(m, path);
  return m;
}

}  // namespace hapticd::scene
