#include "engine/hand/mag_free.h"

#include <algorithm>
#include <cmath>

namespace hapticd::hand {
namespace {

// Dip of a field in W: positive below the horizon (northern hemisphere).
double dip_rad(const Vec3& B_W) { return std::atan2(-B_W.z(), std::hypot(B_W.x(), B_W.y())); }

}  // namespace

void mag_free_step(const HandModel& model, const MagFreeParams& p, const Quat* q_WS, const Vec3* mag_S_uT,
                   bool palm_mag_clean, double dt_s, MagFreeState& st) noexcept {
  const int n = model.layout.count;
  st.mag_used_mask = n > 0 ? 1u : 0u;  // the palm's magnetometer, always (its filter rejects disturbances)
  if (n == 0 || !(dt_s > 0.0)) return;
  const double k_cur = std::min(1.0, dt_s / p.current_tau_s);
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    const Vec3 B_W = q_WS[i] * mag_S_uT[i];
    const double norm = B_W.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) continue;
    if (st.norm_uT[ii] == 0.0) {  // first sample: start the low-pass there
      st.norm_uT[ii] = norm;
      st.dip_rad[ii] = dip_rad(B_W);
    }
    st.norm_uT[ii] += k_cur * (norm - st.norm_uT[ii]);
    st.dip_rad[ii] += k_cur * (dip_rad(B_W) - st.dip_rad[ii]);
  }
  if (palm_mag_clean && st.norm_uT[0] > 0.0) {
    if (!st.ref_valid) {
      st.ref_norm_uT = st.norm_uT[0];
      st.ref_dip_rad = st.dip_rad[0];
      st.ref_valid = true;
    }
    const double k_ref = std::min(1.0, dt_s / p.ref_tau_s);
    st.ref_norm_uT += k_ref * (st.norm_uT[0] - st.ref_norm_uT);
    st.ref_dip_rad += k_ref * (st.dip_rad[0] - st.ref_dip_rad);
  }
  for (int i = 1; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    const bool clean = st.ref_valid &&
                       std::abs(st.norm_uT[ii] - st.ref_norm_uT) <= p.clean_norm_frac * st.ref_norm_uT &&
                       std::abs(st.dip_rad[ii] - st.ref_dip_rad) <= p.clean_dip_rad;
    st.clean_s[ii] = clean ? st.clean_s[ii] + dt_s : 0.0;
    if (st.clean_s[ii] >= p.clean_min_s) st.mag_used_mask |= 1u << i;
  }
}

}  // namespace hapticd::hand
