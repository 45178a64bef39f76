#include "engine/record/plots.h"

#include <nlohmann/json.hpp>

#include <fstream>

#include "engine/core/error.h"
#include "engine/core/input_file.h"
#include "engine/record/log_file.h"
#include "engine/record/plot.h"
#include "engine/record/truth.h"

namespace hapticd::record {

namespace fs = std::filesystem;

std::vector<PlotSpec> default_plots() {
  using K = PlotSpec::Kind;
  std::vector<PlotSpec> p;
  // ---- loop
  p.push_back({"loop_timing.png",
               "Loop timing: tick duration",
               "tick duration",
               "µs",
               {"tick_duration_us"},
               {"tick duration"},
               K::kTimeSeries,
               1.0,
               true,
               false,
               true,
               true});
  p.push_back({"loop_timing_hist.png",
               "Loop timing: tick duration histogram",
               "tick duration",
               "µs",
               {"tick_duration_us"},
               {"tick duration"},
               K::kHistogram,
               1.0,
               true,
               false,
               false,
               true});
  p.push_back({"loop_lateness.png",
               "Loop timing: tick start lateness (real-time clock)",
               "lateness",
               "µs",
               {"lateness_us"},
               {"start - scheduled start"},
               K::kTimeSeries,
               1.0,
               false,
               true,
               false,
               true,
               true});
  // ---- fuse: orientation of the first sensor (the palm in the paper's layouts, like its Fig. 3a)
  p.push_back({"quaternion_s0.png",
               "Sensor 0 orientation q_WS (sensor to ENU)",
               "quaternion component",
               "",
               {"q_WS_s0_w", "q_WS_s0_x", "q_WS_s0_y", "q_WS_s0_z"},
               {"w", "x", "y", "z"},
               K::kTimeSeries});
  // ---- hand (engine/hand): joint angles of the thumb and the index (the paper's Fig. 3b), fingertips
  p.push_back({"joints_thumb.png",
               "Thumb joint angles",
               "angle",
               "deg",
               {"thumb_*_flexion", "thumb_*_abduction"},
               {},
               K::kTimeSeries,
               57.29577951308232});
  p.push_back({"joints_index.png",
               "Index joint angles",
               "angle",
               "deg",
               {"index_*_flexion", "index_*_abduction"},
               {},
               K::kTimeSeries,
               57.29577951308232});
  p.push_back(
      {"fingertips.png", "Tracked fingertip positions, world", "position", "m", {"p_W_tip_*_z_m"}, {}, K::kTimeSeries});
  // contact + force (engine/render)
  p.push_back({"forces.png",
               "Fingertip force: magnitude, normal and tangential (friction) parts",
               "force",
               "N",
               {"f_mag_*_N", "f_n_*_N", "f_t_*_N"},
               {},
               K::kTimeSeries,
               1.0,
               false,
               true});
  p.push_back({"forces_world.png",
               "Fingertip force in the world frame f_W",
               "force",
               "N",
               {"f_W_*_x_N", "f_W_*_y_N", "f_W_*_z_N"},
               {},
               K::kTimeSeries,
               1.0,
               false,
               true});
  p.push_back({"forces_fingertip.png",
               "Fingertip force in the device frame f_F",
               "force",
               "N",
               {"f_F_*_N"},
               {},
               K::kTimeSeries,
               1.0,
               false,
               true});
  p.push_back({"contact_state.png",
               "Contact state: contact, slip (1) / stick (0), saturation",
               "flag",
               "",
               {"contact_*", "slip_*", "saturated_*"},
               {},
               K::kTimeSeries,
               1.0,
               false,
               true});
  p.push_back({"contact_depth.png",
               "Fingertip depth beyond the proxy",
               "depth",
               "mm",
               {"depth_*_m"},
               {},
               K::kTimeSeries,
               1000.0,
               false,
               true});
  // ---- device (engine/device): servo commands, platform pose, wire lengths
  p.push_back({"device_servo_pulses.png",
               "Fingertip devices: servo pulses sent (50 Hz frames)",
               "pulse width",
               "µs",
               {"device_*_pulse*_us"},
               {},
               K::kTimeSeries});
  p.push_back({"device_force.png",
               "Fingertip devices: force pressed on the pad",
               "force",
               "N",
               {"device_*_f_normal_N"},
               {},
               K::kTimeSeries,
               1.0,
               false,
               true});
  p.push_back({"device_press.png",
               "Fingertip devices: platform press d",
               "press",
               "mm",
               {"device_*_d_m"},
               {},
               K::kTimeSeries,
               1000.0,
               false,
               true});
  p.push_back({"device_tilt.png",
               "Fingertip devices: platform tilt (alpha about x_F, beta about y_F)",
               "angle",
               "deg",
               {"device_*_alpha_rad", "device_*_beta_rad"},
               {},
               K::kTimeSeries,
               57.29577951308232});
  p.push_back({"device_wires.png",
               "Fingertip devices: wire lengths",
               "length",
               "mm",
               {"device_*_L*_m"},
               {},
               K::kTimeSeries,
               1000.0});
  return p;
}

bool glob_match(const std::string& pat, const std::string& s) {
  std::size_t p = 0, i = 0, star = std::string::npos, mark = 0;
  while (i < s.size()) {
    if (p < pat.size() && pat[p] == s[i]) {
      ++p;
      ++i;
    } else if (p < pat.size() && pat[p] == '*') {
      star = p++;
      mark = i;
    } else if (star != std::string::npos) {
      p = star + 1;
      i = ++mark;
    } else
      return false;
  }
  while (p < pat.size() && pat[p] == '*') ++p;
  return p == pat.size();
}

namespace {

struct Found {
  const Log* log;
  std::string name;
  std::string label;
};

std::string with_unit(const std::string& label, const std::string& unit) {
  return unit.empty() ? label : label + " (" + unit + ")";
}

std::string fixed(double v, int digits = 2) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// The error figures against the simulated glove's ground truth (truth.bin), when the run has one.
constexpr const char* kTruthFiles[] = {"truth_joint_error.png", "truth_fingertip_error.png", "truth_sensor_error.png"};

void plot_truth(const fs::path& run_dir, const fs::path& out_dir, const std::vector<Log>& logs,
                const std::string& subtitle, PlotReport& report) {
  const auto skip_all = [&](const std::string& why) {
    for (const char* f : kTruthFiles) report.skipped.push_back(std::string(f) + ": " + why);
  };
  if (!fs::exists(run_dir / "truth.bin")) {
    skip_all("no truth.bin (recorded with the simulated glove only)");
    return;
  }
  const Log* ticks = nullptr;
  for (const Log& l : logs)
    if (l.header.log == "ticks") ticks = &l;
  if (ticks == nullptr) {
    skip_all("no ticks.bin to compare with truth.bin");
    return;
  }
  const Log truth = read_log(run_dir / "truth.bin");
  // the digits the glove tracks (resolved.json hand.tracked_digits); all five when it does not say
  std::array<bool, kNumFingers> tracked{};
  tracked.fill(true);
  if (fs::exists(run_dir / "resolved.json")) {
    try {
      const nlohmann::json r = nlohmann::json::parse(
          read_input_file((run_dir / "resolved.json").string(), "resolved values", kMaxSmallFileBytes));
      if (r.contains("hand") && r["hand"].contains("tracked_digits")) {
        tracked.fill(false);
        for (const auto& n : r["hand"]["tracked_digits"])
          for (std::size_t f = 0; f < kNumFingers; ++f)
            if (n.is_string() && n.get<std::string>() == kFingerNames[f]) tracked[f] = true;
      }
    } catch (const nlohmann::json::exception& e) {
      throw InputError((run_dir / "resolved.json").string() + ": " + e.what());
    }
  }
  const TruthErrors e = truth_errors(*ticks, truth, tracked);
  const auto draw = [&](const char* file, const std::string& title, const std::string& y_label, std::string figures,
                        std::vector<Series> series) {
    if (series.empty()) {
      report.skipped.push_back(std::string(file) + ": no estimated column pairs with truth.bin");
      return;
    }
    LinePlot lp;
    lp.title = title + subtitle;
    lp.subtitle = std::move(figures);
    lp.x_label = "time (s)";
    lp.y_label = y_label;
    lp.series = std::move(series);
    lp.y_from_zero = true;
    write_png(render(lp).image, out_dir / file);
    report.written.push_back(out_dir / file);
  };

  std::vector<Series> joints;
  std::string jfig = "RMS over the run:";
  if (!e.joint_rms_all_deg.empty()) {
    joints.push_back({"tracked digits", e.t_s, e.joint_rms_all_deg});
    jfig += " tracked digits " + fixed(e.joint_rms_all_run_deg) + " deg;";
  }
  for (std::size_t f = 0; f < kNumFingers; ++f) {
    if (e.joint_rms_deg[f].empty()) continue;
    const std::string n(kFingerNames[f]);
    joints.push_back({n + (tracked[f] ? "" : " (not tracked)"), e.t_s, e.joint_rms_deg[f]});
    jfig += " " + n + " " + fixed(e.joint_rms_run_deg[f]);
  }
  draw(kTruthFiles[0], "Joint angle error against the truth (RMS over each digit's 4 joints)",
       "joint angle error (deg)", jfig, std::move(joints));

  std::vector<Series> tips;
  std::string tfig = "RMS over the run (mm):";
  for (std::size_t f = 0; f < kNumFingers; ++f) {
    if (e.tip_error_mm[f].empty()) continue;
    const std::string n(kFingerNames[f]);
    tips.push_back({n + (tracked[f] ? "" : " (not tracked)"), e.t_s, e.tip_error_mm[f]});
    tfig += " " + n + " " + fixed(e.tip_rms_run_mm[f]);
  }
  draw(kTruthFiles[1], "Fingertip position error against the truth, palm frame P", "fingertip error (mm)", tfig,
       std::move(tips));

  std::vector<Series> sensors;
  std::string sfig = "RMS over the run (deg):";
  for (std::size_t s = 0; s < e.sensor_error_deg.size(); ++s) {
    sensors.push_back({"s" + std::to_string(s), e.t_s, e.sensor_error_deg[s]});
    sfig += " s" + std::to_string(s) + " " + fixed(e.sensor_rms_run_deg[s], 1);
  }
  draw(kTruthFiles[2], "Sensor orientation error against the truth (fused vs true q_WS)", "orientation error (deg)",
       sfig, std::move(sensors));
}

}  // namespace

PlotReport plot_run(const fs::path& run_dir, const fs::path& out_dir, const std::vector<PlotSpec>& specs) {
  if (!fs::is_directory(run_dir)) throw InputError(run_dir.string() + ": not a directory");
  const fs::path manifest_path = run_dir / "manifest.json";
  if (!fs::exists(manifest_path)) throw InputError(run_dir.string() + ": no manifest.json (not a hapticd recording)");
  nlohmann::json manifest;
  try {
    manifest = nlohmann::json::parse(read_input_file(manifest_path.string(), "run manifest", kMaxSmallFileBytes));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(manifest_path.string() + ": " + e.what());
  }
  std::vector<Log> logs;
  for (const char* name : {"ticks.bin", "timing.bin"})
    if (fs::exists(run_dir / name)) logs.push_back(read_log(run_dir / name));
  if (logs.empty()) throw InputError(run_dir.string() + ": no ticks.bin or timing.bin");

  const double rate_hz = manifest.value("rate_hz", 0.0);
  const std::string clock = manifest.value("clock", "");
  const std::string scene = manifest.value("scene", "");
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw RuntimeFailure("cannot create " + out_dir.string() + ": " + ec.message());

  PlotReport report;
  for (const PlotSpec& spec : specs) {
    if (spec.realtime_only && clock != "realtime") {
      report.skipped.push_back(spec.file + ": real-time runs only");
      continue;
    }
    std::vector<Found> found;
    for (std::size_t k = 0; k < spec.columns.size(); ++k) {
      for (const Log& log : logs) {
        for (const LogColumn& c : log.header.columns) {
          if (!glob_match(spec.columns[k], c.name)) continue;
          bool dup = false;
          for (const Found& f : found) dup = dup || f.name == c.name;
          if (dup) continue;
          const bool exact = spec.columns[k].find('*') == std::string::npos;
          found.push_back({&log, c.name, exact && k < spec.labels.size() ? spec.labels[k] : c.name});
        }
      }
    }
    if (found.empty()) {
      std::string cols;
      for (const auto& c : spec.columns) cols += (cols.empty() ? "" : ", ") + c;
      report.skipped.push_back(spec.file + ": no column matches " + cols);
      continue;
    }
    std::vector<Series> series;
    for (const Found& f : found) {
      Series s{f.label, f.log->column("t_s"), f.log->column(f.name)};
      for (double& v : s.y) v *= spec.scale;
      series.push_back(std::move(s));
    }
    std::string subtitle =
        scene.empty() ? "" : "  [" + fs::path(scene).filename().string() + (clock.empty() ? "" : ", " + clock) + "]";
    const double period_us = rate_hz > 0 ? 1e6 / rate_hz : 0.0;
    char period_label[64];
    std::snprintf(period_label, sizeof period_label, "deadline %.0f us (%.0f Hz)", period_us, rate_hz);
    std::string figures;
    if (spec.timing_subtitle && manifest.contains("timing_us")) {
      const auto& t = manifest["timing_us"]["tick_duration"];
      const auto& l = manifest["timing_us"]["lateness"];
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "%llu ticks; tick duration mean %.2f us, p99 %.2f us, max %.1f us; lateness p99 %.1f us; "
                    "deadline misses %llu",
                    static_cast<unsigned long long>(manifest.value("ticks", 0ull)), t.value("mean", 0.0),
                    t.value("p99", 0.0), t.value("max", 0.0), l.value("p99", 0.0),
                    static_cast<unsigned long long>(manifest.value("deadline_misses", 0ull)));
      figures = buf;
    }
    Rendered r;
    if (spec.kind == PlotSpec::Kind::kHistogram) {
      Histogram h;
      h.subtitle = figures;
      h.title = spec.title + subtitle;
      h.x_label = with_unit(spec.y_label, spec.y_unit);
      h.series = std::move(series);
      if (spec.deadline && period_us > 0) h.vlines.push_back({period_label, period_us});
      r = render(h);
    } else {
      LinePlot lp;
      lp.subtitle = figures;
      lp.log_y = spec.log_y;
      lp.title = spec.title + subtitle;
      lp.x_label = "time (s)";
      lp.y_label = with_unit(spec.y_label, spec.y_unit);
      lp.series = std::move(series);
      lp.y_from_zero = spec.y_from_zero;
      if (spec.deadline && period_us > 0) lp.hlines.push_back({period_label, period_us});
      r = render(lp);
    }
    write_png(r.image, out_dir / spec.file);
    report.written.push_back(out_dir / spec.file);
  }
  const std::string subtitle =
      scene.empty() ? "" : "  [" + fs::path(scene).filename().string() + (clock.empty() ? "" : ", " + clock) + "]";
  plot_truth(run_dir, out_dir, logs, subtitle, report);
  return report;
}

}  // namespace hapticd::record
