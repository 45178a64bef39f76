// The real glove over a serial port (termios; any baud rate, non-standard ones through termios2).
// A reader thread owns the port: it polls the fd, parses and validates frames (protocol.h) and pushes
// them into a lock-free ring; read() on the loop thread only pops the ring. The reader reopens the
// port by path when it vanishes (USB unplug), so a replugged glove comes back without stopping the run.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "drivers/glove/serial/protocol.h"
#include "engine/core/glove_driver.h"
#include "engine/core/sensor_units.h"
#include "engine/core/spsc_ring.h"

namespace hapticd::glove {

// The ranges a scene asks for (glove.options acc_range_g, gyro_range_dps, mag_gain_Ga); an unset field
// keeps what the glove reports.
struct RangeRequest {
  std::optional<AccRange> acc;
  std::optional<GyroRange> gyro;
  std::optional<MagGain> mag;
  bool any() const { return acc || gyro || mag; }
};

// "±4 g, ±2000 °/s, ±1.3 Ga": how errors name a set of ranges.
std::string describe_ranges(const SensorRanges& r);
// Scene values → range codes: 2/4/8/16 g, 250/500/1000/2000 °/s, 0.88/1.3/1.9/2.5/4.0/4.7/5.6/8.1 Ga.
// Throws InputError naming the key and the allowed values.
AccRange acc_range_from_g(double g);
GyroRange gyro_range_from_dps(double dps);
MagGain mag_gain_from_Ga(double ga);

struct SerialGloveParams {
  std::string path;                 // device path, e.g. /dev/ttyUSB0; symlinks are followed on every (re)open
  int baud = 500000;                // bits/s; the firmware's default
  double tracking_timeout_s = 0.1;  // no valid frame for this long → health().tracking_lost
  double reopen_interval_s = 0.1;   // how often a vanished port is retried
  size_t ring_frames = 64;          // decoded frames buffered between the reader and read()
  bool send_start = true;           // send START after every (re)open (the firmware also streams from boot)
  RangeRequest ranges;              // sent with SET_RANGES at start and after every reopen
  bool identify = true;             // start(): IDENTIFY (and SET_RANGES) before streaming (PROTOCOL.md Start-up)
  // start(): wait this long for each answer, then retry with a new token. 12 × 0.25 s = 3 s covers a Nano
  // that opening the port reset (DTR): its bootloader waits up to ~2 s before the firmware starts.
  double answer_timeout_s = 0.25;
  int answer_tries = 12;
};

// "serial:PATH[@BAUD]" (the prefix is optional). Throws InputError.
SerialGloveParams parse_serial_spec(const std::string& spec);

class SerialGlove final : public GloveDriver {
 public:
  explicit SerialGlove(SerialGloveParams params);
  ~SerialGlove() override;
  SerialGlove(const SerialGlove&) = delete;
  SerialGlove& operator=(const SerialGlove&) = delete;

  // Opens the port (throws RuntimeFailure if it cannot be opened or configured now), asks the glove
  // for its identity, sets the requested ranges and checks that the glove reports them (RuntimeFailure
  // naming both when it refuses or reports others), then starts the reader.
  void start() override;
  // The ranges the glove reported at start (or was set to): the counts' scales. nullopt before start().
  std::optional<SensorRanges> sensor_ranges() const override { return in_use_; }
  // After a reopen the glove is asked again; until its IDENTITY confirms the ranges in use its DATA
  // frames are dropped. True when it reported other ranges: tracking stays lost.
  bool ranges_mismatch() const noexcept { return mismatch_.load(std::memory_order_relaxed); }
  bool awaiting_identity() const noexcept { return !confirmed_.load(std::memory_order_relaxed); }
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
  void handshake(int fd);  // start(): IDENTIFY, SET_RANGES, IDENTIFY; sets in_use_
  // Sends a command and waits for the answer with its token (DATA meanwhile is ignored); retries.
  std::vector<uint8_t> ask(int fd, uint8_t type, const std::vector<uint8_t>& args, uint8_t answer_type);
  uint8_t take_token();
  void on_identity(const uint8_t* frame) noexcept;  // reader thread, after a reopen
  void reconfirm() noexcept;                        // reader thread: a reopen or a glove restart

  std::optional<SensorRanges> in_use_;
  std::atomic<bool> confirmed_{true};
  std::atomic<bool> mismatch_{false};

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
