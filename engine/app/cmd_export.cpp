// `hapticd export RUNDIR --glove-csv OUT.csv`: a recorded run's raw glove stream (RUNDIR/glove.raw,
// or a glove.raw file given directly) as CSV for users' own tools (drivers/glove/README.md).
// `hapticd export RUNDIR --mcap OUT.mcap [--rate-hz R]`: the run as ROS 2 messages in MCAP
// (engine/record/mcap_export.h) for Foxglove, PlotJuggler and ros2 bag.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "drivers/glove/replay/glove_log.h"
#include "engine/app/cli_numbers.h"
#include "engine/app/subcommand.h"
#include "engine/core/error.h"
#include "engine/record/mcap_export.h"

namespace hapticd {

namespace {

struct ExportArgs {
  std::string run;
  std::string glove_csv;
  std::string mcap;
  double rate_hz = 100.0;
};

int export_mcap(const ExportArgs& a) {
  if (!std::filesystem::is_directory(a.run))
    throw InputError(a.run + ": --mcap needs a run directory (written by hapticd run --record DIR)");
  const record::McapExportResult r = record::export_mcap(a.run, a.mcap, {.rate_hz = a.rate_hz});
  std::cout << "hapticd export: " << r.ticks_exported << " of " << r.ticks << " ticks (every " << r.every_ticks
            << ") from " << a.run << " → " << a.mcap << "\n";
  for (const auto& [topic, n] : r.topics) std::cout << "  " << topic << ": " << n << " messages\n";
  for (const std::string& note : r.notes) std::cout << "  note: " << note << "\n";
  return kExitOk;
}

int export_command(const ExportArgs& a) {
  if (a.glove_csv.empty() && a.mcap.empty())
    throw InputError("nothing to export: give --glove-csv OUT.csv or --mcap OUT.mcap");
  if (!a.mcap.empty()) {
    export_mcap(a);
    if (a.glove_csv.empty()) return kExitOk;
  }
  std::filesystem::path raw = a.run;
  if (std::filesystem::is_directory(raw)) raw /= "glove.raw";
  if (!std::filesystem::exists(raw)) throw InputError(raw.string() + ": no glove log (record a run with --record DIR)");
  bool truncated = false;
  const glove::GloveLog log = glove::read_glove_log(raw, &truncated);
  glove::write_glove_csv(log, a.glove_csv);
  size_t frames = 0;
  for (const auto& r : log.records) frames += r.kind == glove::GloveLogKind::kFrame ? 1 : 0;
  std::cout << "hapticd export: " << frames << " glove frames from " << raw.string() << " (" << log.header.source
            << ", loop " << log.header.loop_rate_hz << " Hz) → " << a.glove_csv << "\n";
  if (truncated) std::cout << "  note: the log ends in a partial record (the run was killed); it was skipped\n";
  return kExitOk;
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto a = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Export a recorded run for other tools: the raw glove stream as CSV, the run as MCAP");
  cmd->add_option("RUN", a->run, "run directory written by `hapticd run --record DIR` (or its glove.raw)")->required();
  cmd->add_option("--glove-csv", a->glove_csv, "write the raw glove stream here: one row per sensor per frame");
  cmd->add_option("--mcap", a->mcap, "write the run here as ROS 2 messages (tf, joint_states, wrench) and its ticks");
  cmd->add_option("--rate-hz", a->rate_hz,
                  "MCAP messages per second of scene time (default 100, as the live rt/ topics)")
      ->check(app::number_in(1e-3, 1e6, "Hz"));
  cmd->callback([a] { hapticd::app::run_subcommand("export", [&] { return export_command(*a); }); });
}

}  // namespace hapticd
