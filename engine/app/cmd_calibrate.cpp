// hapticd calibrate SCENE --out CAL.json: the paper's three calibration steps for the scene's hand and
// glove, plus a gyroscope-scale step (the flat hand turned about all axes). Simulated glove: scripted
// (flat and still, zero pose, turning, thumb–finger pinches with the fingers moving). Serial glove:
// guided prompts on the terminal. Writes the calibration JSON (engine/hand/README.md) that `run` loads
// through the scene's hand.calibration (mounts, lengths, and the gyroscope bias and scale).
#include <CLI/CLI.hpp>

#include "drivers/driver_catalog.h"
#include "engine/loop/model.h"

#include <array>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "drivers/glove/replay/glove_log.h"
#include "drivers/glove/serial/serial_glove.h"
#include "drivers/glove/sim/experiments/tracking.h"
#include "engine/app/drivers.h"
#include "engine/app/subcommand.h"
#include "engine/calibrate/hand_calibrator.h"
#include "engine/calibrate/routine.h"
#include "engine/core/error.h"
#include "engine/fusion/calibration.h"
#include "engine/hand/calibration.h"
#include "engine/publish/snapshot.h"
#include "engine/scene/scene.h"

namespace hapticd {
namespace {

// What each step asks of the user (engine/calibrate/README.md), shown when the routine reaches it.
const char* step_prompt(calibrate::RoutineStep s) {
  switch (s) {
    case calibrate::RoutineStep::kStill:
      return "1. Lay the hand flat on a table, fingers together and straight, thumb alongside; keep it still.";
    case calibrate::RoutineStep::kWaitTurn:
      return "2. Lift the flat, rigid hand and turn it slowly in figure-eights about every axis (roll, pitch, yaw) "
             "for about 20 s, away from metal; then lay it flat on the table again.";
    case calibrate::RoutineStep::kSettle:
      return "3. Lay the hand flat on the table again, fingers together and straight; keep it still.";
    case calibrate::RoutineStep::kPinch:
      return "4. Touch the thumb tip to each finger tip in turn (index, middle, ring, little) and, keeping them "
             "together without pressing, slowly change the posture, about 3 s each.";
    default:
      return nullptr;
  }
}

void print_messages(calibrate::CalibrationRoutine& r) {
  for (const std::string& line : r.take_messages()) std::cerr << line << "\n";
}

// The routine over a live glove: every frame is read and fed (glove clock), the steps are found from the
// data; a progress line on stderr. Gives up after timeout_s of glove time.
hand::LinkLengthResult run_live(glove::GloveDriver& g, calibrate::CalibrationRoutine& routine, double timeout_s) {
  std::array<GloveFrame, 64> frames{};
  calibrate::RoutineStep shown = calibrate::RoutineStep::kDone;
  double last_progress_s = -1.0;
  const auto wall0 = std::chrono::steady_clock::now();
  while (!routine.done()) {
    const int n = g.read(frames.data(), static_cast<int>(frames.size()));
    for (int i = 0; i < n; ++i) routine.add(frames[static_cast<size_t>(i)]);
    print_messages(routine);
    if (routine.step() != shown) {
      shown = routine.step();
      if (const char* p = step_prompt(shown)) std::cerr << "\n" << p << "\n";
    }
    if (routine.t_s() - last_progress_s >= 0.5) {
      last_progress_s = routine.t_s();
      std::cerr << "  [" << calibrate::routine_step_name(routine.step()) << "] t = " << static_cast<int>(routine.t_s())
                << " s, " << static_cast<int>(routine.frame_rate_hz()) << " frames/s";
      if (routine.step() == calibrate::RoutineStep::kPinch)
        for (int f = 1; f < kNumFingers; ++f)
          std::cerr << ", " << kFingerNames[static_cast<size_t>(f)] << " "
                    << static_cast<int>(routine.pinch_seconds(static_cast<Finger>(f))) << " s";
      std::cerr << "   \r" << std::flush;
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (wall_s > timeout_s) break;
    if (n == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::cerr << "\n";
  return routine.finish();
}

// The routine over a recording (glove.raw, or a recording folder holding one): the same steps.
hand::LinkLengthResult run_recorded(const glove::GloveLog& log, calibrate::CalibrationRoutine& routine) {
  for (const glove::GloveLogRecord& r : log.records) {
    if (r.kind != glove::GloveLogKind::kFrame) continue;
    routine.add(r.frame);
    print_messages(routine);
    if (routine.done()) break;
  }
  print_messages(routine);
  return routine.finish();
}

hand::HandCalibration finish_routine(calibrate::CalibrationRoutine& routine, calibrate::HandCalibrator& cal,
                                     const hand::LinkLengthResult& fit, int sensor_count,
                                     fusion::GloveCalibration* sensors);

// The scene's own tick (its filter and parameters, joint heading) runs every frame of the session.
hand::HandCalibration calibrate_with_routine(const scene::DriverSpec& glove, loop::Model model,
                                             fusion::GloveCalibration* sensors) {
  const int sensor_count = model.fusion.sensor_count;
  hand::LinkLengthResult fit;
  if (glove.kind == "serial") {
    glove::SerialGlove g(glove::parse_serial_spec(glove.argument));
    g.start();  // identifies the glove and sets the scene's ranges (or throws, naming both)
    if (const auto r = g.sensor_ranges()) model.fusion.ranges = *r;  // decode with the glove's ranges
    calibrate::HandCalibrator cal(std::move(model));
    calibrate::CalibrationRoutine routine(cal);
    fit = run_live(g, routine, 600.0);
    g.stop();
    return finish_routine(routine, cal, fit, sensor_count, sensors);
  }
  const std::filesystem::path file = std::filesystem::is_directory(glove.argument)
                                         ? std::filesystem::path(glove.argument) / "glove.raw"
                                         : std::filesystem::path(glove.argument);
  const glove::GloveLog log = glove::read_glove_log(file);
  model.fusion.ranges = log.ranges.value_or(SensorRanges{});  // version 1 logs: the old fixed scales
  calibrate::HandCalibrator cal(std::move(model));
  calibrate::CalibrationRoutine routine(cal);
  fit = run_recorded(log, routine);
  return finish_routine(routine, cal, fit, sensor_count, sensors);
}

hand::HandCalibration finish_routine(calibrate::CalibrationRoutine& routine, calibrate::HandCalibrator& cal,
                                     const hand::LinkLengthResult& fit, int sensor_count,
                                     fusion::GloveCalibration* sensors) {
  print_messages(routine);
  std::cerr << (fit.ok ? "  link lengths fitted" : "  link lengths kept: " + fit.reason) << "\n";
  sensors->sensors.clear();
  for (int i = 0; i < sensor_count; ++i)
    sensors->sensors.push_back(cal.fusion_model().sensors[static_cast<size_t>(i)].calibration);
  return cal.result();
}

// The scene's hand on `side` ("": the first) as a one-hand scene; InputError if the scene has none there.
scene::SceneSpec scene_hand(const scene::SceneSpec& spec, const std::string& side) {
  for (int i = 0; i < spec.hand_count(); ++i) {
    scene::SceneSpec one = scene::one_hand(spec, i);
    if (side.empty() || side == publish::hand_id(one.hand.side)) return one;
  }
  throw InputError(spec.file + ": --hand " + side + ": the scene has no " + side + " hand");
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto scene_path = std::make_shared<std::string>();
  auto out_path = std::make_shared<std::string>();
  auto glove_text = std::make_shared<std::string>();
  auto hand_side = std::make_shared<std::string>();
  CLI::App* cmd =
      app.add_subcommand("calibrate", "Calibrate the hand (gyro bias, zero pose, link lengths) and write CAL.json");
  cmd->add_option("SCENE", *scene_path, "scene file")->required();
  cmd->add_option("--out", *out_path, "calibration file to write (JSON); the sensors' go to OUT's .sensors.json")
      ->required();
  cmd->add_option("--glove", *glove_text,
                  "glove instead of the scene's: serial:DEVICE[@BAUD] (live) or replay:FILE (glove.raw, or a "
                  "recording folder): the same routine, from the data");
  cmd->add_option("--hand", *hand_side, "right or left: which hand of a two-hand scene (default: the first)")
      ->check(CLI::IsMember({"right", "left"}));
  cmd->callback([scene_path, out_path, glove_text, hand_side] {
    try {
      const scene::SceneSpec spec =
          scene_hand(scene::load_scene(*scene_path, {.drivers = &drivers::catalog()}), *hand_side);
      // the scene compiled as `run` compiles it, without its calibration file (this writes a new one)
      scene::SceneSpec uncalibrated = spec;
      uncalibrated.hand.calibration_file.clear();
      loop::Model model = loop::compile(uncalibrated);
      hand::HandCalibration cal;
      const scene::DriverSpec glove = glove_text->empty()
                                          ? spec.glove.driver
                                          : app::parse_driver_spec(*glove_text, app::DriverRole::kGlove, "--glove");
      if (glove.kind == "serial" || glove.kind == "replay") {
        fusion::GloveCalibration sensors;
        sensors.glove = glove.text;
        cal = calibrate_with_routine(glove, std::move(model), &sensors);
        const std::string sensors_path = fusion::sensor_calibration_path(*out_path);
        fusion::save_calibration(sensors_path, sensors);
        std::cout << "wrote " << sensors_path << "\n";
      } else if (glove.kind == "sim") {
        const auto seed =
            static_cast<uint64_t>(spec.glove.options.integer("seed", static_cast<int64_t>(spec.loop.seed)));
        hand::LinkLengthResult fit;
        cal = experiments::calibrate_simulated(model, seed, &fit);
        std::cerr << "simulated glove: scripted calibration; link lengths "
                  << (fit.ok ? "fitted (condition " + std::to_string(fit.condition_number) + ")"
                             : "kept: " + fit.reason)
                  << "\n";
      } else {
        throw InputError("calibrate needs a glove (sim, serial or replay), the scene has '" + glove.text + "'");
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
