// hapticd: the command-line entry point. Each subcommand lives in its own file (cmd_*.cpp).
// Global options (before the subcommand): --version, --log-level LEVEL (trace, debug, info, warn, error,
// off; default info): log lines go to stderr through spdlog, never from the real-time thread.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <iostream>
#include <string>
#include <vector>

#include "engine/app/subcommand.h"
#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/core/version.h"

namespace hapticd {
void add_check_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_plot_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_fuse_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_batch_command(CLI::App& app);

// The command line as typed (recorded in run manifests).
std::vector<std::string>& command_line() {
  static std::vector<std::string> args;
  return args;
}
}  // namespace hapticd

int main(int argc, char** argv) {
  CLI::App app{"hapticd — real-time haptic rendering server for wearable haptics"};
  app.set_version_flag("--version", std::string("hapticd ") + hapticd::kVersion + " (" + hapticd::kGitRevision + ")");
  app.require_subcommand(1);
  hapticd::command_line().assign(argv, argv + argc);
  hapticd::init_logging(hapticd::kDefaultLogLevel);
  std::string log_level(hapticd::kDefaultLogLevel);
  app.add_option("--log-level", log_level, "log lines on stderr from this level on")
      ->check(CLI::IsMember(std::vector<std::string>(hapticd::kLogLevels.begin(), hapticd::kLogLevels.end())))
      ->capture_default_str();
  // before any subcommand's callback runs
  app.parse_complete_callback([&log_level] {
    hapticd::init_logging(log_level);
    spdlog::debug("version {} ({}), log level {}", hapticd::kVersion, hapticd::kGitRevision, log_level);
  });
  hapticd::add_check_command(app);
  hapticd::add_run_command(app);
  hapticd::add_plot_command(app);
  hapticd::add_export_command(app);
  hapticd::add_fuse_command(app);
  hapticd::add_bench_command(app);
  hapticd::add_calibrate_command(app);
  hapticd::add_compare_command(app);
  hapticd::add_batch_command(app);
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
  } catch (...) {  // last resort: bad_alloc, filesystem_error, ... as one clear line, never an abort
    return hapticd::app::report_current_exception("hapticd");
  }
  return hapticd::kExitOk;
}
