// device::compile: the scene's devices: section → DeviceModel, errors at the offending key's place.
#include "engine/device/compile.h"

#include <gtest/gtest.h>

namespace hapticd::device {
namespace {

scene::DeviceSpec spec_with(std::map<std::string, double> geometry) {
  scene::DeviceSpec d;
  d.finger = Finger::kMiddle;
  d.max_force_N = 1.2;
  d.where = SourceLocation{"s.yaml", 10, 5};
  int col = 20;
  for (const auto& [k, v] : geometry) d.geometry.entries[k] = scene::Param{v, SourceLocation{"s.yaml", 11, col++}};
  return d;
}

SourceLocation error_at(const scene::DeviceSpec& d) {
  try {
    params_from_scene(d, 0);
  } catch (const InputError& e) {
    return e.where();
  }
  ADD_FAILURE() << "no error";
  return {};
}

TEST(DeviceCompile, OverridesAndUnits) {
  const DeviceParams p =
      params_from_scene(spec_with({{"r_static_m", 0.012}, {"phi0_deg", 90}, {"horn_radius_m", 0.01}}), 0);
  EXPECT_EQ(p.finger, Finger::kMiddle);
  EXPECT_EQ(p.name, "middle");
  EXPECT_DOUBLE_EQ(p.geometry.r_static_m, 0.012);
  EXPECT_NEAR(p.geometry.phi0_rad, kPi / 2, 1e-12);  // degrees in the file
  EXPECT_EQ(p.geometry.actuation, Actuation::kHorn);
  EXPECT_DOUBLE_EQ(p.render.f_max_N, 1.2);
  scene::DeviceSpec index = spec_with({});
  index.finger = Finger::kIndex;
  const DeviceModel m = compile({spec_with({}), index}, 1000.0);
  EXPECT_EQ(m.count, 2);
  EXPECT_EQ(m.params[1].finger, Finger::kIndex);
  EXPECT_THROW(compile({spec_with({}), spec_with({})}, 1000.0), InputError);  // two on the middle finger
}

TEST(DeviceCompile, ErrorsNameTheKey) {
  EXPECT_EQ(error_at(spec_with({{"r_statik_m", 0.01}})).column, 20);                              // unknown key
  EXPECT_EQ(error_at(spec_with({{"horn_radius_m", 0.01}, {"spool_radius_m", 0.005}})).line, 11);  // spool and horn
  EXPECT_EQ(error_at(spec_with({{"skin_k_n_m", 100}, {"skin_b_n_m", 1}})).line, 11);              // two skin laws
}

}  // namespace
}  // namespace hapticd::device
