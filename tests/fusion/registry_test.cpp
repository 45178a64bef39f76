// The filter registry as its readers see it: the README table, the scene's filter section (errors at
// file:line:col), saving and restoring filter state, and the per-sensor heading correction.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "engine/fusion/fuse_stage.h"
#include "engine/fusion/registry.h"
#include "tests/fusion/synthetic.h"
#include "tests/scene/test_util.h"

namespace hapticd::fusion {
namespace {

using testing::HasSubstr;

std::string source_dir() { return std::getenv("HAPTICD_SOURCE_DIR") ? std::getenv("HAPTICD_SOURCE_DIR") : "."; }

TEST(Registry, ReadmeTableIsTheRegistry) {
  std::ifstream in(source_dir() + "/engine/fusion/README.md");
  ASSERT_TRUE(in) << "engine/fusion/README.md not found";
  std::ostringstream text;
  text << in.rdbuf();
  const std::string table = filter_table_markdown();
  EXPECT_NE(text.str().find(table), std::string::npos)
      << "engine/fusion/README.md's filter table differs from the registry; the table should read:\n"
      << table;
}

TEST(Registry, EveryDefaultIsInItsRangeAndCompiles) {
  ASSERT_FALSE(filter_names().empty());
  for (const FilterDecl& f : filter_decls()) {
    ParamMap all;
    for (const ParamDecl& p : f.params) {
      EXPECT_GE(p.default_value, p.min) << f.name << "." << p.key;
      EXPECT_LE(p.default_value, p.max) << f.name << "." << p.key;
      all[p.key] = p.default_value;
    }
    const FilterModel m = make_filter_model(f.name, all, 0.01);
    EXPECT_EQ(m.name(), f.name);
  }
}

TEST(Registry, BadNameKeyOrRangeIsAnInputError) {
  EXPECT_THAT([] { make_filter_model("nope", {}, 0.01); },
              testing::ThrowsMessage<InputError>(HasSubstr("valid filters: gn-cf, madgwick, ekf")));
  EXPECT_THAT(
      [] {
        make_filter_model("ekf", {{"sigma", 1.0}}, 0.01);
      },
      testing::ThrowsMessage<InputError>(HasSubstr("valid keys: tau_w_s, sigma_w_proc")));
  EXPECT_THAT(
      [] {
        make_filter_model("gn-cf", {{"iterations", 0.0}}, 0.01);
      },
      testing::ThrowsMessage<InputError>(HasSubstr("parameter iterations of filter gn-cf must be in [1, 10]")));
  EXPECT_THAT(
      [] {
        make_filter_model("robust", {{"tau_mag_s", -1.0}}, 0.01);
      },
      testing::ThrowsMessage<InputError>(HasSubstr("must be ≥ 0 s, got -1")));
}

// ---- the scene's filter section reads the registry ----

TEST(SceneFilter, NameAndParametersFromTheRegistry) {
  const scene::SceneSpec s =
      scene::test::parse("format: hapticd-scene/1\nfilter: {name: robust, params: {tau_mag_s: 10}}\n");
  EXPECT_EQ(s.filter.name, "robust");
  EXPECT_DOUBLE_EQ(s.filter.params.get("tau_mag_s", 0), 10.0);
  EXPECT_EQ(scene::test::parse("format: hapticd-scene/1\n").filter.name, "gn-cf");
}

TEST(SceneFilter, ErrorsNameTheirPlace) {
  const std::string head = "format: hapticd-scene/1\n";
  auto one = [](const std::string& yaml) {
    const auto errs = scene::test::errors_of(yaml);
    EXPECT_EQ(errs.size(), 1u);
    return errs.empty() ? scene::Diagnostic{} : errs[0];
  };
  scene::Diagnostic e = one(head + "filter: {name: madgwik}\n");
  EXPECT_EQ(e.where.file, "inline.yaml");
  EXPECT_EQ(e.where.line, 2);
  EXPECT_EQ(e.where.column, 16);
  EXPECT_THAT(e.message, HasSubstr("expected one of 'gn-cf', 'madgwick', 'ekf', 'robust'"));
  EXPECT_THAT(e.message, HasSubstr("did you mean 'madgwick'?"));

  e = one(head + "filter:\n  name: robust\n  params: {tau_mag: 10}\n");
  EXPECT_EQ(e.where.line, 4);
  EXPECT_EQ(e.where.column, 21);
  EXPECT_EQ(e.key, "tau_mag");
  EXPECT_THAT(e.message, HasSubstr("unknown parameter 'tau_mag' for filter robust; valid keys: tau_acc_s"));
  EXPECT_THAT(e.message, HasSubstr("did you mean 'tau_mag_s'?"));

  e = one(head + "filter:\n  name: gn-cf\n  params: {k: 0.5, iterations: 20}\n");
  EXPECT_EQ(e.where.line, 4);
  EXPECT_EQ(e.where.column, 32);
  EXPECT_THAT(e.message, HasSubstr("parameter iterations of filter gn-cf must be in [1, 10], got 20"));
}

// ---- state: save, run, restore, run again ----

class EachFilterState : public ::testing::TestWithParam<std::string> {};

struct Output {
  Quat q;
  FilterStatus status;
};

bool bit_identical(const Output& a, const Output& b) {
  return std::memcmp(a.q.coeffs().data(), b.q.coeffs().data(), 4 * sizeof(double)) == 0 &&
         a.status.flags == b.status.flags &&
         std::memcmp(a.status.gyr_bias_rad_s.data(), b.status.gyr_bias_rad_s.data(), 3 * sizeof(double)) == 0;
}

TEST_P(EachFilterState, SaveRunRestoreRunAgainIsBitIdentical) {
  // turning, slow magnetometer, gyro bias, a field disturbance from 6 s to 9 s: every part of the state moves
  const Quat q0(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
  const auto s = test::synth(14, 100, q0, Vec3(0.3, -0.2, 0.5), 3, Vec3(0.01, -0.02, 0.005),
                             [](double t) { return (t > 6 && t < 9) ? Vec3(25, -10, 5) : Vec3::Zero(); });
  Filter f = make_filter(GetParam(), {}, 0.01);
  const std::size_t N = 700, M = 500;
  auto run = [&](std::size_t from, std::size_t count) {
    std::vector<Output> out;
    for (std::size_t i = from; i < from + count; ++i) {
      f.update(s[i].gyr, s[i].acc, s[i].has_mag ? &s[i].mag : nullptr, 0.01);
      out.push_back({f.q_WS(), f.status()});
    }
    return out;
  };
  run(0, N);
  const FilterData saved = f.data;
  const std::vector<Output> first = run(N, M);
  f.rotate_heading(0.3);  // and the state is really disturbed before the restore
  run(0, 50);
  f.data = saved;
  const std::vector<Output> again = run(N, M);
  ASSERT_EQ(first.size(), again.size());
  for (std::size_t i = 0; i < M; ++i) ASSERT_TRUE(bit_identical(first[i], again[i])) << "sample " << N + i;
  // the run moved the estimate: the test compares something
  EXPECT_GT(quat_angle_between(first.front().q, first.back().q), 0.5);
}

INSTANTIATE_TEST_SUITE_P(Filters, EachFilterState, ::testing::ValuesIn(filter_names()), [](const auto& param_info) {
  std::string n = param_info.param;
  for (char& c : n)
    if (c == '-') c = '_';
  return n;
});

// ---- rotate_heading through the fusion Model/Data ----

TEST(FuseRotateHeading, TurnsTheSensorsFilterAndItsQWS) {
  const FusionModel m = make_fusion_model(2, "robust", {}, 0.01);
  FusionData d;
  make_fusion_data(m, d);
  const Quat q0(Eigen::AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()));
  const auto s = test::synth(0.5, 100, q0, Vec3::Zero());
  for (const auto& x : s) {
    for (int i = 0; i < 2; ++i) {
      SensorFusionData& sd = d.sensors[static_cast<std::size_t>(i)];
      sd.present = sd.imu_fresh = sd.mag_fresh = true;
      sd.gyr_rad_s = x.gyr;
      sd.acc_m_s2 = x.acc;
      sd.mag_uT = x.mag;
    }
    fuse_step(m, d, 0.01);
  }
  const Quat before = d.sensors[1].q_WS;
  const Quat other = d.sensors[0].q_WS;
  rotate_heading(m, d, 1, 0.2);
  const Quat turned = Quat(Eigen::AngleAxisd(0.2, Vec3::UnitZ())) * before;
  EXPECT_LT(quat_angle_between(d.sensors[1].q_WS, turned), 1e-9);
  EXPECT_LT(quat_angle_between(d.sensors[1].filter.guard.q_WS, turned), 1e-9);
  EXPECT_EQ(d.sensors[0].q_WS.coeffs(), other.coeffs());  // only that sensor
  rotate_heading(m, d, 5, 0.2);                           // beyond sensor_count: ignored
  rotate_heading(m, d, -1, 0.2);
  EXPECT_LT(quat_angle_between(d.sensors[1].q_WS, turned), 1e-9);
}

}  // namespace
}  // namespace hapticd::fusion
