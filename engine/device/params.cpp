#include <cmath>
#include <cstdio>
#include <string>

#include "engine/core/error.h"
#include "engine/device/params.h"

namespace hapticd::device {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void positive(const std::string& where, const char* key, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) throw InputError(where + "." + key + ": must be > 0 (got " + num(v) + ")");
}
void non_negative(const std::string& where, const char* key, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) throw InputError(where + "." + key + ": must be ≥ 0 (got " + num(v) + ")");
}

}  // namespace

void validate(const DeviceParams& p, const std::string& where) {
  const Geometry& g = p.geometry;
  const std::string gw = where + ".geometry";
  if (!std::isfinite(g.phi0_rad)) throw InputError(gw + ".phi0: must be finite");
  if (!g.p_GF_m.allFinite()) throw InputError(gw + ".position: must be finite");
  non_negative(gw, "motor_radius", g.motor_radius_m);
  if (!std::isfinite(g.motor_height_m)) throw InputError(gw + ".motor_height: must be finite");
  positive(gw, "r_static", g.r_static_m);
  positive(gw, "r_mobile", g.r_mobile_m);
  positive(gw, "rest_height", g.rest_height_m);
  if (g.actuation == Actuation::kSpool) {
    positive(gw, "spool_radius", g.spool_radius_m);
  } else {
    positive(gw, "horn_radius", g.horn_radius_m);
    positive(gw, "horn_guide", g.horn_guide_m);
    if (g.horn_guide_m <= g.horn_radius_m)
      throw InputError(gw + ".horn_guide: must exceed horn_radius (" + num(g.horn_radius_m) + " m)");
    const double lo = g.horn_rest_rad - deg_to_rad(p.servo.range_deg);
    const double hi = g.horn_rest_rad + deg_to_rad(p.servo.range_deg);
    if (!(lo > 0.0 && hi < kPi))
      throw InputError(gw + ".horn_rest: horn_rest ± servo range (" + num(rad_to_deg(lo)) + "°.." +
                       num(rad_to_deg(hi)) + "°) must stay inside (0°, 180°), the monotonic branch");
  }

  const SkinParams& s = p.skin;
  const std::string sw = where + ".skin";
  switch (s.law) {
    case SkinLaw::kSerina:
      positive(sw, "b", s.serina_b_N_m);
      positive(sw, "m", s.serina_m_1_m);
      break;
    case SkinLaw::kLinear:
      positive(sw, "k", s.linear_k_N_m);
      break;
    case SkinLaw::kTable:
      if (s.table_points < 2 || s.table_points > kMaxSkinTablePoints)
        throw InputError(sw + ".table: needs 2.." + std::to_string(kMaxSkinTablePoints) + " points (got " +
                         std::to_string(s.table_points) + ")");
      if (s.table_delta_m[0] != 0.0 || s.table_force_N[0] != 0.0)
        throw InputError(sw + ".table: the first point must be (0, 0)");
      for (int i = 1; i < s.table_points; ++i) {
        const auto u = static_cast<size_t>(i);
        if (!(s.table_delta_m[u] > s.table_delta_m[u - 1]) || !(s.table_force_N[u] > s.table_force_N[u - 1]))
          throw InputError(sw + ".table[" + std::to_string(i) + "]: indentation and force must both increase strictly");
      }
      break;
  }

  const std::string vw = where + ".servo";
  positive(vw, "speed_deg_s", p.servo.speed_deg_s);
  positive(vw, "range_deg", p.servo.range_deg);
  if (p.servo.range_deg > 180.0) throw InputError(vw + ".range_deg: at most 180 (got " + num(p.servo.range_deg) + ")");

  for (size_t i = 0; i < 3; ++i) {
    const ServoCalibration& c = p.calibration[i];
    const std::string cw = where + ".calibration.servos[" + std::to_string(i) + "]";
    positive(cw, "us_per_deg", c.us_per_deg);
    positive(cw, "min_us", c.min_us);
    if (!(c.max_us > c.min_us) || !std::isfinite(c.max_us))
      throw InputError(cw + ".max_us: must exceed min_us (" + num(c.min_us) + ")");
    if (!(c.neutral_us >= c.min_us && c.neutral_us <= c.max_us))
      throw InputError(cw + ".neutral_us: " + num(c.neutral_us) + " is outside [min_us, max_us] = [" + num(c.min_us) +
                       ", " + num(c.max_us) + "]");
    if (c.max_us > 65535.0) throw InputError(cw + ".max_us: at most 65535");
    if (c.direction != 1 && c.direction != -1) throw InputError(cw + ".direction: must be 1 or -1");
  }

  const RenderParams& r = p.render;
  const std::string rw = where + ".render";
  positive(rw, "f_max", r.f_max_N);
  if (!(r.tilt_max_rad >= 0.0 && r.tilt_max_rad < 0.5 * kPi))
    throw InputError(rw + ".tilt_max: must be in [0°, 90°) (got " + num(rad_to_deg(r.tilt_max_rad)) + "°)");
  positive(rw, "tilt_full_force", r.tilt_full_force_N);
  non_negative(rw, "contact_gap", r.contact_gap_m);
  non_negative(rw, "engage_force", r.engage_force_N);
  non_negative(rw, "force_cutoff_hz", r.force_cutoff_hz);
  positive(rw, "frame_hz", r.frame_hz);
  non_negative(rw, "slew_deg_s", r.slew_deg_s);
  if (r.contact_gap_m >= g.rest_height_m)
    throw InputError(rw + ".contact_gap: must be below the rest height (" + num(g.rest_height_m) + " m)");
}

}  // namespace hapticd::device
