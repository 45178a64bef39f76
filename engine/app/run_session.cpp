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

// One hand of the run: its scene view, drivers (with their simulated rig), raw glove log and recorder.
// A scene has one or two (scene `hands:`); --glove and --device set the first one's drivers.
struct HandSession {
  scene::SceneSpec spec;  // this hand as a one-hand scene (scene::one_hand)
  loop::Model* model = nullptr;
  rig::SimRig sim_rig;
  std::unique_ptr<glove::GloveDriver> glove;
  glove::RecordingGlove* glove_recorder = nullptr;
  std::unique_ptr<device::DeviceDriver> devices;
  std::string record_dir;  // empty: not recorded
  std::unique_ptr<record::Recorder> recorder;
  std::vector<loop::TickSink*> sinks;
  std::string glove_text = "none";
  std::vector<std::string> device_texts;
};

// The hand's glove and devices. A spec given on the command line (first hand only) must exist; one from
// the scene that is not built yet is reported and the run goes on without it (so scenes written for
// later drivers still run).
void make_hand_drivers(const RunRequest& a, HandSession& h, const loop::Data& d, bool first, RunReport& rep) {
  const DriverContext ctx{h.spec, *h.model, d, h.sim_rig};
  const scene::SceneSpec& spec = h.spec;
  {
    const bool from_cli = first && !a.glove.empty();
    const scene::DriverSpec gs =
        from_cli ? parse_driver_spec(a.glove, DriverRole::kGlove, "--glove") : spec.glove.driver;
    try {
      h.glove = make_glove(gs, ctx);
      h.glove_text = h.glove ? h.glove->describe() : "none";
    } catch (const NotBuiltYet& e) {
      if (from_cli) throw;
      rep.notes.push_back(std::string(e.what()) + ": running without a glove");
      if (first) rep.glove_not_built = gs.text;
    }
  }
  // One driver for all the hand's devices: --device, or the driver the hand's devices share.
  if (first && !a.device.empty() && spec.devices.empty())
    throw InputError("--device " + a.device + ": the scene has no fingertip devices (devices:)");
  if (spec.devices.empty()) return;
  const bool from_cli = first && !a.device.empty();
  scene::DriverSpec ds = spec.devices.front().driver;
  if (from_cli) {
    ds = parse_driver_spec(a.device, DriverRole::kDevice, "--device");
  } else {
    for (const scene::DeviceSpec& dev : spec.devices)
      if (dev.driver.text != ds.text)
        throw InputError(dev.driver.where,
                         "key 'driver': every device of a hand shares one driver (one servo "
                         "board), got '" +
                             dev.driver.text + "' and '" + ds.text + "'");
  }
  try {
    h.devices = make_devices(ds, ctx);
    if (h.devices) h.device_texts.push_back(h.devices->describe());
  } catch (const NotBuiltYet& e) {
    if (from_cli) throw;
    rep.notes.push_back(std::string(e.what()) + ": running without devices");
    if (first) rep.devices_not_built.push_back(ds.text);
  }
}

// The hand's recorder (with the simulated glove's ground truth beside ticks.*, one row per tick).
void make_hand_recorder(const RunRequest& a, HandSession& h, const RunReport& rep) {
  const loop::Model& m = *h.model;
  record::RunInfo info;
  info.start_time_utc = record::utc_now_iso8601();
  info.command_line = a.command_line;
  info.glove = h.glove_text;
  info.devices = h.device_texts;
  info.stages = rep.stages;
  std::vector<record::SideLogSpec> side_logs;
  if (h.glove && h.sim_rig.glove() != nullptr) {
    record::SideLogSpec truth{"truth", {}};
    for (const glove::sim::TruthColumn& c : h.sim_rig.truth_columns())
      truth.columns.push_back({c.name, c.unit, c.description});
    side_logs.push_back(std::move(truth));
  }
  h.recorder = std::make_unique<record::Recorder>(m, h.record_dir, info, std::size_t{1} << 14, side_logs);
  if (record::SideLog* truth = h.recorder->side_log("truth")) h.sim_rig.record_truth(truth, m.loop.rate_hz);
  h.sinks.push_back(h.recorder.get());
}

// Shut-down of one hand after its devices stopped: the glove stopped, the recording flushed; what was
// written goes to the report's notes.
void finish_hand(HandSession& h, const loop::RunResult& r, RunReport& rep, bool first) {
  if (h.glove) h.glove->stop();
  if (h.glove_recorder) {
    std::string note = "glove log " + h.glove_recorder->file().string() + ": " +
                       std::to_string(h.glove_recorder->records_written()) + " records";
    if (h.glove_recorder->records_dropped() != 0)
      note += ", " + std::to_string(h.glove_recorder->records_dropped()) + " dropped (writer too slow)";
    if (!h.glove_recorder->error().empty()) note += ", write error: " + h.glove_recorder->error();
    rep.notes.push_back(note);
  }
  if (!h.recorder) return;
  h.recorder->finish(r);
  if (first) {
    rep.rows_written = h.recorder->rows_written();
    rep.rows_dropped = h.recorder->rows_dropped();
  } else {
    rep.notes.push_back(std::string(publish::hand_id(h.spec.hand.side)) + " hand's recording " + h.record_dir + ": " +
                        std::to_string(h.recorder->rows_written()) + " rows, " +
                        std::to_string(h.recorder->rows_dropped()) + " dropped");
  }
  if (const record::SideLog* truth = h.recorder->side_log("truth")) {
    std::string note = "truth log " + (std::filesystem::path(h.record_dir) / "truth.bin").string() + ": " +
                       std::to_string(truth->rows_written()) + " rows of the simulated glove's ground truth";
    if (truth->rows_dropped() != 0) note += ", " + std::to_string(truth->rows_dropped()) + " dropped (writer too slow)";
    rep.notes.push_back(note);
  }
}

}  // namespace

RunOutcome run_scene(const RunRequest& a) {
  // ---- scene → one Model per hand (bad input: exit 2)
  const scene::SceneSpec spec = scene::load_scene(a.scene, {.drivers = &drivers::catalog()});
  loop::CompileOptions co;
  co.duration_s = a.duration_s;
  co.seed = a.seed;
  co.clock = a.clock;
  RunOutcome out;
  std::vector<std::unique_ptr<HandSession>> hands;
  for (int i = 0; i < spec.hand_count(); ++i) {
    auto h = std::make_unique<HandSession>();
    h->spec = scene::one_hand(spec, i);
    loop::Model compiled = loop::compile(h->spec, co);
    apply_sensor_calibration(h->spec, compiled);
    // the --rt-* flags replace the scene's loop.realtime keys one by one (CLI11 checked their ranges)
    loop::RealtimeOptions& rt = compiled.loop.realtime;
    if (a.rt_priority) rt.priority = *a.rt_priority;
    if (a.lock_memory) rt.lock_memory = *a.lock_memory;
    if (a.cpu) rt.cpu = *a.cpu;
    if (a.stack_kib) rt.stack_kib = *a.stack_kib;
    auto model = std::make_unique<loop::Model>(std::move(compiled));
    h->model = model.get();
    if (i == 0) {
      out.model = std::move(model);
    } else {
      out.more_models.push_back(std::move(model));
    }
    hands.push_back(std::move(h));
  }
  const loop::Model& m = *out.model;
  if (m.loop.clock == loop::ClockKind::kOffline && m.ticks == 0)
    throw InputError(a.scene + ": an offline run needs a duration (loop.duration_s in the scene, or --duration)");
  // a bad recording path is bad input, refused before any driver starts. The first hand records into the
  // directory, a second one into its subdirectory named by side (a run directory of its own).
  const std::string record_dir = !a.record.empty() ? a.record : spec.outputs.record_dir;
  if (!record_dir.empty()) {
    record::prepare_record_dir(record_dir, a.record.empty() ? a.scene + ": outputs.record" : "--record");
    for (size_t i = 0; i < hands.size(); ++i)
      hands[i]->record_dir =
          i == 0 ? record_dir
                 : (std::filesystem::path(record_dir) / publish::hand_id(hands[i]->spec.hand.side)).string();
    for (size_t i = 1; i < hands.size(); ++i) record::prepare_record_dir(hands[i]->record_dir, "--record");
  }

  // ---- drivers, before the run; the Data first: drivers may read d.t_s (the loop's clock)
  std::vector<const loop::Model*> models;
  for (const auto& h : hands) models.push_back(h->model);
  std::vector<loop::Data> data = loop::make_data(models);
  RunReport& rep = out.report;
  for (size_t i = 0; i < hands.size(); ++i) make_hand_drivers(a, *hands[i], data[i], i == 0, rep);
  rep.glove = hands[0]->glove_text;
  rep.devices = hands[0]->device_texts;
  for (size_t i = 1; i < hands.size(); ++i) {
    const HandSession& h = *hands[i];
    rep.notes.push_back(std::string(publish::hand_id(h.spec.hand.side)) + " hand: glove " + h.glove_text +
                        ", devices " + (h.device_texts.empty() ? std::string("none") : h.device_texts.front()));
  }

  // ---- the raw glove stream goes to <hand's record dir>/glove.raw (drivers/glove/README.md): the wrapper
  // copies each frame the loop takes into a lock-free ring; its writer thread does the file I/O.
  for (const auto& h : hands) {
    if (!h->glove || h->record_dir.empty()) continue;
    auto rec =
        std::make_unique<glove::RecordingGlove>(std::move(h->glove), std::filesystem::path(h->record_dir) / "glove.raw",
                                                m.loop.rate_hz, m.loop.clock == loop::ClockKind::kOffline);
    h->glove_recorder = rec.get();
    h->glove = std::move(rec);
  }

  // ---- start (runtime failures: exit 1)
  for (const auto& h : hands) {
    if (h->glove) h->glove->start();
    // the glove's reported ranges replace the default count scales at start
    if (const auto ranges = h->glove ? h->glove->sensor_ranges() : std::nullopt) h->model->fusion.ranges = *ranges;
    if (h->devices) h->devices->start();
  }

  rep.record_dir = record_dir;
  publish::PublishConfig dds_config = publish::publish_config_from_scene(spec);
  if (a.dds) dds_config.enabled = true;
  if (a.dds_domain) dds_config.domain_id = *a.dds_domain;
  dds_config.ros_on_wall_clock = m.loop.clock == loop::ClockKind::kRealtime;  // offline: scene time
  if (dds_config.enabled) {
    rep.dds = "domain " + std::to_string(dds_config.domain_id < 0 ? 0 : dds_config.domain_id) + ", hand_state " +
              std::to_string(static_cast<int>(dds_config.hand_state_hz)) + " Hz, ROS topics " +
              std::to_string(static_cast<int>(dds_config.ros_hz)) + " Hz" +
              (dds_config.ros_on_wall_clock ? " (wall clock)" : " (scene time)");
  }
  const loop::Pipeline pipeline = loop::default_pipeline();
  rep.stages = stage_statuses(pipeline, rep);
  for (const auto& h : hands)
    if (!h->record_dir.empty()) make_hand_recorder(a, *h, rep);

  // ---- DDS (scene outputs.dds, or --dds): every hand's state out (keyed by hand), commands in
  std::unique_ptr<publish::DdsSink> dds;
  if (dds_config.enabled) {
    dds = std::make_unique<publish::DdsSink>(m, dds_config, publish::validation_from_scene(spec));
    dds->start();
    for (const auto& h : hands) h->sinks.push_back(dds.get());
  }

  loop::reset_stop_flag();
  loop::install_stop_handlers();
  loop::RunOptions ro;
  ro.stop = &loop::g_stop_signal;
  ro.parallel_hands = !a.serial_hands && loop::parallel_hands_by_default(m.loop.clock);
  if (dds) ro.commands = dds->commands();
  Progress progress;
  progress.rate_hz = m.loop.rate_hz;
  if (m.loop.clock == loop::ClockKind::kOffline && a.show_progress) {
    ro.progress = [&progress](std::uint64_t done, std::uint64_t total) { progress(done, total); };
    ro.progress_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(m.loop.rate_hz / 10.0));
  }
  if (m.ticks == 0) std::cerr << "hapticd run: running until SIGINT or SIGTERM\n";

  std::vector<loop::Drivers> drivers(hands.size());
  std::vector<loop::HandRun> runs;
  for (size_t i = 0; i < hands.size(); ++i) {
    drivers[i].glove = hands[i]->glove.get();
    if (hands[i]->devices) drivers[i].devices.push_back(hands[i]->devices.get());
    runs.push_back({hands[i]->model, &data[i], &drivers[i], hands[i]->sinks});
  }
  loop::Runner runner(m);
  out.result = runner.run(runs, pipeline, ro);
  const loop::RunResult& r = out.result;
  if (progress.shown) std::fprintf(stderr, "\r%60s\r", "");

  // ---- shut down: devices to neutral, DDS liveliness lost, recordings flushed
  for (const auto& h : hands) {
    h->sim_rig.record_truth(nullptr, 0.0);  // the recorder's truth log is not fed after the run
    if (h->devices) h->devices->stop();     // stop() sends neutral first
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
  for (size_t i = 0; i < hands.size(); ++i) finish_hand(*hands[i], r, rep, i == 0);
  if (hands[0]->recorder && spec.outputs.plots)
    out.plots = record::plot_run(record_dir, std::string(record_dir) + "/plots");
  return out;
}

}  // namespace hapticd::app
