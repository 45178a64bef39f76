#include "engine/record/recorder.h"

#include <sys/statfs.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <utility>

#include "engine/core/error.h"
#include "engine/core/version.h"
#include "engine/record/hand_geometry.h"
#include "engine/record/log_file.h"

namespace hapticd::record {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw RuntimeFailure("cannot write " + p.string());
}

const char* clock_name(loop::ClockKind c) { return c == loop::ClockKind::kRealtime ? "realtime" : "offline"; }

ordered_json timing_json(const loop::TimingSummary& s) {
  return {{"count", s.count}, {"mean", s.mean_us}, {"p50", s.p50_us},
          {"p99", s.p99_us},  {"max", s.max_us},   {"min", s.min_us}};
}

// the kept event ticks (the first 16) as a JSON array
ordered_json kept(const std::array<std::uint64_t, loop::kMaxWatchdogEvents>& ticks, std::uint64_t total) {
  ordered_json a = ordered_json::array();
  for (std::uint64_t i = 0; i < total && i < ticks.size(); ++i) a.push_back(ticks[i]);
  return a;
}

const char* policy_name(loop::WatchdogPolicy p) { return loop::kWatchdogPolicyNames[static_cast<std::size_t>(p)]; }

ordered_json glove_health_json(const glove::GloveHealth& h) {
  return {{"frames_received", h.frames_received},
          {"frames_dropped", h.frames_dropped},
          {"frames_corrupt", h.frames_corrupt},
          {"bytes_discarded", h.bytes_discarded},
          {"frames_overrun", h.frames_overrun},
          {"reconnects", h.reconnects},
          {"connected", h.connected},
          {"tracking_lost", h.tracking_lost}};
}

ordered_json device_health_json(const device::DeviceHealth& h) {
  return {{"commands_sent", h.commands_sent},
          {"commands_dropped", h.commands_dropped},
          {"write_errors", h.write_errors},
          {"reconnects", h.reconnects},
          {"acks", h.acks},
          {"ack_timeouts", h.ack_timeouts},
          {"rx_corrupt", h.rx_corrupt},
          {"board_watchdog_trips", h.board_watchdog_trips},
          {"connected", h.connected}};
}

// Resolved values: what the run used after defaults and overrides. Deterministic (no times).
ordered_json resolved_json(const loop::Model& m) {
  ordered_json j;
  j["format"] = "hapticd-resolved/1";
  j["scene"] = m.scene_path;
  j["loop"] = {{"rate_hz", m.loop.rate_hz},
               {"clock", clock_name(m.loop.clock)},
               {"duration_s", m.loop.duration_s},
               {"seed", m.loop.seed},
               {"watchdog_misses", m.loop.watchdog_misses},
               {"watchdog_policy", policy_name(m.loop.watchdog_policy)},
               {"watchdog_stable_s", m.loop.watchdog_stable_s},
               {"watchdog_ramp_s", m.loop.watchdog_ramp_s},
               {"watchdog_max_trips", m.loop.watchdog_max_trips},
               {"realtime",
                {{"priority", m.loop.realtime.priority},
                 {"lock_memory", m.loop.realtime.lock_memory},
                 {"cpu", m.loop.realtime.cpu},
                 {"stack_kib", m.loop.realtime.stack_kib}}},
               {"spin_us", m.loop.spin_us},
               {"dt_s", m.dt_s},
               {"period_ns", m.period_ns},
               {"ticks", m.ticks}};
  // each module adds its resolved parameters here
  // the sensor calibration in use (the glove's file beside hand.calibration, else uncalibrated)
  ordered_json sensors = ordered_json::array();
  for (int i = 0; i < m.fusion.sensor_count; ++i) {
    const fusion::SensorCalibration& c = m.fusion.sensors[static_cast<size_t>(i)].calibration;
    const auto v = [](const Vec3& x) { return ordered_json::array({x.x(), x.y(), x.z()}); };
    sensors.push_back({{"gyr_bias_rad_s", v(c.gyr_bias_rad_s)},
                       {"mag_hard_iron_uT", v(c.mag_hard_iron_uT)},
                       {"mag_field_uT", c.mag_field_uT},
                       {"mag_fit_error", c.mag_fit_error},
                       {"mag_in_place", c.mag_in_place}});
  }
  j["sensor_calibration"] = sensors;
  j["glove"] = {{"imu_delay_s", m.fusion.imu_delay_s}};  // how late the IMU's samples are taken to be
  if (m.tracker.enabled) {
    const Quat q(m.tracker.X_TP.linear());
    const Vec3 p = m.tracker.X_TP.translation();
    j["tracker"] = {{"offset_position_m", {p.x(), p.y(), p.z()}},
                    {"offset_orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                    {"latency_s", m.tracker.latency_s},
                    {"tau_s", m.tracker.tau_s},
                    {"timeout_s", m.tracker.timeout_s}};
  }
  // the digits the glove tracks (its middle flexion sensed, as bench tracking scores them): the joint and
  // fingertip error figures of `hapticd plot` against the simulated glove's truth use these
  if (m.hand_tracked) {
    ordered_json tracked = ordered_json::array();
    for (int f = 0; f < kNumFingers; ++f)
      if (m.hand
              .joint_sensed[static_cast<size_t>(hand::joint_index(static_cast<Finger>(f), hand::Dof::kMiddleFlexion))])
        tracked.push_back(std::string(kFingerNames[static_cast<size_t>(f)]));
    j["hand"] = {{"layout", std::string(hand::layout_name(m.hand.layout.id))},
                 {"tracked_digits", tracked},
                 {"side", m.hand.side == HandSide::kLeft ? "left" : "right"},
                 {"geometry", hand_geometry_json(m.hand)}};
  }
  ordered_json cols = ordered_json::array();
  for (const loop::Column& c : m.columns)
    cols.push_back(
        {{"name", c.name}, {"unit", c.unit}, {"log", c.clock == loop::ColumnClock::kSim ? "ticks" : "timing"}});
  j["columns"] = cols;
  return j;
}

}  // namespace

std::string utc_now_iso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void prepare_record_dir(const fs::path& dir, const std::string& option) {
  const std::string where = option + " " + dir.string() + ": ";
  std::error_code ec;
  // the nearest part of the path that exists: it decides where the directories would be made
  const fs::path target = fs::absolute(dir, ec).lexically_normal();
  fs::path existing = target;
  while (!existing.empty() && !fs::exists(existing, ec) && existing != existing.root_path())
    existing = existing.parent_path();
  const fs::file_status st = fs::status(existing, ec);
  if (ec) throw InputError(where + "cannot inspect " + existing.string() + ": " + ec.message());
  if (!fs::is_directory(st))
    throw InputError(where + (existing == target ? std::string("exists and is not a directory")
                                                 : existing.string() + " is not a directory"));
  struct statfs fsinfo {};
  if (::statfs(existing.c_str(), &fsinfo) == 0) {
    // kernel pseudo-filesystems: writes there reach the kernel, not a disk
    static constexpr std::pair<long, const char*> kPseudo[] = {
        {0x9fa0, "/proc (procfs)"}, {0x62656572, "/sys (sysfs)"},
        {0x64626720, "debugfs"},    {0x74726163, "tracefs"},
        {0x27e0eb, "cgroupfs"},     {0x63677270, "cgroup2"},
        {0x73636673, "securityfs"}, {0x1cd1, "devpts"},
        {0x6165676c, "pstore"},     {static_cast<long>(0xcafe4a11), "bpffs"}};
    for (const auto& [magic, name] : kPseudo)
      if (static_cast<long>(fsinfo.f_type) == magic)
        throw InputError(where + "is on " + std::string(name) +
                         ", a kernel pseudo-filesystem, not a place for recordings");
  }
  if (::access(existing.c_str(), W_OK | X_OK) != 0)
    throw InputError(where + "cannot write in " + existing.string() + ": " + std::strerror(errno));
  fs::create_directories(dir, ec);
  if (ec) throw InputError(where + "cannot create the directory: " + ec.message());
}

SideLog::SideLog(const fs::path& dir, const SideLogSpec& spec, double rate_hz, std::size_t ring_rows,
                 bool wait_when_full)
    : name_(spec.name), wait_when_full_(wait_when_full), ring_(ring_rows, spec.columns.size()) {
  writer_ = std::make_unique<LogWriter>(dir / (spec.name + ".bin"), dir / (spec.name + ".csv"),
                                        LogHeader{spec.name, rate_hz, spec.columns});
}

SideLog::~SideLog() = default;

double* SideLog::begin_row() noexcept {
  double* row = ring_.try_begin_push();
  if (row != nullptr) return row;
  if (!wait_when_full_) {
    rows_dropped_.fetch_add(1, std::memory_order_relaxed);
    return nullptr;
  }
  while ((row = ring_.try_begin_push()) == nullptr) std::this_thread::yield();
  return row;
}

void SideLog::commit_row() noexcept { ring_.commit_push(); }

void SideLog::drain() {
  while (const double* row = ring_.front()) {
    writer_->write_row(row);
    ring_.pop();
    rows_written_.fetch_add(1, std::memory_order_relaxed);
  }
}

void SideLog::close() { writer_->close(); }

Recorder::Recorder(const loop::Model& m, const fs::path& dir, const RunInfo& info, std::size_t ring_rows,
                   const std::vector<SideLogSpec>& side_logs)
    : m_(m), dir_(dir), info_(info), wait_when_full_(m.loop.clock == loop::ClockKind::kOffline) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw RuntimeFailure("cannot create the recording directory " + dir_.string() + ": " + ec.message());

  LogHeader ticks{"ticks", m.loop.rate_hz, {}}, timing{"timing", m.loop.rate_hz, {}};
  for (std::size_t i = 0; i < m.columns.size(); ++i) {
    const loop::Column& c = m.columns[i];
    const bool sim = c.clock == loop::ColumnClock::kSim;
    (sim ? sim_cols_ : wall_cols_).push_back(i);
    (sim ? ticks : timing).columns.push_back({c.name, c.unit, c.description});
  }
  ring_ = std::make_unique<SpscRing<double>>(ring_rows, m.columns.size());

  write_text(dir_ / "scene.yaml", m.scene_text);
  write_text(dir_ / "resolved.json", resolved_json(m).dump(2) + "\n");
  write_manifest(nullptr);
  ticks_ = std::make_unique<LogWriter>(dir_ / "ticks.bin", dir_ / "ticks.csv", ticks);
  timing_ = std::make_unique<LogWriter>(dir_ / "timing.bin", dir_ / "timing.csv", timing);
  for (const SideLogSpec& s : side_logs)
    side_.push_back(std::make_unique<SideLog>(dir_, s, m.loop.rate_hz, ring_rows, wait_when_full_));
  writer_ = std::thread([this] { writer_main(); });
}

Recorder::~Recorder() {
  done_.store(true);
  if (writer_.joinable()) writer_.join();
}

SideLog* Recorder::side_log(const std::string& name) const {
  for (const auto& s : side_)
    if (s->name() == name) return s.get();
  return nullptr;
}

void Recorder::on_tick(const loop::Model& m, const loop::Data& d) noexcept {
  double* row = ring_->try_begin_push();
  if (row == nullptr) {
    if (!wait_when_full_) {
      rows_dropped_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    while ((row = ring_->try_begin_push()) == nullptr) std::this_thread::yield();
  }
  for (std::size_t i : sim_cols_) *row++ = m.columns[i].get(d, m.columns[i].arg);
  for (std::size_t i : wall_cols_) *row++ = m.columns[i].get(d, m.columns[i].arg);
  ring_->commit_push();
}

void Recorder::writer_main() {
  const std::size_t n_sim = sim_cols_.size();
  for (;;) {
    const bool last_pass = done_.load(std::memory_order_acquire);
    while (const double* row = ring_->front()) {
      ticks_->write_row(row);
      timing_->write_row(row + n_sim);
      ring_->pop();
      rows_written_.fetch_add(1, std::memory_order_relaxed);
    }
    for (const auto& s : side_) s->drain();
    if (last_pass) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void Recorder::finish(const loop::RunResult& result) {
  if (finished_) return;
  finished_ = true;
  done_.store(true, std::memory_order_release);
  if (writer_.joinable()) writer_.join();
  ticks_->close();
  timing_->close();
  for (const auto& s : side_) s->close();
  write_manifest(&result);
}

void Recorder::write_manifest(const loop::RunResult* r) {
  ordered_json j;
  j["format"] = "hapticd-run/1";
  j["version"] = kVersion;
  j["git_revision"] = kGitRevision;
  j["scene"] = m_.scene_path;
  j["seed"] = m_.loop.seed;
  j["rate_hz"] = m_.loop.rate_hz;
  j["clock"] = clock_name(m_.loop.clock);
  j["duration_s"] = m_.loop.duration_s;
  j["start_time_utc"] = info_.start_time_utc;
  j["command_line"] = info_.command_line;
  j["glove"] = info_.glove;
  j["devices"] = info_.devices;
  ordered_json stages = ordered_json::array();
  for (const auto& [name, status] : info_.stages) stages.push_back({{"name", name}, {"status", status}});
  j["stages"] = stages;
  if (r == nullptr) {
    j["status"] = "running";
  } else {
    j["status"] = r->reason == loop::StopReason::kCompleted ? "completed" : "stopped by signal";
    if (r->reason == loop::StopReason::kSignal) j["signal"] = r->signal;
    j["ticks"] = r->ticks;
    j["sim_time_s"] = r->sim_time_s;
    j["wall_time_s"] = r->wall_time_s;
    j["timing_us"] = {{"tick_duration", timing_json(r->duration)}, {"lateness", timing_json(r->lateness)}};
    j["deadline_misses"] = r->deadline_misses;
    j["longest_miss_streak"] = r->longest_miss_streak;
    j["skipped_periods"] = r->skipped_periods;
    j["watchdog"] = {{"limit", r->watchdog_limit},
                     {"policy", policy_name(r->watchdog.policy)},
                     {"stable_s", r->watchdog.stable_s},
                     {"ramp_s", r->watchdog.ramp_s},
                     {"max_trips", r->watchdog.max_trips},
                     {"tripped", r->watchdog_tripped},
                     {"tick", r->watchdog_tick},
                     {"trips", r->watchdog_trips},
                     {"trip_ticks", kept(r->trip_ticks, r->watchdog_trips)},
                     {"recoveries", r->watchdog_recoveries},
                     {"recovered_ticks", kept(r->recovered_ticks, r->watchdog_recoveries)},
                     {"latched", r->watchdog_latched},
                     {"neutral_ticks", r->watchdog_neutral_ticks}};
    j["realtime"] = {
        {"requested", r->realtime.requested}, {"all_ok", r->realtime.all_ok}, {"obtained", r->realtime.text}};
    j["driver_health"] = {
        {"glove", r->has_glove ? glove_health_json(r->glove_health) : ordered_json(nullptr)},
        {"devices", r->device_drivers > 0 ? device_health_json(r->device_health) : ordered_json(nullptr)}};
    j["devices_neutral"] = r->devices_neutral;
    j["neutral_reason"] = r->neutral_reason;
    j["rows_written"] = rows_written();
    j["rows_dropped"] = rows_dropped();
    if (!side_.empty()) {
      ordered_json logs;
      for (const auto& s : side_)
        logs[s->name()] = {{"rows_written", s->rows_written()}, {"rows_dropped", s->rows_dropped()}};
      j["side_logs"] = logs;
    }
  }
  j["files"] = {{"scene", "scene.yaml"},
                {"resolved", "resolved.json"},
                {"ticks", {"ticks.bin", "ticks.csv"}},
                {"timing", {"timing.bin", "timing.csv"}}};
  for (const auto& s : side_) j["files"][s->name()] = {s->name() + ".bin", s->name() + ".csv"};
  write_text(dir_ / "manifest.json", j.dump(2) + "\n");
}

}  // namespace hapticd::record
