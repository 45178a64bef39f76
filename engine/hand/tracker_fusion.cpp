#include "engine/hand/tracker_fusion.h"

#include <algorithm>
#include <cmath>

namespace hapticd::hand {
namespace {

// The i-th oldest entry of the history (0: oldest).
int slot(const TrackerFusionState& s, int i) {
  return (s.head - s.size + i + TrackerFusionState::kHistory) % TrackerFusionState::kHistory;
}

// The same rotation with a non-negative scalar part (the short way round for slerp and angles).
Quat positive(const Quat& q) { return q.w() < 0.0 ? Quat(-q.w(), -q.x(), -q.y(), -q.z()) : q; }

}  // namespace

void tracker_push_palm(TrackerFusionState& s, double t_s, const Quat& q_WP_imu) {
  if (!all_finite(q_WP_imu) || !std::isfinite(t_s)) return;
  if (s.size > 0 && !(t_s > s.t_s[static_cast<size_t>(slot(s, s.size - 1))])) return;  // time must advance
  s.t_s[static_cast<size_t>(s.head)] = t_s;
  s.q_WP_imu[static_cast<size_t>(s.head)] = q_WP_imu;
  s.head = (s.head + 1) % TrackerFusionState::kHistory;
  s.size = std::min(s.size + 1, TrackerFusionState::kHistory);
}

Quat tracker_palm_at(const TrackerFusionState& s, double t_s) {
  if (s.size == 0) return Quat::Identity();
  // first entry at or after t_s (the history is in time order)
  int lo = 0, hi = s.size;
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (s.t_s[static_cast<size_t>(slot(s, mid))] < t_s) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  if (lo == 0) return s.q_WP_imu[static_cast<size_t>(slot(s, 0))];
  if (lo == s.size) return s.q_WP_imu[static_cast<size_t>(slot(s, s.size - 1))];
  const auto a = static_cast<size_t>(slot(s, lo - 1));
  const auto b = static_cast<size_t>(slot(s, lo));
  const double w = (t_s - s.t_s[a]) / (s.t_s[b] - s.t_s[a]);
  return s.q_WP_imu[a].slerp(w, s.q_WP_imu[b]).normalized();
}

void tracker_sample(const TrackerFusionModel& m, TrackerFusionState& s, double t_arrival_s, const Pose& X_WT) {
  const double t_m = t_arrival_s - m.latency_s;
  if (!X_WT.matrix().allFinite() || !std::isfinite(t_m)) return;
  if (s.samples > 0 && !(t_m > s.last_sample_t_s)) return;  // a repeat or out of order
  if (s.size == 0) return;                                  // nothing to compare with yet
  const Pose X_WP = X_WT * m.X_TP;
  const Quat q_WP_trk(X_WP.linear());
  const Quat e = positive((q_WP_trk * tracker_palm_at(s, t_m).conjugate()).normalized());
  const Vec3 p_meas = X_WP.translation();
  if (s.samples == 0 || !tracker_fresh(m, s, t_m)) {
    // the first sample (or the first after a gap) is taken as it is
    s.q_correction = e;
    s.p_W_palm_m = p_meas;
    s.v_W_palm_m_s.setZero();
  } else {
    const double dt = t_m - s.last_sample_t_s;
    const double alpha = m.tau_s > 0.0 ? 1.0 - std::exp(-dt / m.tau_s) : 1.0;
    s.q_correction = positive(s.q_correction).slerp(alpha, e).normalized();
    const Vec3 p_pred = s.p_W_palm_m + dt * s.v_W_palm_m_s;
    const Vec3 r = p_meas - p_pred;
    s.p_W_palm_m = p_pred + m.position_alpha * r;
    s.v_W_palm_m_s += (m.velocity_beta / dt) * r;
  }
  s.last_sample_t_s = t_m;
  ++s.samples;
}

bool tracker_fresh(const TrackerFusionModel& m, const TrackerFusionState& s, double t_s) {
  return s.samples > 0 && t_s - s.last_sample_t_s <= m.timeout_s + m.latency_s;
}

Quat tracker_fused_q_WP(const TrackerFusionState& s, const Quat& q_WP_imu) {
  if (s.samples == 0) return q_WP_imu;
  return (s.q_correction * q_WP_imu).normalized();
}

Vec3 tracker_palm_position(const TrackerFusionModel& m, const TrackerFusionState& s, double t_s) {
  if (!tracker_fresh(m, s, t_s)) return s.p_W_palm_m;  // stale: held where it was last seen
  const double ahead = std::clamp(t_s - s.last_sample_t_s, 0.0, m.max_extrapolation_s);
  return s.p_W_palm_m + ahead * s.v_W_palm_m_s;
}

}  // namespace hapticd::hand
