// Driver options through the scene: the sim glove's declarations (drivers/glove/sim) are what the parser
// checks, the defaults they publish are the ones the glove uses, and without a catalogue the parser
// takes options as written.
#include <gtest/gtest.h>

#include "drivers/glove/sim/sim_glove.h"
#include "tests/scene/test_util.h"

namespace hapticd::scene {
namespace {

// Every sim option set to its declared default, in the file: the scene parser accepts each, and the
// glove reads them back (through the string map hapticd hands it) as its own defaults.
TEST(DriverOptions, SimDefaultsRoundTrip) {
  std::string yaml = "format: hapticd-scene/1\nglove:\n  driver: sim\n  options:\n";
  for (const OptionDecl& o : glove::sim::sim_glove_driver().options) {
    if (o.default_value == "none" || o.default_value == "the motion's own") continue;  // off unless given
    const std::string value = o.type == OptionType::kNumbers ? "[" + o.default_value + "]" : o.default_value;
    yaml += "    " + o.key + ": " + value + "\n";
  }
  const SceneSpec s = test::parse(yaml);
  const glove::sim::SimGloveOptions read = glove::sim::parse_sim_glove_options(s.glove.options.as_strings());
  const glove::sim::SimGloveOptions defaults;
  EXPECT_EQ(read.seed, defaults.seed);
  EXPECT_EQ(read.motion, defaults.motion);
  EXPECT_EQ(read.devices, defaults.devices);
  EXPECT_EQ(read.rate_Hz, defaults.rate_Hz);
  EXPECT_EQ(read.noise, defaults.noise);
  EXPECT_EQ(read.ranges.acc, defaults.ranges.acc);
  EXPECT_EQ(read.ranges.gyro, defaults.ranges.gyro);
  EXPECT_EQ(read.ranges.mag, defaults.ranges.mag);
  EXPECT_NEAR(read.motion_params.eight_follow_gain, defaults.motion_params.eight_follow_gain, 1e-6);
  EXPECT_TRUE(read.motion_params.p_W_palm.isApprox(defaults.motion_params.p_W_palm));
  EXPECT_TRUE(read.dipole_offset_from_sensor_m.isApprox(defaults.dipole_offset_from_sensor_m));
  EXPECT_EQ(read.imu.gyr_noise_dps_rtHz, defaults.imu.gyr_noise_dps_rtHz);
  EXPECT_EQ(read.stencil_step_s, defaults.stencil_step_s);
  EXPECT_EQ(read.room.dipole_count, 0);
}

// The string path checks the same declared ranges as the scene parser.
TEST(DriverOptions, SimStringPathUsesTheDeclaredRanges) {
  EXPECT_THROW(glove::sim::parse_sim_glove_options({{"inclination_deg", "100"}}), InputError);
  EXPECT_THROW(glove::sim::parse_sim_glove_options({{"palm_position_m", "1,2"}}), InputError);
  EXPECT_THROW(glove::sim::parse_sim_glove_options({{"seed", "1.5"}}), InputError);
  EXPECT_NO_THROW(glove::sim::parse_sim_glove_options({{"inclination_deg", "90"}}));
  const auto errors = test::errors_of("format: hapticd-scene/1\nglove:\n  options: {inclination_deg: 100}\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].message.find("in [-90, 90]"), std::string::npos);
}

TEST(DriverOptions, WithoutACatalogueOptionsAreTakenAsWritten) {
  const std::string yaml =
      "format: hapticd-scene/1\nglove:\n  driver: other\n  options: {n: 3, x: 0.5, on: true, name: abc, v: [1, 2]}\n";
  EXPECT_FALSE(test::errors_of(yaml).empty());  // with the catalogue: no driver 'other'
  const SceneSpec s = test::parse(yaml, ParseOptions{});
  EXPECT_EQ(s.glove.driver.kind, "other");
  EXPECT_EQ(s.glove.options.integer("n", 0), 3);
  EXPECT_DOUBLE_EQ(s.glove.options.number("x", 0), 0.5);
  EXPECT_TRUE(s.glove.options.boolean("on", false));
  EXPECT_EQ(s.glove.options.string("name", ""), "abc");
  EXPECT_EQ(s.glove.options.numbers("v", {}).size(), 2u);
}

}  // namespace
}  // namespace hapticd::scene
