// One way for every subcommand to end: its body returns an exit code (or nothing, for 0); an InputError
// (bad file, bad option value) exits 2 and any other failure exits 1, each printed as "hapticd NAME: why".
#pragma once

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <type_traits>

#include "engine/core/error.h"

namespace hapticd::app {

template <class Body>
void run_subcommand(const char* name, Body&& body) {
  int code = kExitOk;
  try {
    if constexpr (std::is_void_v<std::invoke_result_t<Body>>) {
      body();
    } else {
      code = body();
    }
  } catch (const InputError& e) {
    std::cerr << "hapticd " << name << ": " << e.what() << "\n";
    code = kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "hapticd " << name << ": " << e.what() << "\n";
    code = kExitRuntimeFailure;
  }
  if (code != kExitOk) throw CLI::RuntimeError(code);
}

}  // namespace hapticd::app
