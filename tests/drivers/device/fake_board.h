// The board side of a serial servo board's pseudo-terminal, for the serial device driver's tests and
// the device conformance suite: decodes the host's frames and ACKs them like the firmware does.
#pragma once

#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <filesystem>
#include <string>

#include "drivers/device/serial/servo_protocol.h"

namespace hapticd::device::test {

using Clock = std::chrono::steady_clock;
constexpr auto kPatience = std::chrono::seconds(5);  // generous: the machine is shared

// The board side of a pty, reachable through a symlink that can be re-pointed (replug).
class FakeBoard {
 public:
  explicit FakeBoard(const std::string& link) : link_(link) { open_pty(); }
  ~FakeBoard() { close_pty(); }

  void open_pty() {
    char name[128] = {};
    ASSERT_EQ(openpty(&master_, &slave_, name, nullptr, nullptr), 0);
    fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
    const std::string tmp = link_ + ".tmp";
    std::filesystem::remove(tmp);
    std::filesystem::create_symlink(name, tmp);
    std::filesystem::rename(tmp, link_);  // atomic re-point
    parser_ = wire::Parser{};
  }
  void close_pty() {  // unplug
    if (master_ >= 0) ::close(master_);
    if (slave_ >= 0) ::close(slave_);
    master_ = slave_ = -1;
  }

  // Next valid frame from the host, ACKing it like the firmware does. False on timeout.
  bool next(wire::Frame& f,
            std::chrono::milliseconds timeout = std::chrono::duration_cast<std::chrono::milliseconds>(kPatience)) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      uint8_t b = 0;
      const ssize_t r = ::read(master_, &b, 1);
      if (r == 1) {
        if (parser_.push(b)) {
          f = parser_.frame();
          if (!send_acks) return true;
          std::array<uint8_t, wire::kMaxFrame> ack{};
          const size_t n = wire::encode_ack(seq_++, f.type, f.seq, f.type == wire::kNeutral ? wire::kAckAtNeutral : 0,
                                            0, ack.data());
          EXPECT_EQ(::write(master_, ack.data(), n), static_cast<ssize_t>(n));
          return true;
        }
        continue;
      }
      pollfd p{master_, POLLIN, 0};
      ::poll(&p, 1, 10);
    }
    return false;
  }
  // Skips heartbeats.
  bool next_non_heartbeat(wire::Frame& f) {
    while (next(f))
      if (f.type != wire::kHeartbeat) return true;
    return false;
  }

  bool send_acks = true;  // false: a board that stopped acknowledging (the host counts ACK timeouts)

 private:
  std::string link_;
  int master_ = -1, slave_ = -1;
  wire::Parser parser_;
  uint8_t seq_ = 0;
};

}  // namespace hapticd::device::test
