// The real glove over a serial port (termios; any baud rate, non-standard ones through termios2).
// A reader thread owns the port: it polls the fd, parses and validates frames (protocol.h) and pushes
// them into a lock-free ring; read() on the loop thread only pops the ring. The reader reopens the
// port by path when it vanishes (USB unplug), so a replugged glove comes back without stopping the run.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "drivers/glove/serial/protocol.h"
#include "engine/core/glove_driver.h"
#include "engine/core/spsc_ring.h"

namespace hapticd::glove {

struct SerialGloveParams {
  std::string path;                 // device path, e.g. /dev/ttyUSB0; symlinks are followed on every (re)open
  int baud = 500000;                // bits/s; the firmware's default
  double tracking_timeout_s = 0.1;  // no valid frame for this long → health().tracking_lost
  double reopen_interval_s = 0.1;   // how often a vanished port is retried
  size_t ring_frames = 64;          // decoded frames buffered between the reader and read()
  bool send_start = true;           // send START after every (re)open (the firmware also streams from boot)
};

// "serial:PATH[@BAUD]" (the prefix is optional). Throws InputError.
SerialGloveParams parse_serial_spec(const std::string& spec);

class SerialGlove final : public GloveDriver {
 public:
  explicit SerialGlove(SerialGloveParams params);
  ~SerialGlove() override;
  SerialGlove(const SerialGlove&) = delete;
  SerialGlove& operator=(const SerialGlove&) = delete;

  // Opens the port (throws RuntimeFailure if it cannot be opened or configured now) and starts the reader.
  void start() override;
  void stop() noexcept override;
  // Pops every frame the reader decoded since the last call; returns the newest max_frames of them
  // (older ones count as frames_overrun). Never blocks, allocates or throws.
  int read(GloveFrame* out, int max_frames) noexcept override;
  // Call from the thread that calls read().
  GloveHealth health() const noexcept override;
  std::string describe() const override;
  void set_tracking_timeout(double seconds) noexcept override;

  // Off the real-time path: queues a host→glove command (PROTOCOL.md) for the reader thread to send;
  // returns the token its ACK will carry.
  uint8_t send_command(uint8_t type, const std::vector<uint8_t>& args = {});
  uint64_t acks_received() const noexcept { return acks_.load(std::memory_order_relaxed); }
  uint8_t last_ack_token() const noexcept { return last_ack_token_.load(std::memory_order_relaxed); }

 private:
  int open_port() const;  // returns fd or -1
  void reader_main() noexcept;
  void handle_frame(const uint8_t* frame, size_t len, int64_t now_ns) noexcept;
  void flush_commands(int fd) noexcept;

  SerialGloveParams params_;
  SpscRing<GloveFrame> ring_;
  std::thread reader_;
  std::atomic<bool> running_{false};
  int first_fd_ = -1;  // opened by start(), handed to the reader

  // reader thread state
  FrameParser parser_;
  SequenceUnwrapper unwrap_;
  uint64_t payload_corrupt_ = 0;  // valid checksum, malformed payload

  // reader → loop (relaxed counters; last_frame_ns with release/acquire)
  std::atomic<uint64_t> received_{0}, dropped_{0}, corrupt_{0}, discarded_{0}, reconnects_{0};
  std::atomic<uint64_t> ring_full_{0};
  std::atomic<uint64_t> acks_{0};
  std::atomic<uint8_t> last_ack_token_{0};
  std::atomic<bool> connected_{false};
  std::atomic<int64_t> last_frame_ns_{0};
  int64_t start_ns_ = 0;
  std::atomic<double> timeout_s_{0.1};

  // loop thread state
  GloveHealth loop_health_;
  std::vector<GloveFrame> scratch_;  // sized in the constructor: read() never allocates

  // commands (non-real-time threads only)
  std::mutex cmd_mutex_;
  std::vector<std::vector<uint8_t>> pending_;
  uint8_t next_token_ = 1;
};

}  // namespace hapticd::glove
