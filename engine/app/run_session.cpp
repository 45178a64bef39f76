#include "engine/app/run_session.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "drivers/driver_catalog.h"
#include "drivers/glove/replay/recording_glove.h"
#include "engine/app/drivers.h"
#include "engine/core/error.h"
#include "engine/fusion/calibration.h"
#include "engine/loop/stop_signal.h"
#include "engine/publish/dds_sink.h"
#include "engine/record/recorder.h"
#include "engine/scene/scene.h"

namespace hapticd::app {

namespace {

// Offline progress on stderr when it is a terminal: after 2 s of wall time, then every 0.25 s.
struct Progress {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last = start;
  double rate_hz = 1000.0;
  bool shown = false;
  void operator()(std::uint64_t done, std::uint64_t total) {
    const auto now = std::chrono::steady_clock::now();
    if (now - start < std::chrono::seconds(2) || now - last < std::chrono::milliseconds(250)) return;
    last = now;
    shown = true;
    std::fprintf(stderr, "\r  offline: %5.1f %%  (%.1f / %.1f s scene time)",
                 100.0 * static_cast<double>(done) / static_cast<double>(total), static_cast<double>(done) / rate_hz,
                 static_cast<double>(total) / rate_hz);
    std::fflush(stderr);
  }
};

// The glove's sensor calibration `hapticd calibrate --out CAL.json` wrote beside the hand's
// (CAL.sensors.json, engine/calibrate/README.md): magnetometer hard and soft iron and axes, gyroscope
// bias and scale, accelerometer; it replaces the glove's uncalibrated sensors when it exists.
void apply_sensor_calibration(const scene::SceneSpec& spec, loop::Model& m) {
  if (spec.hand.calibration_file.empty()) return;
  const std::string path = fusion::sensor_calibration_path(spec.hand.calibration_file);
  if (!std::filesystem::exists(path)) return;
  const fusion::GloveCalibration c = fusion::load_calibration(path);
  if (static_cast<int>(c.sensors.size()) != m.fusion.sensor_count)
    throw InputError(path + ": " + std::to_string(c.sensors.size()) + " sensors, the scene's glove has " +
                     std::to_string(m.fusion.sensor_count));
  for (size_t i = 0; i < c.sensors.size(); ++i) m.fusion.sensors[i].calibration = c.sensors[i];
}

}  // namespace

RunOutcome run_scene(const RunRequest& a) {
  // ---- scene → Model (bad input: exit 2)
  const scene::SceneSpec spec = scene::load_scene(a.scene, {.drivers = &drivers::catalog()});
  loop::CompileOptions co;
  co.duration_s = a.duration_s;
  co.seed = a.seed;
  co.clock = a.clock;
  RunOutcome out;
  loop::Model* decode_model = nullptr;  // the glove's reported ranges replace the default count scales at start
  {
    loop::Model compiled = loop::compile(spec, co);
    apply_sensor_calibration(spec, compiled);
    // the --rt-* flags replace the scene's loop.realtime keys one by one (CLI11 checked their ranges)
    loop::RealtimeOptions& rt = compiled.loop.realtime;
    if (a.rt_priority) rt.priority = *a.rt_priority;
    if (a.lock_memory) rt.lock_memory = *a.lock_memory;
    if (a.cpu) rt.cpu = *a.cpu;
    if (a.stack_kib) rt.stack_kib = *a.stack_kib;
    auto model = std::make_unique<loop::Model>(std::move(compiled));
    decode_model = model.get();
    out.model = std::move(model);
  }
  const loop::Model& m = *out.model;
  if (m.loop.clock == loop::ClockKind::kOffline && m.ticks == 0)
    throw InputError(a.scene + ": an offline run needs a duration (loop.duration_s in the scene, or --duration)");
  // a bad recording path is bad input, refused before any driver starts
  if (!a.record.empty()) record::prepare_record_dir(a.record, "--record");
  if (a.record.empty() && !spec.outputs.record_dir.empty())
    record::prepare_record_dir(spec.outputs.record_dir, a.scene + ": outputs.record");

  // ---- drivers. A spec given on the command line must exist; one from the scene that is not built yet
  // is reported and the run goes on without it (so scenes written for later drivers still run).
  loop::Data d = loop::make_data(m);  // before the drivers: they may read d.t_s (the loop's clock)
  rig::SimRig sim_rig;                // before the drivers: the simulated ones are its parts
  const DriverContext ctx{spec, m, d, sim_rig};
  RunReport& rep = out.report;
  std::unique_ptr<glove::GloveDriver> glove;
  {
    const bool from_cli = !a.glove.empty();
    const scene::DriverSpec gs =
        from_cli ? parse_driver_spec(a.glove, DriverRole::kGlove, "--glove") : spec.glove.driver;
    try {
      glove = make_glove(gs, ctx);
      rep.glove = glove ? glove->describe() : "none";
    } catch (const NotBuiltYet& e) {
      if (from_cli) throw;
      rep.glove = "none";
      rep.notes.push_back(std::string(e.what()) + ": running without a glove");
      rep.glove_not_built = gs.text;
    }
  }
  // One driver for all the scene's devices: --device, or the driver the scene's devices share.
  std::unique_ptr<device::DeviceDriver> devices;
  if (!a.device.empty() && spec.devices.empty())
    throw InputError("--device " + a.device + ": the scene has no fingertip devices (devices:)");
  if (!spec.devices.empty()) {
    const bool from_cli = !a.device.empty();
    scene::DriverSpec ds = spec.devices.front().driver;
    if (from_cli) {
      ds = parse_driver_spec(a.device, DriverRole::kDevice, "--device");
    } else {
      for (const scene::DeviceSpec& dev : spec.devices)
        if (dev.driver.text != ds.text)
          throw InputError(dev.driver.where, "key 'driver': every device shares one driver (one servo board), got '" +
                                                 dev.driver.text + "' and '" + ds.text + "'");
    }
    try {
      devices = make_devices(ds, ctx);
      if (devices) rep.devices.push_back(devices->describe());
    } catch (const NotBuiltYet& e) {
      if (from_cli) throw;
      rep.notes.push_back(std::string(e.what()) + ": running without devices");
      rep.devices_not_built.push_back(ds.text);
    }
  }

  // ---- the raw glove stream goes to RECORD_DIR/glove.raw (drivers/glove/README.md): the wrapper copies
  // each frame the loop takes into a lock-free ring; its writer thread does the file I/O.
  glove::RecordingGlove* glove_recorder = nullptr;
  if (const std::string dir = !a.record.empty() ? a.record : spec.outputs.record_dir; glove && !dir.empty()) {
    auto rec = std::make_unique<glove::RecordingGlove>(std::move(glove), std::filesystem::path(dir) / "glove.raw",
                                                       m.loop.rate_hz, m.loop.clock == loop::ClockKind::kOffline);
    glove_recorder = rec.get();
    glove = std::move(rec);
  }

  // ---- start (runtime failures: exit 1)
  if (glove) glove->start();
  if (const auto ranges = glove ? glove->sensor_ranges() : std::nullopt) decode_model->fusion.ranges = *ranges;
  if (devices) devices->start();
  loop::Drivers drv;
  drv.glove = glove.get();
  if (devices) drv.devices.push_back(devices.get());

  const std::string record_dir = !a.record.empty() ? a.record : spec.outputs.record_dir;
  rep.record_dir = record_dir;
  publish::PublishConfig dds_config = publish::publish_config_from_scene(spec);
  if (a.dds) dds_config.enabled = true;
  if (a.dds_domain) dds_config.domain_id = *a.dds_domain;
  dds_config.ros_on_wall_clock = m.loop.clock == loop::ClockKind::kRealtime;  // offline: scene time
  if (dds_config.enabled)
    rep.dds = "domain " + std::to_string(dds_config.domain_id < 0 ? 0 : dds_config.domain_id) + ", hand_state " +
              std::to_string(static_cast<int>(dds_config.hand_state_hz)) + " Hz, ROS topics " +
              std::to_string(static_cast<int>(dds_config.ros_hz)) + " Hz" +
              (dds_config.ros_on_wall_clock ? " (wall clock)" : " (scene time)");
  const loop::Pipeline pipeline = loop::default_pipeline();
  rep.stages = stage_statuses(pipeline, rep);

  std::unique_ptr<record::Recorder> recorder;
  if (!record_dir.empty()) {
    record::RunInfo info;
    info.start_time_utc = record::utc_now_iso8601();
    info.command_line = a.command_line;
    info.glove = rep.glove;
    info.devices = rep.devices;
    info.stages = rep.stages;
    // the simulated glove's ground truth: truth.bin/.csv beside ticks.*, one row per tick, fed by the rig
    std::vector<record::SideLogSpec> side_logs;
    if (glove && sim_rig.glove() != nullptr) {
      record::SideLogSpec truth{"truth", {}};
      for (const glove::sim::TruthColumn& c : sim_rig.truth_columns())
        truth.columns.push_back({c.name, c.unit, c.description});
      side_logs.push_back(std::move(truth));
    }
    recorder = std::make_unique<record::Recorder>(m, record_dir, info, std::size_t{1} << 14, side_logs);
    if (record::SideLog* truth = recorder->side_log("truth")) sim_rig.record_truth(truth, m.loop.rate_hz);
  }
  std::vector<loop::TickSink*> sinks;
  if (recorder) sinks.push_back(recorder.get());

  // ---- DDS (scene outputs.dds, or --dds): state out, commands in
  std::unique_ptr<publish::DdsSink> dds;
  if (dds_config.enabled) {
    dds = std::make_unique<publish::DdsSink>(m, dds_config, publish::validation_from_scene(spec));
    dds->start();
    sinks.push_back(dds.get());
  }

  loop::reset_stop_flag();
  loop::install_stop_handlers();
  loop::RunOptions ro;
  ro.stop = &loop::g_stop_signal;
  if (dds) ro.commands = dds->commands();
  Progress progress;
  progress.rate_hz = m.loop.rate_hz;
  if (m.loop.clock == loop::ClockKind::kOffline && a.show_progress) {
    ro.progress = [&progress](std::uint64_t done, std::uint64_t total) { progress(done, total); };
    ro.progress_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(m.loop.rate_hz / 10.0));
  }
  if (m.ticks == 0) std::cerr << "hapticd run: running until SIGINT or SIGTERM\n";

  loop::Runner runner(m);
  out.result = runner.run(d, pipeline, drv, sinks, ro);
  sim_rig.record_truth(nullptr, 0.0);  // the recorder's truth log is not fed after the run
  const loop::RunResult& r = out.result;
  if (progress.shown) std::fprintf(stderr, "\r%60s\r", "");

  // ---- shut down: devices to neutral (stop() sends neutral first), flush the recording
  if (devices) devices->stop();
  if (glove) glove->stop();
  if (glove_recorder) {
    std::string note = "glove log " + glove_recorder->file().string() + ": " +
                       std::to_string(glove_recorder->records_written()) + " records";
    if (glove_recorder->records_dropped() != 0)
      note += ", " + std::to_string(glove_recorder->records_dropped()) + " dropped (writer too slow)";
    if (!glove_recorder->error().empty()) note += ", write error: " + glove_recorder->error();
    rep.notes.push_back(note);
  }
  if (dds) {
    dds->stop();  // clients see the server's liveliness lost
    const publish::PublisherStats ps = dds->stats();
    rep.dds_samples = ps.hand_samples;
    rep.dds_events = ps.events_sent;
    rep.dds_events_dropped = ps.events_dropped;
    rep.dds_commands = ps.commands_received - ps.commands_duplicate;
    rep.dds_rejected = ps.commands_rejected;
    rep.dds_resends = ps.commands_duplicate;
  }
  if (recorder) {
    recorder->finish(r);
    rep.rows_written = recorder->rows_written();
    rep.rows_dropped = recorder->rows_dropped();
    if (const record::SideLog* truth = recorder->side_log("truth")) {
      std::string note = "truth log " + (std::filesystem::path(record_dir) / "truth.bin").string() + ": " +
                         std::to_string(truth->rows_written()) + " rows of the simulated glove's ground truth";
      if (truth->rows_dropped() != 0)
        note += ", " + std::to_string(truth->rows_dropped()) + " dropped (writer too slow)";
      rep.notes.push_back(note);
    }
  }
  if (recorder && spec.outputs.plots) out.plots = record::plot_run(record_dir, std::string(record_dir) + "/plots");
  return out;
}

}  // namespace hapticd::app
