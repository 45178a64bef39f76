// hand: the per-sensor half of the hand-level estimator. Each sensor runs the robust filter (same
// parameters, same state, its own magnetic disturbance rejection). The hand stage then estimates the
// finger joints from the gyroscopes and gravity, with these orientations' joints only as a slow reference
// (engine/hand/joint_filter.h), and checks which finger fields are clean (engine/hand/mag_free.h).
// A type of its own so that the loop knows the scene chose `hand`.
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
};

struct HandFilter {
  using Params = RobustParams;
  using Coeffs = HandFilterCoeffs;
  using State = HandFilterState;
  static constexpr std::string_view kName = "hand";
  static constexpr std::string_view kSummary =
      "robust per sensor; finger joints from gyroscopes and gravity (joint constraints), orientations as a slow "
      "reference";
  static constexpr const auto& kParams = Robust::kParams;

  static Coeffs setup(const Params& p, double nominal_dt_s) noexcept { return {Robust::setup(p, nominal_dt_s)}; }
  static void init(const Coeffs& c, State& s, const Quat& q_WS) noexcept { Robust::init(c.robust, s.robust, q_WS); }
  static void update(const Coeffs& c, State& s, const Vec3& gyr, const Vec3* acc, const Vec3* mag, double dt) noexcept {
    Robust::update(c.robust, s.robust, gyr, acc, mag, dt);
  }
  static Quat q_WS(const State& s) noexcept { return Robust::q_WS(s.robust); }
  static void rotate_heading(State& s, double dpsi) noexcept { Robust::rotate_heading(s.robust, dpsi); }
  static uint32_t flags(const State& s) noexcept { return Robust::flags(s.robust); }
  static Vec3 gyr_bias(const State& s) noexcept { return Robust::gyr_bias(s.robust); }
};

}  // namespace hapticd::fusion
