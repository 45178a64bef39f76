// The per-device calibration file.
#include <gtest/gtest.h>

#include <string>

#include "engine/core/error.h"
#include "engine/device/calibration.h"

namespace hapticd::device {
namespace {

std::string error_of(const std::string& text) {
  DeviceParams p;
  try {
    load_calibration_json(text, "cal.json", p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Calibration, AppliesServosAndSkin) {
  DeviceParams p;
  load_calibration_json(R"({
    "format": "hapticd-device-calibration/1",
    "device": "right-index-01",
    "servos": [
      {"neutral_us": 1480, "us_per_deg": 10.5, "min_us": 1000, "max_us": 2000, "direction": -1},
      {"neutral_us": 1510},
      {}
    ],
    "servo_range_deg": 45,
    "skin": {"law": "table", "delta_m": [0, 0.001, 0.002], "force_N": [0, 0.4, 1.5]}
  })",
                        "cal.json", p);
  EXPECT_EQ(p.calibration[0].neutral_us, 1480.0);
  EXPECT_EQ(p.calibration[0].us_per_deg, 10.5);
  EXPECT_EQ(p.calibration[0].direction, -1);
  EXPECT_EQ(p.calibration[1].neutral_us, 1510.0);
  EXPECT_EQ(p.calibration[1].min_us, 900.0);  // default kept
  EXPECT_EQ(p.servo.range_deg, 45.0);
  EXPECT_EQ(p.skin.law, SkinLaw::kTable);
  EXPECT_EQ(p.skin.table_points, 3);
}

TEST(Calibration, ErrorsNameTheKeyOrPlace) {
  EXPECT_NE(error_of("{\n  \"servos\": [1,\n}").find("cal.json:3:1"), std::string::npos)
      << error_of("{\n  \"servos\": [1,\n}");
  EXPECT_NE(error_of(R"({"servos": [{}, {}]})").find("servos: expected a list of 3"), std::string::npos);
  EXPECT_NE(error_of(R"({"servos": [{}, {"neutral": 1500}, {}]})").find("servos[1].neutral: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"servos": [{}, {}, {"min_us": "low"}]})").find("servos[2].min_us: expected a number"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"servos": [{"neutral_us": 3000}, {}, {}]})").find("neutral_us"), std::string::npos);
  EXPECT_NE(error_of(R"({"skin": {"law": "rubber"}})").find("skin.law"), std::string::npos);
  EXPECT_NE(error_of(R"({"colour": 1})").find("colour: unknown key"), std::string::npos);
}

TEST(Calibration, MissingFile) {
  DeviceParams p;
  EXPECT_THROW(load_calibration_file("/nonexistent/cal.json", p), InputError);
}

}  // namespace
}  // namespace hapticd::device
