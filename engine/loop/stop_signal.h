// SIGINT/SIGTERM → a stop flag the runner polls once per tick. The handler only stores the signal
// number (async-signal-safe); SA_RESETHAND makes a second Ctrl-C kill the process the default way.
#pragma once

#include <csignal>

namespace hapticd::loop {

// Nonzero (the signal number) once SIGINT or SIGTERM arrived.
extern volatile std::sig_atomic_t g_stop_signal;

void install_stop_handlers() noexcept;
void reset_stop_flag() noexcept;

}  // namespace hapticd::loop
