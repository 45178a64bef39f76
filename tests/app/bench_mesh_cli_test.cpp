// `hapticd bench mesh` smoke run: one JSON line per mesh with the per-phase figures, on small meshes.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

#include "tests/support/hapticd_exe.h"

namespace {

std::string run(const std::string& cmd, int& status) { return hapticd::test::run_command(cmd, status); }

TEST(BenchMeshCli, PrintsThePhasesAndBulletSideBySide) {
  const std::string exe = hapticd::test::hapticd_exe();
  for (const char* shape : {"blob", "fan"}) {
    int status = -1;
    const std::string out = run(exe + " bench mesh --shape " + shape + " --triangles 20000 --reference 2000", status);
    ASSERT_EQ(status, 0) << out;
    const auto j = nlohmann::json::parse(out);
    EXPECT_EQ(j["shape"], shape);
    EXPECT_NEAR(j["triangles"].get<double>(), 20000, 400) << out;
    EXPECT_GT(j["shared_edges"].get<int>(), 10000) << out;  // connected: most edges are shared
    for (const char* k : {"parse_s", "bvh_s", "edge_info_s", "startup_s", "reference_bullet_edge_info_s"})
      EXPECT_GT(j[k].get<double>(), 0.0) << k;
    EXPECT_GE(j["startup_s"].get<double>(), j["parse_s"].get<double>() + j["bvh_s"].get<double>());
    EXPECT_NEAR(j["reference_triangles"].get<double>(), 2000, 100) << out;
  }
  // The fan's boxes all overlap: far over the scene loader's query-cost bound.
  int status = -1;
  const auto fan =
      nlohmann::json::parse(run(exe + " bench mesh --shape fan --triangles 20000 --reference 100", status));
  EXPECT_GT(fan["triangles_per_query"].get<double>(), 2048);
}

}  // namespace
