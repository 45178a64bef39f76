// hapticd bench mesh: a large mesh collider's start-up per phase, and Bullet's internal-edge map side by
// side (engine/bench/mesh_bench.h).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <iostream>
#include <string>
#include <vector>

#include "engine/app/subcommand.h"
#include "engine/bench/mesh_bench.h"
#include "engine/core/error.h"

namespace hapticd {

namespace {

void print(const bench::MeshBenchResult& r) {
  nlohmann::json j;
  j["bench"] = "mesh";
  j["shape"] = r.shape;
  j["triangles"] = r.triangles;
  j["vertices"] = r.vertices;
  j["file_bytes"] = r.file_bytes;
  j["parse_s"] = r.parse_s;
  j["triangles_per_query"] = r.triangles_per_query;
  j["weld_s"] = r.weld_s;
  j["bvh_s"] = r.bvh_s;
  j["edge_info_s"] = r.edge_info_s;
  j["startup_s"] = r.startup_s;
  j["startup_cpu_s"] = r.startup_cpu_s;
  j["welded_positions"] = r.welded_positions;
  j["shared_edges"] = r.shared_edges;
  j["reference_triangles"] = r.reference_triangles;
  j["reference_bullet_edge_info_s"] = r.reference_bullet_s;
  j["reference_ours_edge_info_s"] = r.reference_ours_s;
  j["reference_speedup"] = r.reference_ours_s > 0 ? r.reference_bullet_s / r.reference_ours_s : 0.0;
  std::cout << j.dump() << std::endl;
}

}  // namespace

void add_bench_mesh_command(CLI::App& bench) {
  auto opts = std::make_shared<bench::MeshBenchConfig>();
  auto shapes = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = bench.add_subcommand(
      "mesh", "Start-up of a generated mesh collider per phase, and Bullet's edge map side by side (JSON lines)");
  cmd->add_option("--shape", opts->shape, "blob (closed bumpy sphere) or fan (one polygon); default: all three runs")
      ->check(CLI::IsMember({"blob", "fan"}));
  cmd->add_option("--triangles", opts->triangles, "blob: triangles; fan: polygon vertices (with --shape)")
      ->check(CLI::Range(int64_t{3}, int64_t{2'000'000}));
  cmd->add_option("--reference", opts->reference_triangles,
                  "size of the Bullet side-by-side run (default: blob 200000, fan 20000)")
      ->check(CLI::Range(int64_t{3}, int64_t{2'000'000}));
  cmd->callback([opts, cmd] {
    hapticd::app::run_subcommand("bench mesh", [&] {
      if (cmd->count("--shape") > 0) {
        print(bench::run_mesh_bench(*opts));
        return kExitOk;
      }
      // The figures: 1 M and 2 M triangles, and the 200k-vertex polygon.
      const std::vector<std::pair<std::string, std::int64_t>> runs = {
          {"blob", 1'000'000}, {"blob", 2'000'000}, {"fan", 200'000}};
      for (const auto& [shape, n] : runs) {
        bench::MeshBenchConfig c = *opts;
        c.shape = shape;
        c.triangles = n;
        print(bench::run_mesh_bench(c));
      }
      return kExitOk;
    });
  });
}

}  // namespace hapticd
