// The summary `hapticd run` prints at the end of a run (stdout).
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "engine/loop/runner.h"

namespace hapticd {

struct RunReport {
  std::string glove = "none";        // driver description
  std::string glove_not_built;       // the scene's glove spec when its driver is not built yet
  std::vector<std::string> devices;  // driver descriptions
  std::vector<std::string> devices_not_built;
  std::vector<std::string> notes;                           // printed as "note: ..."
  std::vector<std::pair<std::string, std::string>> stages;  // name, status (also in manifest.json)
  std::string record_dir;                                   // empty: not recorded
  std::uint64_t rows_written = 0;
  std::uint64_t rows_dropped = 0;
  std::string dds;                                       // empty: DDS off; else what is published (domain, rates)
  std::uint64_t dds_samples = 0;                         // hand_state samples written
  std::uint64_t dds_events = 0, dds_events_dropped = 0;  // contact and grasp events written / not queued
  std::uint64_t dds_commands = 0;  // client commands received, each once (a resend is not a new command)
  std::uint64_t dds_rejected = 0;  // ... of which rejected (with a reason on the status topic)
  std::uint64_t dds_resends = 0;   // resends of a command already seen (at-least-once delivery), answered again
};

// Every stage of DESIGN.md "One tick", in order, with "built", "not built yet", or what it moves.
std::vector<std::pair<std::string, std::string>> stage_statuses(const loop::Pipeline& p, const RunReport& rep);

// The summary's watchdog line: "ok (limit …)" or "TRIPPED at tick N: k trips (ticks …), recovered at
// ticks …, LATCHED neutral | not latched; …".
std::string watchdog_text(const loop::RunResult& r);
// The drivers' health counters, one line each (also in manifest.json).
std::string glove_health_text(const glove::GloveHealth& h);
std::string device_health_text(const device::DeviceHealth& h);

void print_summary(std::ostream& out, const loop::Model& m, const loop::RunResult& r, const RunReport& rep);

}  // namespace hapticd
