// hapticd bench tracking [--filter NAME]... [--layout NAME] [--experiment NAME]...: the seed paper's
// three experiments through the simulated glove, calibration and tracking; one JSON line per
// experiment and filter on stdout (bench_tracking.h, engine/hand/README.md).
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "engine/app/bench_tracking.h"
#include "engine/core/error.h"

namespace hapticd {

void add_bench_tracking_command(CLI::App& bench) {
  struct Options {
    std::vector<std::string> filters{"gn-cf", "robust"};
    std::vector<std::string> experiments;
    std::string layout = "paper-12";
    std::string side = "right";
    uint64_t seed = 1;
    bool no_calibrate = false;
    bool no_noise = false;
    double length_error = 0.05;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = bench.add_subcommand("tracking", "Hand tracking accuracy on the paper's three experiments (simulated glove)");
  cmd->add_option("--filter", o->filters, "orientation filter(s): gn-cf, madgwick, ekf, robust, or exact (true orientations)")
      ->capture_default_str();
  cmd->add_option("--layout", o->layout, "sensor layout: paper-12, devices-11, prototype-6, prototype-5 "
                                         "(exp3_devices uses the device counterpart)")->capture_default_str();
  cmd->add_option("--experiment", o->experiments, "exp1_fixed, exp1_follow, exp2_flexion, exp2_abduction, exp3, exp3_devices (default: all)");
  cmd->add_option("--side", o->side, "right or left")->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the simulated glove")->capture_default_str();
  cmd->add_option("--length-error", o->length_error, "1-sigma relative error of the true segment lengths vs the model")
      ->capture_default_str();
  cmd->add_flag("--no-calibrate", o->no_calibrate, "skip the three calibration steps (nominal model and mounts)");
  cmd->add_flag("--no-noise", o->no_noise, "ideal sensors (no noise, bias, misplacement)");
  cmd->callback([o] {
    try {
      app::TrackingConfig cfg;
      cfg.layout = hand::layout_from_name(o->layout);
      if (o->side != "right" && o->side != "left") throw InputError("--side: expected right or left");
      cfg.side = o->side == "right" ? HandSide::kRight : HandSide::kLeft;
      cfg.seed = o->seed;
      cfg.calibrate = !o->no_calibrate;
      cfg.noise = !o->no_noise;
      cfg.length_error = o->length_error;
      const std::vector<std::string> exps = o->experiments.empty() ? app::tracking_experiment_names() : o->experiments;
      for (const std::string& f : o->filters) {
        for (const std::string& e : exps) {
          cfg.filter = f;
          cfg.experiment = e;
          std::cout << app::to_json_line(app::run_tracking_experiment(cfg)) << std::endl;
        }
      }
    } catch (const InputError& e) {
      std::cerr << "hapticd bench tracking: " << e.what() << "\n";
      throw CLI::RuntimeError(kExitBadInput);
    } catch (const std::exception& e) {
      std::cerr << "hapticd bench tracking: " << e.what() << "\n";
      throw CLI::RuntimeError(kExitRuntimeFailure);
    }
  });
}

}  // namespace hapticd
