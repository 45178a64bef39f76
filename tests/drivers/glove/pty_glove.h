// The pty glove, a test double (the in-process FakeGlove of tests/loop is the other): the peer of a
// pseudo-terminal that speaks the glove protocol. The driver opens a symlink (link_path) to the pty's
// slave, as it would open /dev/ttyUSB0. The pty glove paces its writes to a baud rate (a pty has no
// timing of its own), answers commands with ACKs, and injects faults: bit flips, dropped and inserted
// bytes, truncated frames, bursts, silence, unplug and replug.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "engine/core/glove_frame.h"

namespace hapticd::glove::test {

struct ByteFaults {
  double flip_per_byte = 0.0;    // probability a byte gets one random bit flipped
  double drop_per_byte = 0.0;    // probability a byte is not sent
  double insert_per_byte = 0.0;  // probability a random byte is inserted before it
};

class PtyGlove {
 public:
  explicit PtyGlove(std::string link_path, uint32_t seed = 1);
  ~PtyGlove();
  PtyGlove(const PtyGlove&) = delete;
  PtyGlove& operator=(const PtyGlove&) = delete;

  const std::string& link() const { return link_; }
  std::string slave_name() const;
  // Writes are paced to baud (8N1: 10 bits a byte); 0 sends as fast as the pty takes them.
  void set_pace_baud(int baud) { pace_baud_ = baud; }

  static std::vector<uint8_t> encode(const GloveFrame& f);
  // Sends raw bytes, paced. Bursts: send many frames' bytes in one call with pacing off.
  void send_bytes(const std::vector<uint8_t>& bytes);
  // Sends a frame through the faults; returns true if it went out unchanged.
  bool send_frame(const GloveFrame& f, const ByteFaults& faults = {});
  // Sends only the first keep bytes of the frame (the glove reset mid-frame).
  void send_truncated(const GloveFrame& f, size_t keep);

  // Unplug: closes the pty and removes the link (the driver sees EIO/HUP, then ENOENT).
  void unplug();
  // Replug: a new pty behind the same link.
  void replug();
  bool plugged() const { return master_ >= 0; }

  // Commands seen from the host (by type), answered with ACK / IDENTITY.
  int commands_received(uint8_t type) const;

  // The ranges the pty glove reports in IDENTITY (SET_RANGES codes; the firmware's defaults ±4 g,
  // ±2000 °/s, ±1.3 Ga) and how it takes SET_RANGES: apply (the firmware), refuse (ACK bad argument) or
  // ignore (ACK ok, ranges unchanged: a broken glove). identity_v10: a 1.0 IDENTITY without ranges.
  enum class OnSetRanges { kApply, kRefuse, kIgnore };
  void set_ranges(uint8_t acc, uint8_t gyro, uint8_t mag) {
    acc_range_ = acc;
    gyro_range_ = gyro;
    mag_gain_ = mag;
  }
  void on_set_ranges(OnSetRanges m) { on_set_ranges_ = m; }
  void identity_v10(bool on) { identity_v10_ = on; }
  uint8_t gyro_range() const { return gyro_range_; }

 private:
  void open_pty();
  void close_pty();
  void answer_main();
  void write_all(const uint8_t* p, size_t n);

  std::string link_;
  int master_ = -1;
  int slave_ = -1;
  std::string slave_name_;
  int pace_baud_ = 0;
  std::chrono::steady_clock::time_point pace_t0_{};
  uint64_t paced_bytes_ = 0;
  std::mt19937 rng_;

  std::thread answer_;
  std::atomic<bool> answering_{false};
  std::mutex write_mutex_;
  std::mutex frame_mutex_;  // held for a whole send: answers go between frames, as the firmware does
  mutable std::mutex cmd_mutex_;
  std::vector<int> cmd_counts_ = std::vector<int>(256, 0);
  std::atomic<uint8_t> acc_range_{1}, gyro_range_{3}, mag_gain_{1};
  std::atomic<OnSetRanges> on_set_ranges_{OnSetRanges::kApply};
  std::atomic<bool> identity_v10_{false};
};

}  // namespace hapticd::glove::test
