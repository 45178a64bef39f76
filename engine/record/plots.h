// `hapticd plot RUNDIR`: the figures of a recorded run. Each stage adds its figures to
// default_plots() in plots.cpp: a title, a y label and unit, and the columns to draw (from ticks.bin
// or timing.bin; '*' matches any run of characters, e.g. "f_F_*_z_N"). A figure whose columns are not
// in the run is skipped (and said so).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace hapticd::record {

struct PlotSpec {
  enum class Kind { kTimeSeries, kHistogram };
  std::string file;  // PNG name in the output directory
  std::string title;
  std::string y_label;               // quantity, without the unit: "tick duration"
  std::string y_unit;                // "µs", "N", "deg" ("" for counts)
  std::vector<std::string> columns;  // column names or patterns
  std::vector<std::string> labels;   // legend labels (default: the column names)
  Kind kind = Kind::kTimeSeries;
  double scale = 1.0;     // multiply values (e.g. rad → deg: 57.2957795)
  bool deadline = false;  // draw the tick period (1/rate) as a reference line
  bool y_from_zero = false;
  bool log_y = false;
  bool timing_subtitle = false;  // subtitle with the run's tick timing figures (manifest.json)
  bool realtime_only = false;    // skipped for offline runs (e.g. lateness: always 0 there)
};

std::vector<PlotSpec> default_plots();

struct PlotReport {
  std::vector<std::filesystem::path> written;
  std::vector<std::string> skipped;  // "joint_angles.png: no column matches q_*_rad"
};

// Reads RUNDIR/{manifest.json, ticks.bin, timing.bin}; writes PNGs into out_dir (created). With the
// simulated glove's truth.bin (and resolved.json), also the error figures against it (truth.h):
// truth_joint_error.png, truth_fingertip_error.png, truth_sensor_error.png; without it they are skipped.
// Throws InputError when run_dir is not a recording, RuntimeFailure when a PNG cannot be written.
PlotReport plot_run(const std::filesystem::path& run_dir, const std::filesystem::path& out_dir,
                    const std::vector<PlotSpec>& specs = default_plots());

bool glob_match(const std::string& pattern, const std::string& name);

}  // namespace hapticd::record
