// The simulated glove's ground truth as a recording's rows (truth.bin / truth.csv, engine/record/README.md
// "Ground truth"): declared once here, column by column. Each truth column has the name of the estimated
// column of ticks.bin it is the truth of (joint angles, q_WS_s<i>_<c>, q_WP_<c>, p_W_palm_<a>_m,
// p_W_tip_<f>_<a>_m, p_P_tip_<f>_<a>_m), so a reader pairs them by name, tick by tick.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/glove/sim/sim_glove.h"

namespace hapticd::glove::sim {

struct TruthColumn {
  std::string name;
  std::string unit;  // "rad", "m", "s", "" (quaternion components, counts)
  std::string description;
};

// The columns for a glove of sensor_count sensors, in row order.
std::vector<TruthColumn> truth_columns(int sensor_count);

// Fills one row (truth_columns(truth.sensor_count).size() values) for loop tick `tick` of a loop at
// loop_rate_hz: the truth of the glove's newest sample `truth` at glove rate glove_rate_hz, or, when
// `have_sample` is false (no sample produced yet), NaN in every column but tick and t_s. Quaternions
// are scalar-first with w ≥ 0. Allocates nothing.
void fill_truth_row(const SimTruth& truth, bool have_sample, std::uint64_t tick, double loop_rate_hz,
                    double glove_rate_hz, double* row) noexcept;

}  // namespace hapticd::glove::sim
