// hapticd: the command-line entry point. Each subcommand lives in its own file (cmd_*.cpp).
#include <CLI/CLI.hpp>

#include <iostream>
#include <string>
#include <vector>

#include "engine/core/error.h"
#include "engine/core/version.h"

namespace hapticd {
void add_check_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_plot_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_fuse_command(CLI::App& app);

// The command line as typed (recorded in run manifests).
std::vector<std::string>& command_line() {
  static std::vector<std::string> args;
  return args;
}
void add_bench_command(CLI::App& app);
#ifdef HAPTICD_HAVE_TRACKING
void add_calibrate_command(CLI::App& app);
#endif
void add_compare_command(CLI::App& app);
}  // namespace hapticd

int main(int argc, char** argv) {
  CLI::App app{"hapticd — real-time haptic rendering server for wearable haptics"};
  app.set_version_flag("--version", std::string("hapticd ") + hapticd::kVersion + " (" + hapticd::kGitRevision + ")");
  app.require_subcommand(1);
  hapticd::command_line().assign(argv, argv + argc);
  hapticd::add_check_command(app);
  hapticd::add_run_command(app);
  hapticd::add_plot_command(app);
  hapticd::add_export_command(app);
  hapticd::add_fuse_command(app);
  hapticd::add_bench_command(app);
#ifdef HAPTICD_HAVE_TRACKING
  hapticd::add_calibrate_command(app);
#endif
  hapticd::add_compare_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a subcommand failed; it printed why and chose the code
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? hapticd::kExitOk : hapticd::kExitBadInput;
  } catch (const hapticd::InputError& e) {
    std::cerr << "hapticd: error: " << e.what() << '\n';
    return hapticd::kExitBadInput;
  } catch (const hapticd::RuntimeFailure& e) {
    std::cerr << "hapticd: failure: " << e.what() << '\n';
    return hapticd::kExitRuntimeFailure;
  }
  return hapticd::kExitOk;
}
