#include "engine/scene/yaml_reader.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

namespace hapticd::scene::detail {

SourceLocation Context::at(const YAML::Mark& mark) const {
  // yaml-cpp marks are 0-based; -1 when unknown.
  return {file, mark.line >= 0 ? mark.line + 1 : 0, mark.column >= 0 ? mark.column + 1 : 0};
}

SourceLocation Context::at(const YAML::Node& node) const {
  if (!node.IsDefined()) return {file, 0, 0};
  return at(node.Mark());
}

void Context::error(SourceLocation where, std::string key, std::string message) {
  if (full()) {
    ++suppressed;
    return;
  }
  diagnostics.push_back({std::move(where), std::move(key), std::move(message)});
}

std::string Context::resolve(const std::string& path) const {
  const std::filesystem::path p(path);
  if (p.is_absolute() || base_dir.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string Num::describe() const {
  std::string d = "a number";
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    d += (lo_open ? " in (" : " in [") + fmt(lo) + ", " + fmt(hi) + "]";
  } else if (has_lo) {
    d += (lo_open ? " > " : " >= ") + fmt(lo);
  } else if (has_hi) {
    d += " <= " + fmt(hi);
  }
  if (unit[0] != '\0') d += std::string(" (") + unit + ")";
  return d;
}

bool decode_number(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  // Plain decimal/scientific numbers only: no ".inf"/".nan", no hex, no trailing garbage.
  if (s.empty() || s.size() > 64) return false;
  const char* begin = s.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end != begin + s.size() || !std::isfinite(v)) return false;
  for (char c : s)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E'))
      return false;
  out = v;
  return true;
}

bool decode_integer(const YAML::Node& n, int64_t& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  if (s.empty() || s.size() > 20) return false;
  size_t i = (s[0] == '-' || s[0] == '+') ? 1 : 0;
  if (i == s.size()) return false;
  for (size_t j = i; j < s.size(); ++j)
    if (!std::isdigit(static_cast<unsigned char>(s[j]))) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno == ERANGE) return false;
  out = v;
  return true;
}

bool decode_bool(const YAML::Node& n, bool& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  if (s == "true" || s == "True" || s == "TRUE" || s == "on" || s == "yes") {
    out = true;
    return true;
  }
  if (s == "false" || s == "False" || s == "FALSE" || s == "off" || s == "no") {
    out = false;
    return true;
  }
  return false;
}

std::string show(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  std::string s = n.Scalar();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return "'" + s + "'";
}

MapReader::MapReader(Context& ctx, const YAML::Node& node, std::string context, const std::string& key_of_node)
    : ctx_(ctx), context_(std::move(context)), where_(ctx.at(node)) {
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsMap()) {
    ctx_.error(node, key_of_node, "expected a map, got " + show(node) + " (in " + context_ + ")");
    valid_ = false;
    return;
  }
  std::set<std::string> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node k = it->first;
    if (!k.IsScalar()) {
      ctx_.error(k, "", "expected a key name, got " + show(k) + " (in " + context_ + ")");
      continue;
    }
    const std::string& name = k.Scalar();
    if (!seen.insert(name).second) {
      ctx_.error(k, name, "duplicate key (in " + context_ + ")");
      continue;
    }
    entries_.push_back({name, k, it->second, false});
  }
}

MapReader::~MapReader() {
  if (!finished_) finish();
}

std::optional<YAML::Node> MapReader::get(const std::string& key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
  if (ctx_.options.keys_read) ctx_.options.keys_read->emplace_back(context_, key);
  for (Entry& e : entries_) {
    if (e.key == key) {
      e.used = true;
      return e.value;
    }
  }
  return std::nullopt;
}

bool MapReader::has(const std::string& key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
  if (ctx_.options.keys_read) ctx_.options.keys_read->emplace_back(context_, key);
  return std::any_of(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.key == key; });
}

std::vector<std::pair<YAML::Node, YAML::Node>> MapReader::entries() {
  std::vector<std::pair<YAML::Node, YAML::Node>> out;
  for (Entry& e : entries_) {
    e.used = true;
    out.emplace_back(e.key_node, e.value);
  }
  return out;
}

void MapReader::also_known(const std::vector<std::string>& keys) {
  known_.insert(known_.end(), keys.begin(), keys.end());
}

void MapReader::not_applicable(const std::vector<std::string>& keys, const std::string& why) {
  for (const auto& k : keys) not_applicable_.emplace_back(k, why);
}

void MapReader::missing(const std::string& key, const std::string& expected) {
  ctx_.error(where_, key, "missing required key, expected " + expected + " (in " + context_ + ")");
}

void MapReader::finish() {
  finished_ = true;
  for (const Entry& e : entries_) {
    if (e.used) continue;
    if (ctx_.full()) {
      ++ctx_.suppressed;
      continue;
    }
    const auto na =
        std::find_if(not_applicable_.begin(), not_applicable_.end(), [&](const auto& p) { return p.first == e.key; });
    if (na != not_applicable_.end()) {
      ctx_.error(e.key_node, e.key, "not allowed here: " + na->second + " (in " + context_ + ")");
    } else {
      ctx_.error(e.key_node, e.key, "unknown key (in " + context_ + ")" + did_you_mean(e.key, known_));
    }
  }
}

double MapReader::number(const std::string& key, double default_value, Num n) {
  return opt_number(key, n).value_or(default_value);
}

std::optional<double> MapReader::opt_number(const std::string& key, Num n) {
  auto v = get(key);
  if (!v) return std::nullopt;
  double x = 0.0;
  if (!decode_number(*v, x) || !n.ok(x)) {
    ctx_.error(*v, key, "expected " + n.describe() + ", got " + show(*v) + " (in " + context_ + ")");
    return std::nullopt;
  }
  return x;
}

double MapReader::required_number(const std::string& key, Num n) {
  if (!has(key)) {
    missing(key, n.describe());
    return 0.0;
  }
  return opt_number(key, n).value_or(0.0);
}

int64_t MapReader::integer(const std::string& key, int64_t default_value, int64_t lo, int64_t hi) {
  auto v = get(key);
  if (!v) return default_value;
  int64_t x = 0;
  if (!decode_integer(*v, x) || x < lo || x > hi) {
    ctx_.error(*v, key,
               "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + show(*v) +
                   " (in " + context_ + ")");
    return default_value;
  }
  return x;
}

bool MapReader::boolean(const std::string& key, bool default_value) {
  auto v = get(key);
  if (!v) return default_value;
  bool b = false;
  if (!decode_bool(*v, b)) {
    ctx_.error(*v, key, "expected true or false, got " + show(*v) + " (in " + context_ + ")");
    return default_value;
  }
  return b;
}

std::optional<std::string> MapReader::opt_string(const std::string& key) {
  auto v = get(key);
  if (!v) return std::nullopt;
  if (!v->IsScalar()) {
    ctx_.error(*v, key, "expected a string, got " + show(*v) + " (in " + context_ + ")");
    return std::nullopt;
  }
  return v->Scalar();
}

std::string MapReader::string(const std::string& key, const std::string& default_value) {
  return opt_string(key).value_or(default_value);
}

std::optional<std::vector<double>> read_numbers(Context& ctx, const YAML::Node& node, const std::string& key, Num n) {
  if (!node.IsSequence()) {
    ctx.error(node, key,
              "expected a list of numbers" + std::string(n.unit[0] ? std::string(" (") + n.unit + ")" : "") + ", got " +
                  show(node));
    return std::nullopt;
  }
  std::vector<double> out;
  bool ok = true;
  for (const YAML::Node& item : node) {
    if (ctx.full()) return std::nullopt;
    double x = 0.0;
    if (!decode_number(item, x) || !n.ok(x)) {
      ctx.error(item, key, "expected " + n.describe() + ", got " + show(item));
      ok = false;
      continue;
    }
    out.push_back(x);
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<Vec3> MapReader::opt_vec3(const std::string& key, Num n) {
  auto v = get(key);
  if (!v) return std::nullopt;
  if (!v->IsSequence() || v->size() != 3) {
    ctx_.error(*v, key,
               "expected a list of 3 numbers [x, y, z]" +
                   std::string(n.unit[0] ? std::string(" (") + n.unit + ")" : "") + ", got " + show(*v) +
                   (v->IsSequence() ? " of " + std::to_string(v->size()) : "") + " (in " + context_ + ")");
    return std::nullopt;
  }
  auto xs = read_numbers(ctx_, *v, key, n);
  if (!xs) return std::nullopt;
  return Vec3((*xs)[0], (*xs)[1], (*xs)[2]);
}

int MapReader::choice_index(const std::string& key, const YAML::Node& v, const std::vector<std::string>& names) {
  if (v.IsScalar()) {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == v.Scalar()) return static_cast<int>(i);
  }
  std::string list;
  for (size_t i = 0; i < names.size(); ++i) list += (i ? ", '" : "'") + names[i] + "'";
  ctx_.error(v, key,
             "expected one of " + list + ", got " + show(v) + " (in " + context_ + ")" +
                 (v.IsScalar() ? did_you_mean(v.Scalar(), names) : ""));
  return -1;
}

}  // namespace hapticd::scene::detail

namespace hapticd::scene::detail {
namespace {

// Thrown by LimitCounter to stop the event parser at the first node over a limit.
struct OverLimit {
  YAML::Mark mark;
  std::string key;
  std::string message;
};

// Counts YAML events as yaml-cpp's parser emits them, keeping only a stack of open lists and maps.
class LimitCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark, nullptr); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark, nullptr); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string& value) override {
    node(mark, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(mark, false);
  }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(mark, true);
  }
  void OnSequenceEnd() override { stack_.pop_back(); }
  void OnMapEnd() override { stack_.pop_back(); }

 private:
  enum class Role { kOther, kRoot, kEntities, kMaterials };
  struct Open {
    bool is_map = false;
    bool expect_key = true;  // maps: the next node is a key
    Role role = Role::kOther;
    std::string key;  // maps: the last key read (the root's only: the others need none)
  };

  static std::string limit_text(std::size_t limit, const char* what) {
    return "over the limit of " + std::to_string(limit) + " " + what + " per scene (engine/scene/README.md, Limits)";
  }

  // Every node (scalar, null, alias, list, map): counts it and returns the role its container gives it.
  Role node(const YAML::Mark& mark, const std::string* scalar) {
    if (++nodes_ > kMaxSceneYamlNodes) throw OverLimit{mark, "", limit_text(kMaxSceneYamlNodes, "YAML nodes")};
    if (stack_.empty()) return Role::kRoot;
    Open& parent = stack_.back();
    if (!parent.is_map) {
      if (parent.role == Role::kEntities && ++entities_ > kMaxSceneEntities)
        throw OverLimit{mark, "entities",
                        "entity " + std::to_string(entities_) + " is " + limit_text(kMaxSceneEntities, "entities")};
      return Role::kOther;
    }
    if (parent.expect_key) {
      parent.expect_key = false;
      if (parent.role == Role::kRoot) parent.key = scalar ? *scalar : std::string();
      return Role::kOther;
    }
    parent.expect_key = true;
    if (parent.role == Role::kMaterials && ++materials_ > kMaxSceneMaterials)
      throw OverLimit{mark, "materials",
                      "material " + std::to_string(materials_) + " is " + limit_text(kMaxSceneMaterials, "materials")};
    if (parent.role != Role::kRoot) return Role::kOther;
    if (parent.key == "entities") return Role::kEntities;
    if (parent.key == "materials") return Role::kMaterials;
    return Role::kOther;
  }

  void open(const YAML::Mark& mark, bool is_map) {
    Role role = node(mark, nullptr);
    if (stack_.size() >= kMaxSceneDepth)
      throw OverLimit{mark, "", "lists and maps nested " + limit_text(kMaxSceneDepth, "levels deep")};
    // the role fits only the container it names: entities is a list, materials and the root are maps
    if ((role == Role::kEntities && is_map) || ((role == Role::kMaterials || role == Role::kRoot) && !is_map))
      role = Role::kOther;
    stack_.push_back({is_map, true, role, {}});
  }

  std::vector<Open> stack_;
  std::size_t nodes_ = 0, entities_ = 0, materials_ = 0;
};

}  // namespace

bool check_limits(Context& ctx, const std::string& text) {
  TextStreamBuf buf(text);
  std::istream in(&buf);
  YAML::Parser parser(in);
  LimitCounter counter;
  try {
    parser.HandleNextDocument(counter);  // YAML::Load reads the first document only, so does this
  } catch (const OverLimit& e) {
    ctx.error(ctx.at(e.mark), e.key, e.message);
    return false;
  }
  return true;
}

}  // namespace hapticd::scene::detail
