// Loading scene files: YAML text → validated SceneSpec. Errors are collected (not only the first) and
// thrown together as one SceneError; each names file:line:column, the key and what was expected.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/core/error.h"
#include "engine/scene/driver_options.h"
#include "engine/scene/spec.h"

namespace hapticd::scene {

// One problem in a scene file.
struct Diagnostic {
  SourceLocation where;  // 1-based line/column
  std::string key;       // the offending key (leaf name), empty when none applies (e.g. YAML syntax)
  std::string message;   // "expected a number > 0 (kg), got '-2'"

  // "file:line:col: error: key 'mass': expected a number > 0 (kg), got '-2'"
  std::string str() const;
};

// All the problems found in one file. what() is every diagnostic's str(), one per line;
// where() is the first one's location. Exit code 2 like every InputError.
class SceneError : public InputError {
 public:
  explicit SceneError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

struct ParseOptions {
  bool load_files = true;  // load meshes and check referenced files exist (off for fuzzing)
  // The drivers a scene may name and their options (drivers::catalog(), passed by engine/app). Without
  // one, driver kinds and options are taken as written, typed by their look (true/false, integer,
  // number, list of numbers, else string): for tests and tools that do not build drivers.
  const DriverCatalog* drivers = nullptr;
  // Schema introspection (tests/scene/readme_schema_test.cpp): if set, every key the parser asks for,
  // as (section, key), the section as in messages (e.g. "entities[ball].transform").
  std::vector<std::pair<std::string, std::string>>* keys_read = nullptr;
};

// Reads and validates a scene file. Relative paths inside it (meshes, replay logs, calibration) are
// resolved against the file's directory. Throws SceneError.
SceneSpec load_scene(const std::string& path, const ParseOptions& options = {});

// Same, from text: `file_name` is used in messages, `base_dir` to resolve relative paths.
SceneSpec parse_scene(const std::string& yaml_text, const std::string& file_name, const std::string& base_dir,
                      const ParseOptions& options = {});

// " (did you mean 'stiffness'?)" when a candidate is close to `key` by edit distance, else "".
std::string did_you_mean(const std::string& key, const std::vector<std::string>& candidates);

// Human summary of a scene, as printed by `hapticd check`.
std::string summarize(const SceneSpec& spec);

}  // namespace hapticd::scene
