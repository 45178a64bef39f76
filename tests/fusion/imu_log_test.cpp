// The single-sensor IMU log reader: errors name the line; gzip and plain CSV; slow magnetometer rows.
#include <gtest/gtest.h>

#include <zlib.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "engine/core/error.h"
#include "engine/fusion/imu_log.h"

namespace hapticd::fusion {
namespace {

std::string write_tmp(const std::string& name, const std::string& content) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << content;
  return path;
}

const char* kHeader = "t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,ref_qw,ref_qx,ref_qy,ref_qz,movement\n";

std::string error_of(const std::string& content) {
  try {
    read_imu_log(write_tmp("bad.csv", content));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ImuLog, ReadsRowsWithAndWithoutMagAndReference) {
  const std::string p =
      write_tmp("ok.csv", std::string(kHeader) + "0,0,0,0,0,0,9.8,1,2,3,,,,,0\n0.01,0.1,0,0,0,0,9.8,,,,1,0,0,0,1\n");
  const ImuLog log = read_imu_log(p);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_TRUE(log.has_mag[0]);
  EXPECT_FALSE(log.has_mag[1]);
  EXPECT_FALSE(log.has_ref[0]);
  EXPECT_TRUE(log.has_ref[1]);
  EXPECT_TRUE(log.movement[1]);
  EXPECT_DOUBLE_EQ(log.gyr_rad_s[1].x(), 0.1);
}

TEST(ImuLog, ReadsGzip) {
  const std::string p = ::testing::TempDir() + "/ok.csv.gz";
  gzFile f = gzopen(p.c_str(), "wb");
  const std::string c =
      "t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z\n0,0,0,0,0,0,9.8\n0.01,0,0,0,0,0,9.8\n0.02,0,0,0,0,0,9.8\n";
  gzwrite(f, c.data(), static_cast<unsigned>(c.size()));
  gzclose(f);
  const ImuLog log = read_imu_log(p);
  EXPECT_EQ(log.size(), 3u);
  EXPECT_FALSE(log.has_mag_column);
}

TEST(ImuLog, ErrorsNameTheLine) {
  EXPECT_NE(error_of("").find("empty"), std::string::npos);
  EXPECT_NE(error_of(kHeader).find("no data rows"), std::string::npos);
  EXPECT_NE(error_of(std::string(kHeader) + "0,0,0,0,0,0,9.8,1,2,3,,,,,0\n").find("too short"), std::string::npos);
  EXPECT_NE(error_of("t,gyr_x,gyr_y,acc_x,acc_y,acc_z\n0,0,0,0,0,9.8\n").find("missing column 'gyr_z'"),
            std::string::npos);
  const std::string two = "0,0,0,0,0,0,9.8,1,2,3,,,,,0\n";
  std::string e = error_of(std::string(kHeader) + two + "0.01,0,abc,0,0,0,9.8,1,2,3,,,,,0\n");
  EXPECT_NE(e.find(":3:3"), std::string::npos) << e;
  EXPECT_NE(e.find("not a number"), std::string::npos) << e;
  e = error_of(std::string(kHeader) + two + "0.01,0,nan,0,0,0,9.8,1,2,3,,,,,0\n");
  EXPECT_NE(e.find("non-finite"), std::string::npos) << e;
  e = error_of(std::string(kHeader) + two + "0.01,0,0,0,0,0,inf,1,2,3,,,,,0\n");
  EXPECT_NE(e.find("non-finite"), std::string::npos) << e;
  e = error_of(std::string(kHeader) + two + "0,0,0,0,0,0,9.8,1,2,3,,,,,0\n");
  EXPECT_NE(e.find(":3:1"), std::string::npos) << e;
  EXPECT_NE(e.find("time does not increase"), std::string::npos) << e;
  e = error_of(std::string(kHeader) + two + "0.01,0,0,0,0,0,9.8,1,2,3,,,,,\n");
  EXPECT_NE(e.find(":3"), std::string::npos) << e;
  e = error_of(std::string(kHeader) + two + "0.01,0,0,0,0,0,9.8,1,2\n");
  EXPECT_NE(e.find("expected 15 cells"), std::string::npos) << e;
}

}  // namespace
}  // namespace hapticd::fusion
