// init_logging: the default logger on stderr, the levels of --log-level.
#include "engine/core/log.h"

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <string>

#include "engine/core/error.h"

namespace hapticd {
namespace {

TEST(Logging, LevelsFilterAndLinesGoToStderr) {
  init_logging("warn");
  EXPECT_EQ(spdlog::get_level(), spdlog::level::warn);
  ::testing::internal::CaptureStderr();
  spdlog::debug("hidden {}", 1);
  spdlog::warn("shown {}", 2);
  std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err.find("hidden"), std::string::npos) << err;
  EXPECT_NE(err.find("hapticd ["), std::string::npos) << err;
  EXPECT_NE(err.find("shown 2"), std::string::npos) << err;

  init_logging("debug");
  ::testing::internal::CaptureStderr();
  spdlog::debug("now shown");
  err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("now shown"), std::string::npos) << err;

  init_logging("off");
  ::testing::internal::CaptureStderr();
  spdlog::error("silenced");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  init_logging(kDefaultLogLevel);
  EXPECT_EQ(spdlog::get_level(), spdlog::level::info);
}

TEST(Logging, EveryDocumentedLevelIsAcceptedAndOthersAreBadInput) {
  for (const auto level : kLogLevels) EXPECT_NO_THROW(init_logging(level)) << level;
  EXPECT_THROW(init_logging("verbose"), InputError);
  EXPECT_THROW(init_logging("critical"), InputError);  // spdlog has it; the command line does not
  init_logging(kDefaultLogLevel);
}

}  // namespace
}  // namespace hapticd
