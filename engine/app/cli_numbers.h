// The one parser of numbers given on the command line, for every integer and number option of every
// subcommand. CLI11's own conversion is lax (strtoull wraps "-1" to 2^64-1, clamps 2^64 to 2^64-1, reads
// "010" as octal, accepts "nan"); these validators refuse, before CLI11 converts, anything but a plain
// decimal number inside the option's documented range (integers without a leading zero). A refusal is a
// CLI11 ValidationError: "--seed: expected an integer in [0, 9223372036854775807], got '-1'", exit 2.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace hapticd::app {

// "-12", "+3", "42": decimal digits with an optional sign; nullopt for anything else or outside int64.
std::optional<std::int64_t> parse_integer(std::string_view text);

// "0.5", "-1e3", "2": decimal or scientific, finite; nullopt for hex, inf, nan, spaces, trailing text.
std::optional<double> parse_number(std::string_view text);

// Validators for CLI::Option::check: an integer in [lo, hi] / a number in [lo, hi] (unit in the message,
// e.g. "s"). An infinite bound is left out of the message ("a number >= 0").
CLI::Validator integer_in(std::int64_t lo, std::int64_t hi);
CLI::Validator number_in(double lo, double hi, const std::string& unit = "");

// The range of a seed (the loop's random sources take 63 bits): 0 <= N <= 2^63-1.
inline constexpr std::int64_t kMaxSeed = std::numeric_limits<std::int64_t>::max();

}  // namespace hapticd::app
