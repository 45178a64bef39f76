// Log lines go through spdlog's default logger (spdlog::debug(...), spdlog::warn(...)), on stderr, from
// setup, offline and driver threads only: never from the real-time thread (spdlog formats and may
// allocate). A target that logs links spdlog::spdlog. `hapticd --log-level` sets the level.
#pragma once

#include <array>
#include <string_view>

namespace hapticd {

// The levels of `hapticd --log-level`, most verbose first.
inline constexpr std::array<std::string_view, 6> kLogLevels = {"trace", "debug", "info", "warn", "error", "off"};
inline constexpr std::string_view kDefaultLogLevel = "info";

// Points the default logger at stderr ("hapticd [LEVEL] message") at this level; InputError for a name
// not in kLogLevels.
void init_logging(std::string_view level);

}  // namespace hapticd
