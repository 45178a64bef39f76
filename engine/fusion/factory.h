// Filters by name: "gn-cf", "madgwick", "ekf", "robust". Parameters as KEY=VALUE (see README.md).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/fusion/filter.h"
#include "engine/fusion/params.h"

namespace hapticd::fusion {

std::vector<std::string> filter_names();

// Throws InputError for an unknown name (listing the valid ones) or an unknown key (listing the valid keys).
// nominal_dt_s: the expected gyroscope period; used for a missing or invalid dt and for rate-dependent
// coefficients. Called at setup, never on the hot path.
std::unique_ptr<OrientationFilter> make_filter(std::string_view name, const ParamMap& params, double nominal_dt_s);

// "key: help" lines of a filter's parameters (for --help and errors).
std::vector<std::string> filter_param_help(std::string_view name);

}  // namespace hapticd::fusion
