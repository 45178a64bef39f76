// hand: the per-sensor half of the hand-level estimator (engine/hand/mag_free.h). Each sensor runs the
// robust filter (same parameters, same state), but its magnetometer reaches the filter only while the
// hand stage allows it (HandFilterState::mag_allowed): the palm's always (robust's own disturbance
// rejection), a finger's only while its field is verified clean. Otherwise the finger's heading is
// gyro-only and the joint constraints of the hand stage correct it relative to its parent segment.
#pragma once

#include <string_view>

#include "engine/fusion/robust.h"

namespace hapticd::fusion {

// A type of its own (the registry's variants hold each filter's Coeffs once).
struct HandFilterCoeffs {
  RobustCoeffs robust;
};

struct HandFilterState {
  RobustState robust;
  bool mag_allowed = true;  // set by the hand stage each tick (engine/loop stage_joint_heading)
};

struct HandFilter {
  using Params = RobustParams;
  using Coeffs = HandFilterCoeffs;
  using State = HandFilterState;
  static constexpr std::string_view kName = "hand";
  static constexpr std::string_view kSummary =
      "robust per sensor, finger magnetometers gated by the hand stage; finger headings from joint constraints";
  static constexpr const auto& kParams = Robust::kParams;

  static Coeffs setup(const Params& p, double nominal_dt_s) noexcept { return {Robust::setup(p, nominal_dt_s)}; }
  static void init(const Coeffs& c, State& s, const Quat& q_WS) noexcept { Robust::init(c.robust, s.robust, q_WS); }
  static void update(const Coeffs& c, State& s, const Vec3& gyr, const Vec3* acc, const Vec3* mag, double dt) noexcept {
    Robust::update(c.robust, s.robust, gyr, acc, s.mag_allowed ? mag : nullptr, dt);
  }
  static Quat q_WS(const State& s) noexcept { return Robust::q_WS(s.robust); }
  static void rotate_heading(State& s, double dpsi) noexcept { Robust::rotate_heading(s.robust, dpsi); }
  static uint32_t flags(const State& s) noexcept { return Robust::flags(s.robust); }
  static Vec3 gyr_bias(const State& s) noexcept { return Robust::gyr_bias(s.robust); }
};

}  // namespace hapticd::fusion
