#include "engine/device/calibration.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

#include "engine/core/error.h"
#include "engine/core/input_file.h"

namespace hapticd::device {
namespace {

using json = nlohmann::json;

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& what) {
  throw InputError(SourceLocation{file, 0, 0}, key + ": " + what);
}

void check_keys(const json& obj, std::initializer_list<const char*> allowed, const std::string& file,
                const std::string& where) {
  for (const auto& [k, v] : obj.items()) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || k == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      fail(file, where.empty() ? k : where + "." + k, "unknown key (expected one of: " + list + ")");
    }
  }
}

double number(const json& obj, const char* key, double fallback, const std::string& file, const std::string& where) {
  const auto it = obj.find(key);
  if (it == obj.end()) return fallback;
  if (!it->is_number()) fail(file, where + "." + key, "expected a number, got " + it->dump());
  return it->get<double>();
}

SourceLocation location_of(const std::string& text, size_t byte, const std::string& file) {
  SourceLocation at{file, 1, 1};
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++at.line;
      at.column = 1;
    } else {
      ++at.column;
    }
  }
  return at;
}

}  // namespace

void load_calibration_json(const std::string& text, const std::string& file, DeviceParams& p) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(location_of(text, e.byte > 0 ? e.byte - 1 : 0, file),
                     std::string("JSON syntax error: ") + e.what());
  }
  if (!doc.is_object()) fail(file, "(top level)", "expected an object");
  check_keys(doc, {"format", "device", "servos", "servo_range_deg", "skin"}, file, "");
  if (const auto f = doc.find("format"); f != doc.end() && *f != "hapticd-device-calibration/1")
    fail(file, "format", "expected \"hapticd-device-calibration/1\", got " + f->dump());
  if (const auto s = doc.find("servos"); s != doc.end()) {
    if (!s->is_array() || s->size() != 3) fail(file, "servos", "expected a list of 3 servos");
    for (size_t i = 0; i < 3; ++i) {
      const json& o = (*s)[i];
      const std::string w = "servos[" + std::to_string(i) + "]";
      if (!o.is_object()) fail(file, w, "expected an object");
      check_keys(o, {"neutral_us", "us_per_deg", "min_us", "max_us", "direction"}, file, w);
      ServoCalibration& c = p.calibration[i];
      c.neutral_us = number(o, "neutral_us", c.neutral_us, file, w);
      c.us_per_deg = number(o, "us_per_deg", c.us_per_deg, file, w);
      c.min_us = number(o, "min_us", c.min_us, file, w);
      c.max_us = number(o, "max_us", c.max_us, file, w);
      const double dir = number(o, "direction", c.direction, file, w);
      if (dir != 1.0 && dir != -1.0) fail(file, w + ".direction", "must be 1 or -1");
      c.direction = static_cast<int>(dir);
    }
  }
  p.servo.range_deg = number(doc, "servo_range_deg", p.servo.range_deg, file, "");
  if (const auto s = doc.find("skin"); s != doc.end()) {
    if (!s->is_object()) fail(file, "skin", "expected an object");
    check_keys(*s, {"law", "b_N_m", "m_1_m", "k_N_m", "delta_m", "force_N"}, file, "skin");
    const std::string law = s->value("law", std::string("serina"));
    SkinParams& k = p.skin;
    if (law == "serina") {
      k.law = SkinLaw::kSerina;
      k.serina_b_N_m = number(*s, "b_N_m", k.serina_b_N_m, file, "skin");
      k.serina_m_1_m = number(*s, "m_1_m", k.serina_m_1_m, file, "skin");
    } else if (law == "linear") {
      k.law = SkinLaw::kLinear;
      k.linear_k_N_m = number(*s, "k_N_m", k.linear_k_N_m, file, "skin");
    } else if (law == "table") {
      k.law = SkinLaw::kTable;
      const auto d = s->find("delta_m");
      const auto f = s->find("force_N");
      if (d == s->end() || f == s->end() || !d->is_array() || !f->is_array() || d->size() != f->size())
        fail(file, "skin", "a table needs delta_m and force_N lists of the same length");
      if (d->size() < 2 || d->size() > static_cast<size_t>(kMaxSkinTablePoints))
        fail(file, "skin.delta_m", "needs 2.." + std::to_string(kMaxSkinTablePoints) + " points");
      for (size_t i = 0; i < d->size(); ++i) {
        if (!(*d)[i].is_number() || !(*f)[i].is_number()) fail(file, "skin", "table entries must be numbers");
        k.table_delta_m[i] = (*d)[i].get<double>();
        k.table_force_N[i] = (*f)[i].get<double>();
      }
      k.table_points = static_cast<int>(d->size());
    } else {
      fail(file, "skin.law", "expected serina, linear or table, got \"" + law + "\"");
    }
  }
  try {
    validate(p, file);
  } catch (const InputError& e) {
    throw InputError(SourceLocation{file, 0, 0}, std::string("after applying the calibration: ") + e.what());
  }
}

void load_calibration_file(const std::string& path, DeviceParams& p) {
  load_calibration_json(read_input_file(path, "device calibration file", kMaxSmallFileBytes), path, p);
}

}  // namespace hapticd::device
