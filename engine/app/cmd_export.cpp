// `hapticd export RUNDIR --glove-csv OUT.csv`: a recorded run's raw glove stream (RUNDIR/glove.raw,
// or a glove.raw file given directly) as CSV for users' own tools (drivers/glove/README.md).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "drivers/glove/replay/glove_log.h"
#include "engine/app/subcommand.h"
#include "engine/core/error.h"

namespace hapticd {

namespace {

struct ExportArgs {
  std::string run;
  std::string glove_csv;
};

int export_command(const ExportArgs& a) {
  std::filesystem::path raw = a.run;
  if (std::filesystem::is_directory(raw)) raw /= "glove.raw";
  if (!std::filesystem::exists(raw)) throw InputError(raw.string() + ": no glove log (record a run with --record DIR)");
  if (a.glove_csv.empty()) throw InputError("nothing to export: give --glove-csv OUT.csv");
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
  CLI::App* cmd =
      app.add_subcommand("export", "Export a recorded run's data for other tools (the raw glove stream as CSV)");
  cmd->add_option("RUN", a->run, "run directory written by `hapticd run --record DIR` (or its glove.raw)")->required();
  cmd->add_option("--glove-csv", a->glove_csv, "write the raw glove stream here: one row per sensor per frame");
  cmd->callback([a] { hapticd::app::run_subcommand("export", [&] { return export_command(*a); }); });
}

}  // namespace hapticd
