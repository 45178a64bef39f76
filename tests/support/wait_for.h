// Polling until a condition holds, for tests of threaded drivers. Not a timing assertion: a deadline.
#pragma once

#include <chrono>
#include <functional>
#include <thread>

namespace hapticd::test {

// true as soon as cond() holds; false once `seconds` have passed without it.
inline bool wait_for(const std::function<bool()>& cond, double seconds = 10.0) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!cond()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace hapticd::test
