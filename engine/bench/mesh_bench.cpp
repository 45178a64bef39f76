#include "engine/bench/mesh_bench.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "engine/contact/contact_world.h"
#include "engine/core/error.h"
#include "engine/scene/mesh.h"

namespace hapticd::bench {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void put_vertex(std::string& out, double x, double y, double z) {
  char line[96];
  const int n = std::snprintf(line, sizeof line, "v %.9f %.9f %.9f\n", x, y, z);
  out.append(line, static_cast<size_t>(n));
}

// A temporary OBJ file, removed on scope exit: the bench reads the mesh the way a scene does.
struct TempFile {
  std::string path;
  explicit TempFile(const std::string& text) {
    path = (std::filesystem::temp_directory_path() / ("hapticd_bench_mesh_" + std::to_string(::getpid()) + ".obj"))
               .string();
    std::ofstream(path, std::ios::binary) << text;
  }
  ~TempFile() { std::filesystem::remove(path); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
};

std::string make_obj(const std::string& shape, std::int64_t n) {
  if (shape == "blob") return blob_obj(n);
  if (shape == "fan") return fan_obj(n);
  throw InputError("bench mesh: --shape must be blob or fan, not '" + shape + "'");
}

}  // namespace

std::string blob_obj(std::int64_t triangles, double radius_m) {
  // rings × (segments) grid with a vertex at each pole: 2·segments·(rings - 1) triangles.
  const auto rings = std::max<std::int64_t>(2, std::llround(std::sqrt(static_cast<double>(triangles) / 4.0)) + 1);
  const auto segments = std::max<std::int64_t>(3, std::llround(static_cast<double>(triangles) / (2.0 * (rings - 1))));
  std::string out = "# bumpy sphere for hapticd bench mesh\n";
  out.reserve(static_cast<size_t>(60 * triangles));
  auto bumpy = [&](double x, double y, double z) {  // make-blob-mesh.py's radial bumps on a unit direction
    const double r = radius_m * (1.0 + 0.12 * std::sin(3 * x + 1) * std::cos(4 * y) + 0.08 * std::sin(5 * z));
    put_vertex(out, x * r, y * r, z * r);
  };
  bumpy(0, 0, 1);  // vertex 1: north pole
  for (std::int64_t i = 1; i < rings; ++i) {
    const double theta = M_PI * static_cast<double>(i) / static_cast<double>(rings);
    for (std::int64_t j = 0; j < segments; ++j) {
      const double phi = 2 * M_PI * static_cast<double>(j) / static_cast<double>(segments);
      bumpy(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    }
  }
  bumpy(0, 0, -1);  // south pole
  const std::int64_t south = 2 + (rings - 1) * segments;
  auto ring = [&](std::int64_t i, std::int64_t j) { return 2 + (i - 1) * segments + (j % segments); };  // 1-based
  char line[96];
  auto face = [&](std::int64_t a, std::int64_t b, std::int64_t c) {
    const int n = std::snprintf(line, sizeof line, "f %lld %lld %lld\n", static_cast<long long>(a),
                                static_cast<long long>(b), static_cast<long long>(c));
    out.append(line, static_cast<size_t>(n));
  };
  for (std::int64_t j = 0; j < segments; ++j) face(1, ring(1, j), ring(1, j + 1));  // outward (counter-clockwise)
  for (std::int64_t i = 1; i + 1 < rings; ++i)
    for (std::int64_t j = 0; j < segments; ++j) {
      face(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      face(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  for (std::int64_t j = 0; j < segments; ++j) face(south, ring(rings - 1, j + 1), ring(rings - 1, j));
  return out;
}

std::string fan_obj(std::int64_t vertices, double radius_m) {
  std::string out = "# one polygon for hapticd bench mesh\n";
  out.reserve(static_cast<size_t>(40 * vertices));
  for (std::int64_t i = 0; i < vertices; ++i) {
    const double phi = 2 * M_PI * static_cast<double>(i) / static_cast<double>(vertices);
    put_vertex(out, radius_m * std::cos(phi), radius_m * std::sin(phi), 0.0);
  }
  out += "f";
  char ref[24];
  for (std::int64_t i = 1; i <= vertices; ++i)
    out.append(ref, static_cast<size_t>(std::snprintf(ref, sizeof ref, " %lld", static_cast<long long>(i))));
  out += "\n";
  return out;
}

MeshBenchResult run_mesh_bench(const MeshBenchConfig& config) {
  MeshBenchResult r;
  r.shape = config.shape;
  {
    const TempFile file(make_obj(config.shape, config.triangles));
    r.file_bytes = static_cast<std::int64_t>(std::filesystem::file_size(file.path));
    const auto t0 = Clock::now();
    const std::clock_t cpu0 = std::clock();
    contact::ColliderDesc d;
    d.name = "mesh";
    d.shape = contact::ShapeType::kMesh;
    // As a scene loads it, but measured instead of refused where a query would be too costly (the fan).
    d.mesh = scene::load_mesh(file.path);
    scene::scale_mesh(d.mesh, 1.0, file.path);
    r.triangles_per_query = scene::triangles_per_query(d.mesh);
    r.parse_s = seconds_since(t0);
    r.triangles = static_cast<std::int64_t>(d.mesh.triangles.size());
    r.vertices = static_cast<std::int64_t>(d.mesh.vertices_m.size());
    const contact::ContactWorld world(std::span<const contact::ColliderDesc>(&d, 1), contact::WorldParams{});
    r.startup_s = seconds_since(t0);
    r.startup_cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    const contact::MeshPrepTimes& p = world.mesh_prep_times();
    r.weld_s = p.weld_s;
    r.bvh_s = p.bvh_s;
    r.edge_info_s = p.edge_info_s;
    r.welded_positions = p.welded_positions;
    r.shared_edges = p.shared_edges;
  }
  // Bullet's edge map is quadratic on the fan: compare where it finishes in seconds.
  r.reference_triangles =
      config.reference_triangles > 0 ? config.reference_triangles : (config.shape == "fan" ? 20'000 : 200'000);
  {
    const TempFile file(make_obj(config.shape, r.reference_triangles));
    contact::ColliderDesc d;
    d.name = "reference";
    d.shape = contact::ShapeType::kMesh;
    d.mesh = scene::load_mesh(file.path);
    r.reference_triangles = static_cast<std::int64_t>(d.mesh.triangles.size());
    r.reference_bullet_s = contact::bullet_edge_info_seconds(d.mesh);
    const contact::ContactWorld world(std::span<const contact::ColliderDesc>(&d, 1), contact::WorldParams{});
    r.reference_ours_s = world.mesh_prep_times().weld_s + world.mesh_prep_times().edge_info_s;
  }
  return r;
}

}  // namespace hapticd::bench
