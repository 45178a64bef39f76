// The input-file guard: a user's path is read only when it is a regular file within its cap.
#include "engine/core/input_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "engine/core/error.h"
#include "tests/support/files.h"

namespace hapticd {
namespace {

std::string refusal(const std::string& path, std::uint64_t cap = kMaxSceneFileBytes) {
  try {
    (void)read_input_file(path, "scene file", cap);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(InputFile, ReadsARegularFileWhole) {
  const auto dir = test::fresh_temp_dir("input_file");
  const std::string path = (dir / "a.yaml").string();
  std::string body(200000, 'x');
  body += "end";
  std::ofstream(path, std::ios::binary) << body;
  EXPECT_EQ(read_input_file(path, "scene file", kMaxSceneFileBytes), body);
  EXPECT_EQ(check_input_file(path, "scene file", kMaxSceneFileBytes), body.size());
}

TEST(InputFile, RefusesDevicesDirectoriesAndFifosWithoutReading) {
  const auto dir = test::fresh_temp_dir("input_file");
  EXPECT_NE(refusal("/dev/zero").find("character device"), std::string::npos) << refusal("/dev/zero");
  EXPECT_NE(refusal(dir.string()).find("directory"), std::string::npos);
  const std::string link = (dir / "zero.obj").string();
  std::filesystem::create_symlink("/dev/urandom", link);
  EXPECT_NE(refusal(link).find("character device"), std::string::npos);
  const std::string fifo = (dir / "pipe").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Would block forever in open() if the guard opened it first.
  EXPECT_NE(refusal(fifo).find("FIFO"), std::string::npos);
  EXPECT_THROW(check_input_file(fifo, "mesh", kMaxMeshFileBytes), InputError);
}

TEST(InputFile, RefusesAFileOverItsCapAndNamesBoth) {
  const auto dir = test::fresh_temp_dir("input_file");
  const std::string path = (dir / "big.yaml").string();
  std::ofstream(path, std::ios::binary) << std::string(5000, 'y');
  const std::string why = refusal(path, 4096);
  EXPECT_NE(why.find(path), std::string::npos) << why;
  EXPECT_NE(why.find("4.9 KiB"), std::string::npos) << why;
  EXPECT_NE(why.find("4.0 KiB"), std::string::npos) << why;
}

TEST(InputFile, AMissingFileNamesTheReason) {
  const std::string why = refusal("/nonexistent/scene.yaml");
  EXPECT_NE(why.find("/nonexistent/scene.yaml"), std::string::npos);
  EXPECT_NE(why.find("No such file"), std::string::npos) << why;
}

TEST(InputFile, AProcFileIsReadOnlyUpToTheCap) {
  // /proc files are regular with st_size 0: the read is bounded by the cap, not by the size.
  if (access("/proc/self/maps", R_OK) != 0) GTEST_SKIP() << "no /proc";
  EXPECT_NO_THROW((void)read_input_file("/proc/self/maps", "file", kMaxSmallFileBytes));
  EXPECT_THROW((void)read_input_file("/proc/self/maps", "file", 16), InputError);
}

}  // namespace
}  // namespace hapticd
