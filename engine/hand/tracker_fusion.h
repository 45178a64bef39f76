// VR tracker fusion: the palm's pose in W from a tracker strapped to the hand (drift-free but slow,
// ~90 Hz, and delayed by its latency) and the palm sensor (every glove frame, but its heading drifts and
// is disturbed next to the devices).
//
// Orientation. The palm sensor gives q_WP_imu(t) each tick; it is kept in a short history. A tracker
// sample X_WT measured at t_m = t_arrival − latency gives the palm's true orientation at t_m,
// q_WP_trk = q_WT ⊗ q_TP (q_TP: the palm frame in the tracker's frame, the mount offset). The error of the
// palm sensor at that same instant, e = q_WP_trk ⊗ q_WP_imu(t_m)*, is a rotation of W (mostly heading);
// the correction c follows it with time constant tau_s (the first sample sets it at once), and the fused
// orientation is q_WP(t) = c ⊗ q_WP_imu(t). Because the error is taken at the tracker's own instant,
// the latency costs nothing in orientation; between samples the palm sensor carries the motion.
// Applied to the whole hand: the joints (relative orientations) are unchanged, the hand is rotated.
//
// Position. The palm origin p_W = p_WT + R_WT p_TP at t_m; it is extrapolated to the tick's time with a
// velocity from an alpha-beta filter over the samples (at most max_extrapolation_s ahead).
//
// Without a sample for timeout_s the tracker is "stale": the correction and the last position are held
// (the palm sensor alone then carries the orientation, as without a tracker). Real-time safe: fixed
// storage, no allocation, never throws.
#pragma once

#include <array>

#include "engine/core/math.h"

namespace hapticd::hand {

struct TrackerFusionModel {
  bool enabled = false;              // the scene has a `hand.tracker` section
  Pose X_TP = Pose::Identity();      // palm frame P in the tracker's frame T (the mount), m
  double latency_s = 0.020;          // age of a tracker sample when it reaches the loop, s
  double tau_s = 0.25;               // time constant of the orientation correction, s (0: each sample at once)
  double timeout_s = 0.5;            // no sample for this long: stale, correction and position held, s
  double max_extrapolation_s = 0.1;  // the position is extrapolated at most this far past a sample, s
  double position_alpha = 0.5;       // alpha-beta filter gains of the palm position (per sample)
  double velocity_beta = 0.1;
};

struct TrackerFusionState {
  // palm-sensor orientation per tick, a ring; 512 entries cover 0.5 s at 1 kHz (latency + a sample gap)
  static constexpr int kHistory = 512;
  std::array<double, kHistory> t_s{};
  std::array<Quat, kHistory> q_WP_imu{};
  int head = 0;  // next slot written
  int size = 0;

  int samples = 0;                       // tracker samples used
  double last_sample_t_s = 0;            // measurement time of the newest sample (t_arrival − latency)
  Quat q_correction = Quat::Identity();  // c, a rotation of W
  Vec3 p_W_palm_m = Vec3::Zero();        // filtered palm origin at last_sample_t_s
  Vec3 v_W_palm_m_s = Vec3::Zero();
  bool fresh = false;  // set by hand_step each tick: tracker_fresh at the tick's time
};

// Each tick, after the joints: the palm sensor's orientation q_WP_imu at time t_s (the tick's).
void tracker_push_palm(TrackerFusionState& s, double t_s, const Quat& q_WP_imu);

// A tracker pose X_WT arriving at t_arrival_s (the tick's time). Samples older than the newest one are ignored.
void tracker_sample(const TrackerFusionModel& m, TrackerFusionState& s, double t_arrival_s, const Pose& X_WT);

// True when a sample was used within timeout_s of t_s.
bool tracker_fresh(const TrackerFusionModel& m, const TrackerFusionState& s, double t_s);

// The fused palm orientation c ⊗ q_WP_imu (q_WP_imu unchanged until the first sample).
Quat tracker_fused_q_WP(const TrackerFusionState& s, const Quat& q_WP_imu);

// The palm origin in W at t_s, extrapolated from the newest sample (held when stale). Only after a sample.
Vec3 tracker_palm_position(const TrackerFusionModel& m, const TrackerFusionState& s, double t_s);

// The palm sensor's orientation at t_s from the history: slerp between the two ticks around it, the
// oldest/newest entry outside the history. Identity when the history is empty. Exposed for tests.
Quat tracker_palm_at(const TrackerFusionState& s, double t_s);

}  // namespace hapticd::hand
