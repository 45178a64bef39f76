#include "engine/app/run_summary.h"

#include <cstdio>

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
}  // namespace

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
  if (rt) {
    out << "  lateness      mean " << num(r.lateness.mean_us, 1) << " us, p99 " << num(r.lateness.p99_us, 1)
        << " us, max " << num(r.lateness.max_us, 1) << " us; longest miss streak " << r.longest_miss_streak
        << ", skipped periods " << r.skipped_periods << "\n";
    out << "  watchdog      "
        << (r.watchdog_tripped ? "TRIPPED at tick " + std::to_string(r.watchdog_tick) : std::string("ok")) << " (limit "
        << r.watchdog_limit << " consecutive misses)\n";
  }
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
    out << "  dds           " << rep.dds << "; " << rep.dds_samples << " hand_state samples, " << rep.dds_commands
        << " commands (" << rep.dds_rejected << " rejected)\n";
  for (const auto& n : rep.notes) out << "  note: " << n << "\n";
}

}  // namespace hapticd
