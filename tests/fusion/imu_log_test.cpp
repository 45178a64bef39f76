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
  // one file per test: ctest runs the tests of this file in parallel processes
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  try {
    read_imu_log(write_tmp(name + ".csv", content));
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

TEST(ImuLog, ADuplicateColumnIsRefusedNamingIt) {
  const std::string e =
      error_of("t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,gyr_x\n0,0,0,0,0,0,9.8,1\n0.01,0,0,0,0,0,9.8,1\n");
  EXPECT_NE(e.find(".csv:1:8"), std::string::npos) << e;
  EXPECT_NE(e.find("duplicate column 'gyr_x' (also column 2)"), std::string::npos) << e;
}

TEST(ImuLog, MovementIsZeroOrOne) {
  const std::string two = "0,0,0,0,0,0,9.8,1,2,3,,,,,0\n";
  const std::string e = error_of(std::string(kHeader) + two + "0.01,0,0,0,0,0,9.8,1,2,3,,,,,7\n");
  EXPECT_NE(e.find(".csv:3:15"), std::string::npos) << e;
  EXPECT_NE(e.find("column movement: expected 0 or 1, got '7'"), std::string::npos) << e;
  EXPECT_NE(error_of(std::string(kHeader) + two + "0.01,0,0,0,0,0,9.8,1,2,3,,,,,0.5\n").find("expected 0 or 1"),
            std::string::npos);
  const ImuLog log = read_imu_log(write_tmp("mv.csv", std::string(kHeader) + two + "0.01,0,0,0,0,0,9.8,1,2,3,,,,,1\n"));
  EXPECT_FALSE(log.movement[0]);
  EXPECT_TRUE(log.movement[1]);
}

TEST(ImuLog, AUtf8ByteOrderMarkIsSkipped) {
  const ImuLog log = read_imu_log(
      write_tmp("bom.csv", "\xEF\xBB\xBFt,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z\n0,0,0,0,0,0,9.8\n0.01,0,0,0,0,0,9.8\n"));
  EXPECT_EQ(log.size(), 2u);
  EXPECT_DOUBLE_EQ(log.t_s[1], 0.01);
}

TEST(ImuLog, NotARegularFileOrALineWithoutEnd) {
  std::string e;
  try {
    read_imu_log("/dev/zero");
  } catch (const InputError& x) {
    e = x.what();
  }
  EXPECT_NE(e.find("/dev/zero: input log is a character device, not a regular file"), std::string::npos) << e;
  // a regular file of one endless line: refused at the line limit, not read into memory whole
  e = error_of(std::string(200 * 1024, 'x'));
  EXPECT_NE(e.find(".csv:1: line longer than 64.0 KiB"), std::string::npos) << e;
}

}  // namespace
}  // namespace hapticd::fusion
