// Helpers for scene tests: parse inline YAML, capture the SceneError.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "drivers/driver_catalog.h"
#include "engine/scene/scene.h"

namespace hapticd::scene::test {

// With the drivers' declarations, as hapticd parses scenes.
inline ParseOptions with_drivers(ParseOptions options = {}) {
  options.drivers = &drivers::catalog();
  return options;
}

inline SceneSpec parse(const std::string& yaml, ParseOptions options = with_drivers()) {
  return parse_scene(
      yaml, "inline.yaml",
      std::string(std::getenv("HAPTICD_SOURCE_DIR") ? std::getenv("HAPTICD_SOURCE_DIR") : ".") + "/scenes", options);
}

// The diagnostics of a scene that must fail; fails the test if it parses.
inline std::vector<Diagnostic> errors_of(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const SceneError& e) {
    return e.diagnostics();
  }
  ADD_FAILURE() << "scene parsed without error:\n" << yaml;
  return {};
}

}  // namespace hapticd::scene::test
