// hapticd plot RUNDIR [--out DIR]: PNG figures of a recorded run (engine/record/plots.cpp lists them).
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>

#include "engine/app/subcommand.h"
#include "engine/core/error.h"
#include "engine/record/plots.h"

namespace hapticd {

void add_plot_command(CLI::App& app) {
  struct Args {
    std::string run_dir, out;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("plot", "Draw PNG plots of a recorded run (hapticd run --record DIR)");
  cmd->add_option("RUNDIR", a->run_dir, "directory written by hapticd run --record")->required();
  cmd->add_option("--out", a->out, "where to write the PNGs (default: RUNDIR/plots)");
  cmd->callback([a] {
    hapticd::app::run_subcommand("plot", [&] {
      const std::string out = a->out.empty() ? a->run_dir + "/plots" : a->out;
      const record::PlotReport r = record::plot_run(a->run_dir, out);
      for (const auto& f : r.written) std::cout << "wrote " << f.string() << "\n";
      for (const auto& s : r.skipped) std::cout << "skipped " << s << "\n";
    });
  });
}

}  // namespace hapticd
