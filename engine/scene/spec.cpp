#include "engine/scene/spec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/scene/scene.h"

namespace hapticd::scene {

double ParamMap::get(const std::string& key, double default_value) const {
  const auto it = entries.find(key);
  return it == entries.end() ? default_value : it->second.value;
}

void ParamMap::check_keys(const std::vector<std::string>& allowed, const std::string& section) const {
  for (const auto& [key, p] : entries) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw InputError(p.where, "key '" + key + "': unknown key (in " + section + ")" + did_you_mean(key, allowed));
  }
}

namespace {
const Option* find_option(const OptionMap& m, const std::string& key) {
  const auto it = m.entries.find(key);
  return it == m.entries.end() ? nullptr : &it->second;
}
[[noreturn]] void wrong_type(const Option& o, const std::string& key, const char* expected) {
  throw InputError(o.where, "key '" + key + "': expected " + expected);
}
}  // namespace

double OptionMap::number(const std::string& key, double default_value) const {
  const Option* o = find_option(*this, key);
  if (!o) return default_value;
  if (const auto* d = std::get_if<double>(&o->value)) return *d;
  if (const auto* i = std::get_if<int64_t>(&o->value)) return static_cast<double>(*i);
  wrong_type(*o, key, "a number");
}

int64_t OptionMap::integer(const std::string& key, int64_t default_value) const {
  const Option* o = find_option(*this, key);
  if (!o) return default_value;
  if (const auto* i = std::get_if<int64_t>(&o->value)) return *i;
  wrong_type(*o, key, "an integer");
}

bool OptionMap::boolean(const std::string& key, bool default_value) const {
  const Option* o = find_option(*this, key);
  if (!o) return default_value;
  if (const auto* b = std::get_if<bool>(&o->value)) return *b;
  wrong_type(*o, key, "true or false");
}

std::string OptionMap::string(const std::string& key, const std::string& default_value) const {
  const Option* o = find_option(*this, key);
  if (!o) return default_value;
  if (const auto* s = std::get_if<std::string>(&o->value)) return *s;
  wrong_type(*o, key, "a string");
}

std::vector<double> OptionMap::numbers(const std::string& key, const std::vector<double>& default_value) const {
  const Option* o = find_option(*this, key);
  if (!o) return default_value;
  if (const auto* v = std::get_if<std::vector<double>>(&o->value)) return *v;
  wrong_type(*o, key, "a list of numbers");
}

namespace {
std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

std::map<std::string, std::string> OptionMap::as_strings() const {
  std::map<std::string, std::string> out;
  for (const auto& [key, o] : entries) {
    std::string text;
    if (const auto* b = std::get_if<bool>(&o.value))
      text = *b ? "true" : "false";
    else if (const auto* i = std::get_if<int64_t>(&o.value))
      text = std::to_string(*i);
    else if (const auto* d = std::get_if<double>(&o.value))
      text = number_text(*d);
    else if (const auto* s = std::get_if<std::string>(&o.value))
      text = *s;
    else if (const auto* v = std::get_if<std::vector<double>>(&o.value)) {
      for (size_t k = 0; k < v->size(); ++k) {
        if (k) text += ',';
        text += number_text((*v)[k]);
      }
    }
    out[key] = text;
  }
  return out;
}

Vec3 script_position(const FingerScript& s, double t_s) {
  switch (s.motion) {
    case ScriptMotion::kWaypoints: {
      const auto& w = s.waypoints;
      if (w.empty()) return Vec3::Zero();
      if (t_s <= w.front().t_s) return w.front().p_W_m;
      if (t_s >= w.back().t_s) return w.back().p_W_m;
      // First waypoint after t (waypoints are strictly increasing in time).
      const auto it = std::upper_bound(w.begin(), w.end(), t_s, [](double t, const Waypoint& p) { return t < p.t_s; });
      const Waypoint& b = *it;
      const Waypoint& a = *(it - 1);
      const double u = (t_s - a.t_s) / (b.t_s - a.t_s);
      return a.p_W_m + u * (b.p_W_m - a.p_W_m);
    }
    case ScriptMotion::kPress:
    case ScriptMotion::kSlide: {
      // Raised cosine 0 → 1 → 0 over one period: smooth, starts and ends at rest.
      const double phase = std::fmod(std::max(t_s, 0.0), s.period_s) / s.period_s;
      const double u = 0.5 * (1.0 - std::cos(2.0 * kPi * phase));
      const Vec3 dir = s.motion == ScriptMotion::kPress ? Vec3(0.0, 0.0, -1.0) : Vec3(1.0, 0.0, 0.0);
      return s.start_W_m + u * s.depth_m * dir;
    }
  }
  return s.start_W_m;
}

const Entity* SceneSpec::find_entity(const std::string& entity_name) const {
  for (const auto& e : entities)
    if (e.name == entity_name) return &e;
  return nullptr;
}

}  // namespace hapticd::scene

namespace hapticd::scene {

SceneSpec one_hand(const SceneSpec& spec, int index) {
  if (index < 0 || index >= spec.hand_count())
    throw InputError(spec.file + ": no hand " + std::to_string(index) + " (the scene has " +
                     std::to_string(spec.hand_count()) + ")");
  SceneSpec s = spec;
  s.more_hands.clear();
  if (index == 0) return s;
  const HandEntrySpec& h = spec.more_hands[static_cast<size_t>(index - 1)];
  s.hand = h.hand;
  s.glove = h.glove;
  s.filter = h.filter;
  s.devices = h.devices;
  s.script.reset();
  return s;
}

}  // namespace hapticd::scene
