#include "engine/app/run_summary.h"

#include <cstdio>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/loop/step.h"

namespace hapticd {

namespace {
// fixed-point with `decimals` digits; decimals < 0: shortest (%g)
std::string num(double v, int decimals) {
  char buf[64];
  if (decimals < 0)
    std::snprintf(buf, sizeof buf, "%g", v);
  else
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}
// "1234, 5678" (and "… (N more)" when the run had more events than it kept)
std::string tick_list(const std::array<std::uint64_t, loop::kMaxWatchdogEvents>& ticks, std::uint64_t total) {
  std::string s;
  for (std::uint64_t i = 0; i < total && i < ticks.size(); ++i) s += (s.empty() ? "" : ", ") + std::to_string(ticks[i]);
  if (total > ticks.size()) s += ", ... (" + std::to_string(total - ticks.size()) + " more)";
  return s;
}
}  // namespace

std::string watchdog_text(const loop::RunResult& r) {
  const loop::WatchdogParams& w = r.watchdog;
  std::string policy = w.policy == loop::WatchdogPolicy::kLatch
                           ? "policy latch"
                           : "policy recover after " + num(w.stable_s, -1) + " s stable, ramp " + num(w.ramp_s, -1) +
                                 " s, latch on trip " + std::to_string(w.max_trips);
  policy = "limit " + std::to_string(r.watchdog_limit) + " consecutive misses, " + policy;
  if (!r.watchdog_tripped) return "ok (" + policy + ")";
  std::string s = "TRIPPED at tick " + std::to_string(r.watchdog_tick) + ": " + std::to_string(r.watchdog_trips) +
                  (r.watchdog_trips == 1 ? " trip" : " trips") + " (ticks " +
                  tick_list(r.trip_ticks, r.watchdog_trips) + ")";
  if (r.watchdog_recoveries != 0) s += ", recovered at ticks " + tick_list(r.recovered_ticks, r.watchdog_recoveries);
  s += r.watchdog_latched ? ", LATCHED neutral" : ", not latched";
  s += "; devices held neutral by it for " + std::to_string(r.watchdog_neutral_ticks) + " ticks (" + policy + ")";
  return s;
}

std::string glove_health_text(const glove::GloveHealth& h) {
  return std::to_string(h.frames_received) + " frames, " + std::to_string(h.frames_dropped) + " dropped, " +
         std::to_string(h.frames_corrupt) + " corrupt, " + std::to_string(h.bytes_discarded) +
         " bytes discarded resyncing, " + std::to_string(h.frames_overrun) + " overrun, " +
         std::to_string(h.reconnects) + " reconnects";
}

std::string device_health_text(const device::DeviceHealth& h) {
  return std::to_string(h.commands_sent) + " frames sent, " + std::to_string(h.commands_dropped) + " dropped, " +
         std::to_string(h.write_errors) + " write errors, " + std::to_string(h.reconnects) + " reconnects, " +
         std::to_string(h.acks) + " ACKs, " + std::to_string(h.ack_timeouts) + " ACK timeouts, " +
         std::to_string(h.rx_corrupt) + " corrupt from the board, " + std::to_string(h.board_watchdog_trips) +
         " board watchdog trips";
}

std::vector<std::pair<std::string, std::string>> stage_statuses(const loop::Pipeline& p, const RunReport& rep) {
  std::vector<std::pair<std::string, std::string>> s;
  if (!rep.glove_not_built.empty())
    s.emplace_back("read glove", "not built yet (glove driver '" + rep.glove_not_built + "' not wired in)");
  else
    s.emplace_back("read glove", rep.glove == "none" ? "no glove" : "built (" + rep.glove + ")");
  for (const loop::Stage& st : p.sense)
    s.emplace_back(std::string(st.name), "built (sense, " + std::string(st.module) + ")");
  for (const loop::Stage& st : p.act)
    s.emplace_back(std::string(st.name), "built (act, " + std::string(st.module) + ")");
  if (!rep.devices_not_built.empty())
    s.emplace_back("write devices", "not built yet (device driver '" + join(rep.devices_not_built) + "' not wired in)" +
                                        (rep.devices.empty() ? "" : "; writing to " + join(rep.devices)));
  else
    s.emplace_back("write devices", rep.devices.empty() ? "no devices" : "built (" + join(rep.devices) + ")");
  std::string sinks = rep.record_dir.empty() ? "" : "recorder";
  if (!rep.dds.empty()) sinks += std::string(sinks.empty() ? "" : ", ") + "DDS publisher";
  s.emplace_back("snapshot",
                 sinks.empty() ? "built (nothing to hand to: no --record, no DDS)" : "built (" + sinks + ")");
  return s;
}

namespace {
// "  stage timing  ..." and one line per timed part, in tick order (RunOptions::stage_timing).
void print_stage_timing(std::ostream& out, const loop::RunResult& r) {
  const loop::Pipeline p = loop::default_pipeline();
  std::vector<std::pair<std::string_view, const loop::TimingSummary*>> parts;
  parts.emplace_back("read glove", &r.read_glove_us);
  for (int i = 0; i < loop::kNumTimedStages; ++i)
    parts.emplace_back(loop::pipeline_stage(p, i).name, &r.stage_us[static_cast<std::size_t>(i)]);
  parts.emplace_back("write devices", &r.write_devices_us);
  parts.emplace_back("snapshot", &r.snapshot_us);
  double sum_mean_us = 0.0;  // of the parts inside tick timing (the snapshot comes after it)
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) sum_mean_us += parts[k].second->mean_us;
  out << "  stage timing  mean / p50 / p99 / max us; read glove ... write devices: means sum to " << num(sum_mean_us, 2)
      << " of the tick's " << num(r.duration.mean_us, 2) << " us";
  // both hands' times are summed per part; run side by side, the two sense halves overlap in the tick
  if (r.parallel_hands) out << " (both hands summed; their sense halves and proxies ran side by side)";
  out << "\n";
  for (const auto& [name, t] : parts) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "    %-23s", std::string(name).c_str());
    out << buf << num(t->mean_us, 2) << " / " << num(t->p50_us, 1) << " / " << num(t->p99_us, 1) << " / "
        << num(t->max_us, 1) << "\n";
  }
}
}  // namespace

void print_summary(std::ostream& out, const loop::Model& m, const loop::RunResult& r, const RunReport& rep) {
  const bool rt = m.loop.clock == loop::ClockKind::kRealtime;
  out << "hapticd run: " << m.scene_path << " (" << (rt ? "realtime" : "offline") << ", " << num(m.loop.rate_hz, -1)
      << " Hz, seed " << m.loop.seed << ")\n";
  out << "  ticks         " << r.ticks << " (" << num(r.sim_time_s, 3) << " s scene time) in " << num(r.wall_time_s, 3)
      << " s wall time";
  if (!rt && r.wall_time_s > 0) out << " (" << num(r.sim_time_s / r.wall_time_s, 0) << "x real time)";
  if (rt && r.wall_time_s > 0 && r.ticks > 1)
    out << " (" << num(static_cast<double>(r.ticks - 1) / r.wall_time_s, 1) << " Hz achieved)";
  out << "\n";
  out << "  tick timing   mean " << num(r.duration.mean_us, 2) << " us, p99 " << num(r.duration.p99_us, 2)
      << " us, max " << num(r.duration.max_us, 1) << " us, deadline misses " << r.deadline_misses;
  if (rt)
    out << " of " << r.ticks << " (period " << num(1e6 / m.loop.rate_hz, 0) << " us)";
  else
    out << " (offline: no deadlines)";
  out << "\n";
  if (r.stage_timing) print_stage_timing(out, r);
  if (r.parallel_hands)
    out << "  two hands     the second hand's read, sense and proxies on a worker thread: " << r.worker_jobs << " of "
        << 2 * r.ticks << " jobs (two a tick; the loop thread took " << r.worker_jobs_taken_back << " back)\n";
  if (rt) {
    out << "  lateness      mean " << num(r.lateness.mean_us, 1) << " us, p99 " << num(r.lateness.p99_us, 1)
        << " us, max " << num(r.lateness.max_us, 1) << " us; longest miss streak " << r.longest_miss_streak
        << ", skipped periods " << r.skipped_periods << "\n";
    out << "  watchdog      " << watchdog_text(r) << "\n";
    out << "  real time     " << r.realtime.text << "\n";
  }
  if (r.has_glove) out << "  glove health  " << glove_health_text(r.glove_health) << "\n";
  if (r.device_drivers > 0) out << "  device health " << device_health_text(r.device_health) << "\n";
  out << "  stages\n";
  for (const auto& [name, status] : rep.stages) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "    %-23s", name.c_str());
    out << buf << status << "\n";
  }
  if (r.device_fault_ticks)
    out << "  device fault  driver disconnected for " << r.device_fault_ticks << " ticks (devices held at neutral)\n";
  if (r.tracking_lost_ticks)
    out << "  tracking      lost for " << r.tracking_lost_ticks << " ticks (devices held at neutral)\n";
  if (r.nonfinite_ticks)
    out << "  non-finite    NaN/Inf on " << r.nonfinite_ticks << " ticks, first at tick " << r.nonfinite_tick << " in "
        << r.nonfinite_stage << " (" << r.nonfinite_what << "; devices held at neutral)\n";
  if (r.devices_neutral)
    out << "  devices       neutral since tick " << r.neutral_tick << ": " << r.neutral_reason << "\n";
  if (r.reason == loop::StopReason::kSignal)
    out << "  stopped       by "
        << (r.signal == 2    ? "SIGINT"
            : r.signal == 15 ? "SIGTERM"
                             : "signal " + std::to_string(r.signal))
        << " after tick " << (r.ticks ? r.ticks - 1 : 0) << " (requested stop)\n";
  if (!rep.record_dir.empty()) {
    out << "  recording     " << rep.record_dir << " (" << rep.rows_written
        << " rows: ticks.bin/.csv, timing.bin/.csv, manifest.json";
    if (rep.rows_dropped) out << "; " << rep.rows_dropped << " rows DROPPED: the writer fell behind";
    out << ")\n";
  } else {
    out << "  recording     none (--record DIR)\n";
  }
  if (!rep.dds.empty())
    out << "  dds           " << rep.dds << "; " << rep.dds_samples << " hand_state samples, " << rep.dds_events
        << " contact events"
        << (rep.dds_events_dropped ? " (" + std::to_string(rep.dds_events_dropped) + " DROPPED)" : std::string())
        << ", " << rep.dds_commands << " commands (" << rep.dds_rejected << " rejected)"
        << (rep.dds_resends ? ", " + std::to_string(rep.dds_resends) + " resends answered again" : std::string())
        << "\n";
  for (const auto& n : rep.notes) out << "  note: " << n << "\n";
}

}  // namespace hapticd
