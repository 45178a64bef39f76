// One way for every subcommand to end: its body returns an exit code (or nothing, for 0); an InputError
// (bad file, bad option value) exits 2 and any other failure exits 1, each printed as "hapticd NAME: why".
// No library's raw text reaches the user: out of memory and file-system errors get a sentence of their own.
#pragma once

#include <CLI/CLI.hpp>

#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <type_traits>

#include "engine/core/error.h"

namespace hapticd::app {

// Prints the exception in flight as "PREFIX: why" and returns its exit code. Call from a catch block.
inline int report_current_exception(const std::string& prefix) {
  try {
    throw;
  } catch (const InputError& e) {
    std::cerr << prefix << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << prefix << ": out of memory (an input too large for this machine, or a limit missing: please report)\n";
  } catch (const std::filesystem::filesystem_error& e) {
    std::string paths = e.path1().string();
    if (!e.path2().empty()) paths += ", " + e.path2().string();
    std::cerr << prefix << ": file system error on " << (paths.empty() ? std::string("a path") : paths) << ": "
              << e.code().message() << "\n";
  } catch (const std::exception& e) {
    std::cerr << prefix << ": " << e.what() << "\n";
  } catch (...) {
    std::cerr << prefix << ": unexpected failure (not a std::exception)\n";
  }
  return kExitRuntimeFailure;
}

template <class Body>
void run_subcommand(const char* name, Body&& body) {
  int code = kExitOk;
  try {
    if constexpr (std::is_void_v<std::invoke_result_t<Body>>) {
      body();
    } else {
      code = body();
    }
  } catch (const CLI::Error&) {
    throw;  // CLI11's own (a nested RuntimeError carries the code already chosen)
  } catch (...) {
    code = report_current_exception(std::string("hapticd ") + name);
  }
  if (code != kExitOk) throw CLI::RuntimeError(code);
}

}  // namespace hapticd::app
