// hapticd calibrate SCENE --out CAL.json: the paper's three calibration steps for the scene's hand and
// glove, plus a gyroscope-scale step (the flat hand turned about all axes). Simulated glove: scripted
// (flat and still, zero pose, turning, thumb–finger pinches with the fingers moving). Serial glove:
// guided prompts on the terminal. Writes the calibration JSON (engine/hand/README.md) that `run` loads
// through the scene's hand.calibration (mounts, lengths, and the gyroscope bias and scale).
#include <CLI/CLI.hpp>

#include "drivers/driver_catalog.h"
#include "engine/loop/model.h"

#include <chrono>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "drivers/glove/serial/serial_glove.h"
#include "drivers/glove/sim/experiments/tracking.h"
#include "engine/app/subcommand.h"
#include "engine/calibrate/hand_calibrator.h"
#include "engine/core/error.h"
#include "engine/hand/calibration.h"
#include "engine/scene/scene.h"

namespace hapticd {
namespace {

// Reads frames for `seconds` from a real glove and feeds them to the calibrator (each frame one tick,
// dt from the glove's clock).
void feed_for(glove::GloveDriver& g, calibrate::HandCalibrator& cal, double seconds) {
  using clock = std::chrono::steady_clock;
  const auto end = clock::now() + std::chrono::duration<double>(seconds);
  std::array<GloveFrame, 16> frames{};
  while (clock::now() < end) {
    const int n = g.read(frames.data(), static_cast<int>(frames.size()));
    for (int i = 0; i < n; ++i) cal.add(frames[static_cast<size_t>(i)]);
    if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void prompt(const std::string& text) {
  std::cerr << "\n" << text << "\n  press Enter when ready… " << std::flush;
  std::string line;
  std::getline(std::cin, line);
}

// The scene's own tick (its filter and parameters, joint heading) runs every frame of the session.
hand::HandCalibration calibrate_serial(const scene::SceneSpec& spec, loop::Model model) {
  glove::SerialGlove g(glove::parse_serial_spec(spec.glove.driver.argument));
  g.start();
  if (const auto r = g.sensor_ranges()) model.fusion.ranges = *r;  // decode with the glove's reported ranges
  const hand::HandModel nominal = model.hand;
  const int sensor_count = model.fusion.sensor_count;
  calibrate::HandCalibrator cal(std::move(model));
  prompt("Step 1–2: lay the hand flat on a table, fingers together and straight, thumb alongside. Keep it still.");
  feed_for(g, cal, 0.3);
  cal.begin_still();
  feed_for(g, cal, 1.5);
  cal.end_still();        // throws if the hand moved: run again
  feed_for(g, cal, 2.0);  // filters converge with the bias removed
  cal.begin_zero();
  feed_for(g, cal, 1.0);
  cal.end_zero();
  std::cerr << "  gyroscope bias and zero pose done.\n";
  bool mags_calibrated = true;
  for (int i = 0; i < sensor_count; ++i) {
    const fusion::SensorCalibration& c = cal.fusion_model().sensors[static_cast<size_t>(i)].calibration;
    mags_calibrated = mags_calibrated && (c.mag_in_place || c.mag_field_uT > 0.0);
  }
  if (!mags_calibrated) {
    std::cerr << "  step 1b (gyroscope scale) skipped: it needs the glove's magnetometers calibrated, and this "
                 "command has no glove calibration yet.\n";
  } else {
    prompt(
        "Step 1b (gyroscope scale): keeping the hand flat and rigid, turn it slowly in every direction — "
        "roll, pitch and yaw — for 20 s, away from metal.");
    cal.begin_rotate();
    feed_for(g, cal, 20.0);
    const std::vector<std::string> refused = cal.end_rotate();
    for (const std::string& r : refused) std::cerr << "  gyroscope scale kept for " << r << "\n";
    if (refused.empty()) std::cerr << "  gyroscope scale fitted for every sensor.\n";
  }
  const int fingers = nominal.layout.count >= 11 ? kNumFingers : 2;
  for (int f = 1; f < fingers; ++f) {
    prompt("Step 3: touch the tip of the thumb to the tip of the " + std::string(kFingerNames[static_cast<size_t>(f)]) +
           " and, keeping them together without pressing, slowly change the posture for 5 s.");
    cal.begin_pinch(static_cast<Finger>(f));
    feed_for(g, cal, 5.0);
    cal.end_pinch();
  }
  g.stop();
  const hand::LinkLengthResult fit = cal.fit_links();
  std::cerr << (fit.ok ? "  link lengths fitted" : "  link lengths kept: " + fit.reason) << "\n";
  return cal.result();
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto scene_path = std::make_shared<std::string>();
  auto out_path = std::make_shared<std::string>();
  CLI::App* cmd =
      app.add_subcommand("calibrate", "Calibrate the hand (gyro bias, zero pose, link lengths) and write CAL.json");
  cmd->add_option("SCENE", *scene_path, "scene file")->required();
  cmd->add_option("--out", *out_path, "calibration file to write (JSON)")->required();
  cmd->callback([scene_path, out_path] {
    try {
      const scene::SceneSpec spec = scene::load_scene(*scene_path, {.drivers = &drivers::catalog()});
      // the scene compiled as `run` compiles it, without its calibration file (this writes a new one)
      scene::SceneSpec uncalibrated = spec;
      uncalibrated.hand.calibration_file.clear();
      loop::Model model = loop::compile(uncalibrated);
      hand::HandCalibration cal;
      if (spec.glove.driver.kind == "sim") {
        const auto seed =
            static_cast<uint64_t>(spec.glove.options.integer("seed", static_cast<int64_t>(spec.loop.seed)));
        hand::LinkLengthResult fit;
        cal = experiments::calibrate_simulated(model, seed, &fit);
        std::cerr << "simulated glove: scripted calibration; link lengths "
                  << (fit.ok ? "fitted (condition " + std::to_string(fit.condition_number) + ")"
                             : "kept: " + fit.reason)
                  << "\n";
      } else if (spec.glove.driver.kind == "serial") {
        cal = calibrate_serial(spec, std::move(model));
      } else {
        throw InputError("calibrate needs a live glove (sim or serial), the scene has '" + spec.glove.driver.text +
                         "'");
      }
      hand::write_calibration_json(*out_path, cal);
      std::cout << "wrote " << *out_path << "\n";
    } catch (const scene::SceneError& e) {
      for (const auto& d : e.diagnostics()) std::cerr << d.str() << "\n";
      throw CLI::RuntimeError(kExitBadInput);
    } catch (const InputError& e) {
      std::cerr << "hapticd calibrate: " << e.what() << "\n";
      throw CLI::RuntimeError(kExitBadInput);
    } catch (const std::exception&) {
      throw CLI::RuntimeError(app::report_current_exception("hapticd calibrate"));
    }
  });
}

}  // namespace hapticd
