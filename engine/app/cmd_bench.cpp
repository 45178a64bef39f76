// hapticd bench <what>: benchmarks that print figures. Each benchmark is its own subcommand, in its own
// file (cmd_bench_<what>.cpp, exposing add_bench_<what>_command(CLI::App& bench)); register it below.
#include <CLI/CLI.hpp>

namespace hapticd {

void add_bench_tracking_command(CLI::App& bench);
void add_bench_render_command(CLI::App& bench);
void add_bench_mesh_command(CLI::App& bench);
void add_bench_tick_command(CLI::App& bench);

void add_bench_command(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Accuracy and speed benchmarks (one JSON line per result)");
  bench->require_subcommand(1);
  add_bench_tracking_command(*bench);
  add_bench_render_command(*bench);
  add_bench_mesh_command(*bench);
  add_bench_tick_command(*bench);
}

}  // namespace hapticd
