// Internal to engine/scene (the only module that sees yaml-cpp): typed, position-aware reading of
// YAML maps. A MapReader remembers which keys were read; finish() reports every key nobody asked
// for as an error with a "did you mean" suggestion. To add a key to the format, read it in parse.cpp
// with one of these getters and document it in engine/scene/README.md — nothing else is needed.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <istream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/math.h"
#include "engine/scene/limits.h"
#include "engine/scene/scene.h"

namespace hapticd::scene::detail {

// Where errors go while one file is parsed.
struct Context {
  std::string file;
  std::string base_dir;
  ParseOptions options;
  std::vector<Diagnostic> diagnostics;
  size_t suppressed = 0;  // errors past kMaxDiagnostics, counted but not kept

  static constexpr size_t kMaxDiagnostics = 100;
  bool full() const { return diagnostics.size() >= kMaxDiagnostics; }

  SourceLocation at(const YAML::Node& node) const;
  SourceLocation at(const YAML::Mark& mark) const;
  void error(SourceLocation where, std::string key, std::string message);
  void error(const YAML::Node& node, std::string key, std::string message) {
    error(at(node), std::move(key), std::move(message));
  }
  std::string resolve(const std::string& path) const;  // relative to base_dir
};

// A numeric constraint and the unit shown in messages.
struct Num {
  const char* unit = "";
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  // lo itself excluded

  static Num any(const char* unit) { return {unit}; }
  static Num positive(const char* unit) { return {unit, 0.0, std::numeric_limits<double>::infinity(), true}; }
  static Num nonnegative(const char* unit) { return {unit, 0.0}; }
  static Num range(double lo, double hi, const char* unit) { return {unit, lo, hi}; }
  bool ok(double v) const { return (lo_open ? v > lo : v >= lo) && v <= hi; }
  std::string describe() const;  // "a number > 0 (kg)"
};

// Scalar decoders: write `out` and return true, or return false (the caller reports).
bool decode_number(const YAML::Node& n, double& out);
bool decode_integer(const YAML::Node& n, int64_t& out);
bool decode_bool(const YAML::Node& n, bool& out);
std::string show(const YAML::Node& n);  // short rendering of a value for messages
std::string fmt(double v);              // shortest readable rendering of a number

class MapReader {
 public:
  // `node` should be a map; null (absent or empty) reads as an empty map; anything else is reported.
  // `context` names the section in messages, e.g. "entities[table].collider".
  MapReader(Context& ctx, const YAML::Node& node, std::string context, const std::string& key_of_node = "");

  bool valid() const { return valid_; }
  SourceLocation location() const { return where_; }
  Context& ctx() { return ctx_; }

  // The value of `key` (marks it read), or nullopt when absent.
  std::optional<YAML::Node> get(const std::string& key);
  bool has(const std::string& key);
  // Every entry, in file order (marks all as read). For maps whose keys are data (materials, params).
  std::vector<std::pair<YAML::Node, YAML::Node>> entries();

  double number(const std::string& key, double default_value, Num n);
  std::optional<double> opt_number(const std::string& key, Num n);
  double required_number(const std::string& key, Num n);
  int64_t integer(const std::string& key, int64_t default_value, int64_t lo, int64_t hi);
  bool boolean(const std::string& key, bool default_value);
  std::string string(const std::string& key, const std::string& default_value);
  std::optional<std::string> opt_string(const std::string& key);
  std::optional<Vec3> opt_vec3(const std::string& key, Num n);
  Vec3 vec3(const std::string& key, const Vec3& default_value, Num n) {
    return opt_vec3(key, n).value_or(default_value);
  }
  // An enum given by name; `names` are the accepted spellings in enum order.
  template <typename E, size_t N>
  E choice(const std::string& key, const std::array<const char*, N>& names, E default_value) {
    auto v = get(key);
    if (!v) return default_value;
    const int i = choice_index(key, *v, std::vector<std::string>(names.begin(), names.end()));
    return i < 0 ? default_value : static_cast<E>(i);
  }
  // Same, nullopt when absent or invalid (reported).
  template <typename E, size_t N>
  std::optional<E> opt_choice(const std::string& key, const std::array<const char*, N>& names) {
    auto v = get(key);
    if (!v) return std::nullopt;
    const int i = choice_index(key, *v, std::vector<std::string>(names.begin(), names.end()));
    if (i < 0) return std::nullopt;
    return static_cast<E>(i);
  }
  // Reports the absence of a required key at this map's position.
  void missing(const std::string& key, const std::string& expected);
  // Keys that exist in the format but do not apply here (e.g. `radius` on a box): a clearer message.
  void not_applicable(const std::vector<std::string>& keys, const std::string& why);
  // Candidates for suggestions without reading them.
  void also_known(const std::vector<std::string>& keys);
  // Reports unknown keys. Called by the destructor if not called explicitly.
  void finish();
  ~MapReader();
  MapReader(const MapReader&) = delete;
  MapReader& operator=(const MapReader&) = delete;

  const std::string& context() const { return context_; }

 private:
  struct Entry {
    std::string key;
    YAML::Node key_node;
    YAML::Node value;
    bool used = false;
  };
  int choice_index(const std::string& key, const YAML::Node& v,
                   const std::vector<std::string>& names);  // -1 = invalid (reported)

  Context& ctx_;
  std::string context_;
  SourceLocation where_;
  bool valid_ = true;
  bool finished_ = false;
  std::vector<Entry> entries_;
  std::vector<std::string> known_;
  std::vector<std::pair<std::string, std::string>> not_applicable_;
};

// Reads a string in place as a std::istream (yaml-cpp's Load(std::string) would copy it first).
class TextStreamBuf : public std::streambuf {
 public:
  explicit TextStreamBuf(const std::string& text) {
    char* p = const_cast<char*>(text.data());  // read only: the get area is never written
    setg(p, p, p + text.size());
  }
};

// The streaming pass over the YAML events of `text` (no node tree): refuses a file past the limits of
// limits.h (entities, materials, YAML nodes, nesting depth) with one error at the first node over a limit.
// Returns false if refused. YAML syntax errors are thrown as yaml-cpp's ParserException.
bool check_limits(Context& ctx, const std::string& text);

// Number of the sequence `node`, each checked; reports and returns nullopt on error.
std::optional<std::vector<double>> read_numbers(Context& ctx, const YAML::Node& node, const std::string& key, Num n);

}  // namespace hapticd::scene::detail
