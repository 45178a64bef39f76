// Drivers declare here which options a scene may give them (glove: `glove.options`, devices:
// `devices[].options`). The parser checks every option's name, type and range against the declaration,
// so a driver can read its OptionMap without re-validating. To add an option to your driver, add one
// OptionDecl line to its table in driver_options.cpp (and a row to engine/scene/README.md).
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace hapticd::scene {

enum class OptionType { kBool, kInteger, kNumber, kString, kNumbers };

struct OptionDecl {
  std::string key;
  OptionType type = OptionType::kNumber;
  std::string doc;  // meaning, unit, default
  double lo = -std::numeric_limits<double>::infinity();  // kInteger/kNumber/kNumbers: each value in [lo, hi]
  double hi = std::numeric_limits<double>::infinity();
  size_t count = 0;                  // kNumbers: required length (0 = any)
  std::vector<std::string> choices;  // kString: accepted values (empty = any)
};

struct DriverDecl {
  std::string kind;             // "sim", "serial", "replay", "none"
  std::string argument;         // what follows "kind:" ("" = no argument allowed), e.g. "DEVICE[@BAUD]"
  bool argument_required = false;
  std::string doc;
  std::vector<OptionDecl> options;
};

const std::vector<DriverDecl>& glove_drivers();
const std::vector<DriverDecl>& device_drivers();
const DriverDecl* find_driver(const std::vector<DriverDecl>& drivers, const std::string& kind);

}  // namespace hapticd::scene
