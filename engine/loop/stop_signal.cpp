#include "engine/loop/stop_signal.h"

#include <signal.h>

namespace hapticd::loop {

volatile std::sig_atomic_t g_stop_signal = 0;

namespace {
void on_stop_signal(int signo) { g_stop_signal = signo; }
}  // namespace

void install_stop_handlers() noexcept {
  struct sigaction sa {};
  sa.sa_handler = &on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // a second signal terminates at once
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void reset_stop_flag() noexcept { g_stop_signal = 0; }

}  // namespace hapticd::loop
