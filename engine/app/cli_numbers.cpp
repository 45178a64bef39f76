#include "engine/app/cli_numbers.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace hapticd::app {

std::optional<std::int64_t> parse_integer(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);  // from_chars takes '-' only
  if (text.empty() || text.front() == '+' || (text.front() == '-' && text.size() == 1)) return std::nullopt;
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v, 10);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;  // out of range, or trailing text
  return v;
}

std::optional<double> parse_number(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.size() > 64) return std::nullopt;
  for (const char c : text)  // no hex, inf, nan: digits, sign, point and exponent only
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E')) return std::nullopt;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v, std::chars_format::general);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

namespace {

std::string show_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  double back = 0.0;
  for (int digits = 1; digits <= 17; ++digits) {  // the shortest text that reads back as v
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::sscanf(buf, "%lf", &back) == 1 && back == v) break;
  }
  return buf;
}

std::string describe(double lo, double hi, const std::string& unit) {
  std::string d = "a number";
  if (std::isfinite(lo) && std::isfinite(hi)) {
    d += " in [" + show_number(lo) + ", " + show_number(hi) + "]";
  } else if (std::isfinite(lo)) {
    d += " >= " + show_number(lo);
  } else if (std::isfinite(hi)) {
    d += " <= " + show_number(hi);
  }
  return unit.empty() ? d : d + " (" + unit + ")";
}

}  // namespace

CLI::Validator integer_in(std::int64_t lo, std::int64_t hi) {
  const std::string range = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const auto v = parse_integer(text);
        // a leading zero is refused: CLI11's conversion would read "010" as octal 8
        const std::size_t digits = text.find_first_not_of("+-");
        const bool leading_zero = digits != std::string::npos && text[digits] == '0' && text.size() > digits + 1;
        if (!v || leading_zero || *v < lo || *v > hi) return "expected " + range + ", got '" + text + "'";
        return {};
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

CLI::Validator number_in(double lo, double hi, const std::string& unit) {
  const std::string range = describe(lo, hi, unit);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const auto v = parse_number(text);
        if (!v || *v < lo || *v > hi) return "expected " + range + ", got '" + text + "'";
        return {};
      },
      "NUMBER");
}

}  // namespace hapticd::app
