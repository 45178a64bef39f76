// The filters by name: the one list every reader uses (the scene's `filter:` section, `hapticd fuse`, the
// README table, the tests). A filter is a type with Params/Coeffs/State and static functions (filter.h);
// registering it is one line in FilterTypes below (and its #include).
//
// A filter is compiled once at setup from name + ParamMap into a FilterModel (its Params and derived
// coefficients; Model); its FilterData (guard + state, a value: no heap object) lives in Data. Saving a
// filter's state is copying its FilterData; restoring is assigning it back.
#pragma once

#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "engine/fusion/ekf.h"
#include "engine/fusion/filter.h"
#include "engine/fusion/gn_cf.h"
#include "engine/fusion/hand_filter.h"
#include "engine/fusion/madgwick.h"
#include "engine/fusion/params.h"
#include "engine/fusion/robust.h"

namespace hapticd::fusion {

template <class... F>
struct FilterList {
  // std::monostate: no filter (the sensor is not fused)
  using Coeffs = std::variant<std::monostate, typename F::Coeffs...>;
  using State = std::variant<std::monostate, typename F::State...>;
  static constexpr std::size_t kCount = sizeof...(F);
};

// The registry: every filter, in the order they are listed to users.
using FilterTypes = FilterList<GnCf, Madgwick, Ekf, Robust, HandFilter>;

// A filter's part of the Model: which filter, its Params and coefficients, the nominal period.
struct FilterModel {
  FilterTypes::Coeffs coeffs;   // std::monostate until compiled by make_filter_model
  double nominal_dt_s = 0.001;  // expected gyroscope period: stands in for a missing or invalid dt
  bool valid() const noexcept { return coeffs.index() != 0; }
  std::string_view name() const noexcept;  // "" when not compiled
};

// A filter's part of Data: everything that changes during updates. A value: copy it to save the state.
struct FilterData {
  FilterGuard guard;         // output q_WS, last good gyro, flags
  FilterTypes::State state;  // the filter's own state (same alternative as FilterModel::coeffs)
  explicit operator bool() const noexcept { return state.index() != 0; }  // made for a filter
};

// Declarations of one filter for readers of the registry.
struct FilterDecl {
  std::string name;
  std::string summary;
  std::vector<ParamDecl> params;
};

// Every filter, registry order.
const std::vector<FilterDecl>& filter_decls();
// nullptr for an unknown name.
const FilterDecl* find_filter(std::string_view name) noexcept;
const ParamDecl* find_param(const FilterDecl& filter, std::string_view key) noexcept;
std::vector<std::string> filter_names();
// "unknown filter 'x'; valid filters: gn-cf, …" (the InputError message for an unknown name).
std::string unknown_filter_message(std::string_view name);
// "key: help (unit, default)" lines of a filter's parameters (for --help and errors); throws for an unknown name.
std::vector<std::string> filter_param_help(std::string_view name);
// The README's parameter table (markdown), generated from the declarations; tests/fusion checks the README.
std::string filter_table_markdown();

// Setup: compiles name + parameters. Throws InputError for an unknown name (listing the valid ones) or a
// bad parameter (unknown key listing the valid keys, non-finite or out of range). nominal_dt_s: the expected
// gyroscope period; used for a missing or invalid dt and for rate-dependent coefficients.
FilterModel make_filter_model(std::string_view name, const ParamMap& params, double nominal_dt_s);
// The state a filter starts from (not initialised: it initialises from its first accelerometer sample).
FilterData make_filter_data(const FilterModel& model) noexcept;

// One update (filter.h guarded_update). The hot path: noexcept, allocates nothing. A model and data of
// different filters (or no filter) leave the data untouched.
void update_filter(const FilterModel& model, FilterData& data, const Vec3& gyr_rad_s, const Vec3& acc_m_s2,
                   const Vec3* mag_uT, double dt_s) noexcept;
// Turns the estimate about world z by dpsi (rad); ignored before initialisation or when not finite. A pure
// state edit: every filter's heading lives in its state alone.
void rotate_filter_heading(FilterData& data, double dpsi_rad) noexcept;
FilterStatus filter_status(const FilterModel& model, const FilterData& data) noexcept;

// One filter run on its own (offline tools, benchmarks, tests): its Model and Data side by side, a value.
struct Filter {
  FilterModel model;
  FilterData data;
  void update(const Vec3& gyr_rad_s, const Vec3& acc_m_s2, const Vec3* mag_uT, double dt_s) noexcept {
    update_filter(model, data, gyr_rad_s, acc_m_s2, mag_uT, dt_s);
  }
  Quat q_WS() const noexcept { return data.guard.q_WS; }
  FilterStatus status() const noexcept { return filter_status(model, data); }
  void rotate_heading(double dpsi_rad) noexcept { rotate_filter_heading(data, dpsi_rad); }
  void reset() noexcept { data = make_filter_data(model); }
};
Filter make_filter(std::string_view name, const ParamMap& params, double nominal_dt_s);

}  // namespace hapticd::fusion
