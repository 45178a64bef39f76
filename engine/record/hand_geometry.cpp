#include "engine/record/hand_geometry.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "engine/core/error.h"

namespace hapticd::record {

using nlohmann::ordered_json;

namespace {

ordered_json vec(const Vec3& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }

const nlohmann::json& field(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw InputError(where + ": hand.geometry has no \"" + key + "\"");
  return j.at(key);
}

double number(const nlohmann::json& j, const char* key, const std::string& where) {
  const nlohmann::json& v = field(j, key, where);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    throw InputError(where + ": hand.geometry \"" + key + "\" is not a finite number");
  return v.get<double>();
}

template <size_t N>
std::array<double, N> numbers(const nlohmann::json& j, const char* key, const std::string& where) {
  const nlohmann::json& v = field(j, key, where);
  if (!v.is_array() || v.size() != N)
    throw InputError(where + ": hand.geometry \"" + key + "\" is not " + std::to_string(N) + " numbers");
  std::array<double, N> out{};
  for (size_t i = 0; i < N; ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
      throw InputError(where + ": hand.geometry \"" + key + "\" is not " + std::to_string(N) + " finite numbers");
    out[i] = v[i].get<double>();
  }
  return out;
}

Vec3 vec3(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto a = numbers<3>(j, key, where);
  return {a[0], a[1], a[2]};
}

}  // namespace

ordered_json hand_geometry_json(const hand::HandModel& m) {
  ordered_json digits = ordered_json::array();
  for (int f = 0; f < kNumFingers; ++f) {
    const hand::DigitGeometry& d = m.digits[static_cast<size_t>(f)];
    digits.push_back({{"finger", std::string(kFingerNames[static_cast<size_t>(f)])},
                      {"cmc_m", vec(d.p_P_cmc)},
                      {"base_m", vec(d.p_P_base)},
                      {"q_PB_wxyz", {d.q_PB.w(), d.q_PB.x(), d.q_PB.y(), d.q_PB.z()}},
                      {"length_m", d.length_m},
                      {"metacarpal_radius_m", d.metacarpal_radius_m},
                      {"radius_m", d.radius_m}});
  }
  return {{"palm_centre_m", vec(m.p_P_palm_centre)},
          {"palm_radius_m", m.palm_radius_m},
          {"wrist_radius_m", m.wrist_radius_m},
          {"digits", digits}};
}

hand::HandModel hand_geometry_from_json(const nlohmann::json& g, HandSide side, const std::string& where) {
  hand::HandModel m;
  m.side = side;
  m.p_P_palm_centre = vec3(g, "palm_centre_m", where);
  m.palm_radius_m = number(g, "palm_radius_m", where);
  m.wrist_radius_m = number(g, "wrist_radius_m", where);
  const nlohmann::json& digits = field(g, "digits", where);
  if (!digits.is_array() || digits.size() != static_cast<size_t>(kNumFingers))
    throw InputError(where + ": hand.geometry \"digits\" is not 5 digits");
  for (int f = 0; f < kNumFingers; ++f) {
    const nlohmann::json& dj = digits[static_cast<size_t>(f)];
    hand::DigitGeometry& d = m.digits[static_cast<size_t>(f)];
    d.p_P_cmc = vec3(dj, "cmc_m", where);
    d.p_P_base = vec3(dj, "base_m", where);
    const auto q = numbers<4>(dj, "q_PB_wxyz", where);
    d.q_PB = Quat(q[0], q[1], q[2], q[3]);
    if (std::abs(d.q_PB.norm() - 1.0) > 1e-6)
      throw InputError(where + ": hand.geometry \"q_PB_wxyz\" of digit " + std::to_string(f) +
                       " is not a unit quaternion");
    d.length_m = numbers<hand::kSegmentsPerDigit>(dj, "length_m", where);
    d.metacarpal_radius_m = number(dj, "metacarpal_radius_m", where);
    d.radius_m = numbers<hand::kSegmentsPerDigit + 1>(dj, "radius_m", where);
  }
  return m;
}

}  // namespace hapticd::record
