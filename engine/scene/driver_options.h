// What a driver declares about itself for the scene file: its kind, its argument, and the options a
// scene may give it (glove: `glove.options`, devices: `devices[].options`), each with its type, unit,
// range and default. The declarations live with the drivers (e.g. drivers/glove/sim/sim_glove.cpp);
// engine/ never includes drivers/, so the composition root hands them to the parser as a DriverCatalog
// (ParseOptions::drivers; drivers/driver_catalog.h collects them). The parser checks every option's
// name, type and range against the declaration, so a driver can read its OptionMap without re-validating.
//
// Header-only (no library): drivers include it without linking engine/scene.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace hapticd::scene {

enum class OptionType { kBool, kInteger, kNumber, kString, kNumbers };

struct OptionDecl {
  std::string key;
  OptionType type = OptionType::kNumber;
  std::string unit;           // of the value as written in the file ("" = none), e.g. "deg", "µT"
  std::string default_value;  // as the README writes it ("" = none: the option is off unless given)
  std::string doc;            // meaning
  double lo = -std::numeric_limits<double>::infinity();  // kInteger/kNumber/kNumbers: each value in [lo, hi]
  double hi = std::numeric_limits<double>::infinity();
  std::size_t count = 0;             // kNumbers: required length (0 = any)
  std::vector<std::string> choices;  // kString: accepted values (empty = any)
};

struct DriverDecl {
  std::string kind;      // "sim", "serial", "replay", "none"
  std::string argument;  // what follows "kind:" ("" = no argument allowed), e.g. "DEVICE[@BAUD]"
  bool argument_required = false;
  std::string doc;
  std::vector<OptionDecl> options;
};

// Every driver a scene may name, in the order messages list them.
struct DriverCatalog {
  std::vector<DriverDecl> gloves;
  std::vector<DriverDecl> devices;
};

inline const DriverDecl* find_driver(const std::vector<DriverDecl>& drivers, const std::string& kind) {
  for (const auto& d : drivers)
    if (d.kind == kind) return &d;
  return nullptr;
}

inline const OptionDecl* find_option(const DriverDecl& driver, const std::string& key) {
  for (const auto& o : driver.options)
    if (o.key == key) return &o;
  return nullptr;
}

// Declaration helpers, one line per option in a driver's table.
namespace option {
inline OptionDecl number(std::string key, std::string unit, double lo, double hi, std::string doc) {
  OptionDecl d;
  d.key = std::move(key);
  d.type = OptionType::kNumber;
  d.unit = std::move(unit);
  d.doc = std::move(doc);
  d.lo = lo;
  d.hi = hi;
  return d;
}
inline OptionDecl integer(std::string key, double lo, double hi, std::string doc) {
  OptionDecl d = number(std::move(key), "", lo, hi, std::move(doc));
  d.type = OptionType::kInteger;
  return d;
}
inline OptionDecl boolean(std::string key, std::string doc) {
  OptionDecl d;
  d.key = std::move(key);
  d.type = OptionType::kBool;
  d.doc = std::move(doc);
  return d;
}
inline OptionDecl string(std::string key, std::string doc, std::vector<std::string> choices = {}) {
  OptionDecl d;
  d.key = std::move(key);
  d.type = OptionType::kString;
  d.doc = std::move(doc);
  d.choices = std::move(choices);
  return d;
}
inline OptionDecl numbers(std::string key, std::string unit, std::size_t count, std::string doc) {
  OptionDecl d;
  d.key = std::move(key);
  d.type = OptionType::kNumbers;
  d.unit = std::move(unit);
  d.doc = std::move(doc);
  d.count = count;
  return d;
}
}  // namespace option

}  // namespace hapticd::scene
