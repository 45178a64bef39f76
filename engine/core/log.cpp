#include "engine/core/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <string>

#include "engine/core/error.h"

namespace hapticd {

void init_logging(std::string_view level) {
  if (std::find(kLogLevels.begin(), kLogLevels.end(), level) == kLogLevels.end()) {
    throw InputError("log level '" + std::string(level) + "': expected trace, debug, info, warn, error or off");
  }
  // stderr, so that a subcommand's output on stdout (JSON, tables) stays clean
  static const auto logger = [] {
    auto l = spdlog::stderr_color_mt("hapticd");
    l->set_pattern("hapticd [%l] %v");
    return l;
  }();
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(std::string(level)));
}

}  // namespace hapticd
