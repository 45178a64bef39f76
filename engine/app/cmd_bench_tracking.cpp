// hapticd bench tracking [--filter NAME]... [--layout NAME] [--experiment NAME]...: the seed paper's
// three experiments through the simulated glove, calibration and tracking; one JSON line per
// experiment and filter on stdout (drivers/glove/sim/experiments/tracking.h, engine/hand/README.md).
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/glove/sim/experiments/tracking.h"
#include "engine/app/cli_numbers.h"
#include "engine/app/subcommand.h"
#include "engine/core/error.h"

namespace hapticd {

void add_bench_tracking_command(CLI::App& bench) {
  struct Options {
    std::vector<std::string> filters{"gn-cf", "robust"};
    std::vector<std::string> experiments;
    std::string layout;  // empty: the experiment scene's
    std::string side;    // empty: the experiment scene's
    uint64_t seed = 1;
    bool no_calibrate = false;
    bool no_noise = false;
    bool device_compensation = false;
    bool no_gyro_scale = false;
    std::string joint_heading = "auto";
    std::vector<std::string> params;
    int seeds = 1;
    double length_error = 0.05;
    std::string sensor_calibration = "ideal";
    double glove_rate_hz = 0.0;
    std::optional<double> hard_iron_uT, soft_iron, mag_misalignment_deg;
    std::string ranges = "paper";
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      bench.add_subcommand("tracking", "Hand tracking accuracy on the paper's three experiments (simulated glove)");
  cmd->add_option("--filter", o->filters,
                  "orientation filter(s): gn-cf, madgwick, ekf, robust, or exact (true orientations)")
      ->capture_default_str();
  cmd->add_option("--layout", o->layout,
                  "sensor layout: paper-12, devices-11, prototype-6, prototype-5 "
                  "(default: the experiment scene's; with devices the device counterpart)")
      ->check(CLI::IsMember({"paper-12", "devices-11", "prototype-6", "prototype-5"}));
  cmd->add_option("--experiment", o->experiments,
                  "a scene of scenes/experiments (exp1_fixed, exp1_follow, exp2_flexion, exp2_abduction, exp3, "
                  "exp3_devices, exp3_strong_motor, table_devices, natural_10min_devices; default: all but "
                  "natural_10min_devices, ten simulated minutes) or a scene file's path");
  cmd->add_option("--side", o->side, "right or left (default: the experiment scene's)")
      ->check(CLI::IsMember({"right", "left"}));
  cmd->add_option("--seed", o->seed, "seed of the simulated glove")
      ->capture_default_str()
      ->check(app::integer_in(0, app::kMaxSeed));
  cmd->add_option("--length-error", o->length_error, "1-sigma relative error of the true segment lengths vs the model")
      ->capture_default_str()
      ->check(app::number_in(0.0, 1.0));
  cmd->add_flag("--no-calibrate", o->no_calibrate, "skip the three calibration steps (nominal model and mounts)");
  cmd->add_flag("--no-noise", o->no_noise, "ideal sensors (no noise, bias, misplacement)");
  cmd->add_flag("--device-compensation", o->device_compensation,
                "predict the devices' magnets' field from the hand pose and remove it (engine/hand/device_field.h)");
  cmd->add_flag("--no-gyro-scale", o->no_gyro_scale,
                "skip the gyroscope scale/cross-axis step (the paper calibrates the gyroscope bias only)");
  cmd->add_option("--joint-heading-tau", o->joint_heading,
                  "joint-constraint heading correction time constant, s; 0 = off; auto = 1 s with devices, else off")
      ->capture_default_str();
  cmd->add_option("--sensor-calibration", o->sensor_calibration,
                  "ideal: the simulator's own sensor calibration; estimated: fitted by the calibration routine "
                  "(engine/calibrate/routine.h: gyroscope bias, magnetometer ellipsoid and axes, gyroscope scale)")
      ->capture_default_str()
      ->check(CLI::IsMember({"ideal", "estimated"}));
  cmd->add_option("--glove-rate-hz", o->glove_rate_hz, "the simulated glove's frame rate (default 1000)")
      ->check(app::number_in(50.0, 1000.0));
  cmd->add_option("--hard-iron-uT", o->hard_iron_uT, "magnetometer offset per axis, 1 sigma, uT (default 3)")
      ->check(app::number_in(0.0, 100.0));
  cmd->add_option("--soft-iron", o->soft_iron,
                  "magnetometer gain and cross-axis error, 1 sigma, fraction (default 0.02 gain, 0.01 cross-axis)")
      ->check(app::number_in(0.0, 0.3));
  cmd->add_option("--mag-misalignment-deg", o->mag_misalignment_deg,
                  "magnetometer chip turned against the MPU6050 by this angle, random axis (default 0)")
      ->check(app::number_in(0.0, 20.0));
  cmd->add_option("--ranges", o->ranges,
                  "the glove's accelerometer and gyroscope ranges: paper (±2 g, ±250 °/s) or firmware (its "
                  "defaults, ±4 g, ±2000 °/s; drivers/glove/HARDWARE.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"paper", "firmware"}));
  cmd->add_option("--param", o->params, "filter parameter KEY=VALUE (repeatable), e.g. tau_mag_s=5");
  cmd->add_option("--seeds", o->seeds,
                  "run this many seeds from --seed on; adds one summary line (mean, worst) per experiment")
      ->capture_default_str()
      ->check(app::integer_in(1, 1000));
  cmd->callback([o] {
    hapticd::app::run_subcommand("bench tracking", [&] {
      experiments::TrackingConfig cfg;
      if (!o->layout.empty()) cfg.layout = hand::layout_from_name(o->layout);
      if (!o->side.empty()) cfg.side = o->side == "right" ? HandSide::kRight : HandSide::kLeft;
      cfg.seed = o->seed;
      cfg.calibrate = !o->no_calibrate;
      cfg.noise = !o->no_noise;
      cfg.compensate_devices = o->device_compensation;
      cfg.gyro_scale = !o->no_gyro_scale;
      cfg.length_error = o->length_error;
      cfg.estimate_sensor_calibration = o->sensor_calibration == "estimated";
      cfg.glove_rate_hz = o->glove_rate_hz;
      cfg.mag_hard_iron_uT = o->hard_iron_uT;
      cfg.mag_soft_iron = o->soft_iron;
      cfg.mag_misalignment_deg = o->mag_misalignment_deg;
      if (o->ranges == "firmware") cfg.ranges = SensorRanges{AccRange::k4g, GyroRange::k2000dps, MagGain::k1_3Ga};
      if (o->joint_heading != "auto") {
        const std::optional<double> tau = app::parse_number(o->joint_heading);  // "1s" is refused
        if (!tau)
          throw InputError("--joint-heading-tau: expected a number of seconds or auto, got '" + o->joint_heading + "'");
        cfg.joint_heading_tau_s = *tau;
        if (!(*cfg.joint_heading_tau_s >= 0.0)) throw InputError("--joint-heading-tau: must be >= 0");
      }
      for (const std::string& kv : o->params) {
        const size_t eq = kv.find('=');
        if (eq == std::string::npos || eq == 0) throw InputError("--param: expected KEY=VALUE, got '" + kv + "'");
        const std::optional<double> value = app::parse_number(kv.substr(eq + 1));
        if (!value) throw InputError("--param " + kv + ": the value is not a number");
        cfg.params[kv.substr(0, eq)] = *value;
      }
      const std::vector<std::string> exps =
          o->experiments.empty() ? experiments::tracking_default_experiment_names() : o->experiments;
      for (const std::string& f : o->filters) {
        for (const std::string& e : exps) {
          cfg.filter = f;
          cfg.experiment = e;
          std::vector<experiments::TrackingResult> runs;
          for (int k = 0; k < o->seeds; ++k) {
            cfg.seed = o->seed + static_cast<uint64_t>(k);
            runs.push_back(experiments::run_tracking_experiment(cfg));
            std::cout << experiments::to_json_line(runs.back()) << std::endl;
          }
          if (o->seeds > 1) std::cout << experiments::summary_json_line(runs) << std::endl;
        }
      }
    });
  });
}

}  // namespace hapticd
