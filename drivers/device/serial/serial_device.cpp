#include "drivers/device/serial/serial_device.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "drivers/serial/serial_port.h"
#include "engine/core/error.h"
#include "engine/core/monotonic_clock.h"

namespace hapticd::device {
namespace {

int64_t now_ns() noexcept { return static_cast<int64_t>(monotonic_ns()); }

int64_t to_ns(double s) { return static_cast<int64_t>(s * 1e9); }

// Frames sent and not yet ACKed, by sequence number, with the time they went out (writer thread only).
// Fixed size: when full, the oldest counts as timed out (a board that ACKs nothing fills it quickly).
class PendingAcks {
 public:
  // returns the frames given up (counted as timed out) to make room
  uint64_t sent(uint8_t seq, int64_t t_ns) noexcept {
    uint64_t lost = 0;
    if (count_ == kSize) {
      pop_front();
      lost = 1;
    }
    entries_[(first_ + count_) % kSize] = {seq, t_ns};
    ++count_;
    return lost;
  }
  // An ACK for seq: it and every older pending frame are settled (the board ACKs in order; older frames
  // it skipped were lost on the way and count as timed out). Unknown seq: ignored.
  uint64_t acked(uint8_t seq) noexcept {
    for (size_t i = 0; i < count_; ++i) {
      if (entries_[(first_ + i) % kSize].seq != seq) continue;
      for (size_t k = 0; k <= i; ++k) pop_front();
      return i;
    }
    return 0;
  }
  // Frames older than timeout_ns: removed and returned as timed out.
  uint64_t expire(int64_t now_ns, int64_t timeout_ns) noexcept {
    uint64_t n = 0;
    while (count_ > 0 && now_ns - entries_[first_].t_ns > timeout_ns) {
      pop_front();
      ++n;
    }
    return n;
  }
  void clear() noexcept { first_ = count_ = 0; }

 private:
  static constexpr size_t kSize = 32;
  struct Entry {
    uint8_t seq;
    int64_t t_ns;
  };
  void pop_front() noexcept {
    first_ = (first_ + 1) % kSize;
    --count_;
  }
  std::array<Entry, kSize> entries_{};
  size_t first_ = 0, count_ = 0;
};

}  // namespace

SerialDeviceParams parse_serial_device_spec(const std::string& spec) {
  SerialDeviceParams p;
  const SerialTarget t = parse_serial_target(spec, p.baud);
  p.path = t.path;
  p.baud = t.baud;
  return p;
}

SerialDevice::SerialDevice(SerialDeviceParams params, const ServoCommand& neutral)
    : params_(std::move(params)), neutral_cmd_(neutral) {
  neutral_cmd_.neutral = true;
}

SerialDevice::~SerialDevice() { stop(); }

std::string SerialDevice::describe() const { return "serial:" + params_.path + "@" + std::to_string(params_.baud); }

int SerialDevice::open_port() const noexcept {
  std::string error;
  return serial::open_port(params_.path, params_.baud, &error);
}

void SerialDevice::start() {
  if (running_.load()) return;
  first_fd_ = open_port();
  if (first_fd_ < 0) throw RuntimeFailure("serial device: cannot open " + params_.path + ": " + std::strerror(errno));
  wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) {
    ::close(first_fd_);
    first_fd_ = -1;
    throw RuntimeFailure(std::string("serial device: eventfd: ") + std::strerror(errno));
  }
  running_.store(true);
  writer_ = std::thread([this] { writer_main(); });
}

void SerialDevice::stop() noexcept {
  if (!running_.exchange(false)) return;
  const uint64_t one = 1;
  (void)!::write(wake_fd_, &one, sizeof one);
  if (writer_.joinable()) writer_.join();
  ::close(wake_fd_);
  wake_fd_ = -1;
}

void SerialDevice::write(const ServoCommand& cmd) noexcept {
  if (have_frame_ && cmd.frame == last_frame_) return;  // only new servo frames go out
  have_frame_ = true;
  last_frame_ = cmd.frame;
  if (!running_.load(std::memory_order_relaxed)) return;
  if (!ring_.try_push(cmd)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const uint64_t one = 1;
  (void)!::write(wake_fd_, &one, sizeof one);  // eventfd, non-blocking
}

void SerialDevice::neutral() noexcept {
  neutral_request_.store(true);
  at_neutral_.store(true, std::memory_order_relaxed);
  if (wake_fd_ >= 0) {
    const uint64_t one = 1;
    (void)!::write(wake_fd_, &one, sizeof one);
  }
}

DeviceHealth SerialDevice::health() const noexcept {
  DeviceHealth h;
  h.commands_sent = sent_.load(std::memory_order_relaxed);
  h.write_errors = write_errors_.load(std::memory_order_relaxed);
  h.connected = connected_.load(std::memory_order_relaxed);
  h.at_neutral = at_neutral_.load(std::memory_order_relaxed);
  h.commands_dropped = dropped_.load(std::memory_order_relaxed);
  h.reconnects = reconnects_.load(std::memory_order_relaxed);
  h.acks = acks_.load(std::memory_order_relaxed);
  h.rx_corrupt = rx_corrupt_.load(std::memory_order_relaxed);
  h.board_watchdog_trips = trips_.load(std::memory_order_relaxed);
  h.ack_timeouts = ack_timeouts_.load(std::memory_order_relaxed);
  return h;
}

void SerialDevice::writer_main() noexcept {
  int fd = first_fd_;
  first_fd_ = -1;
  connected_.store(true);
  wire::Parser parser;
  uint8_t seq = 0;
  std::array<uint8_t, 2 * wire::kMaxFrame> out{};
  size_t out_len = 0, out_off = 0, out_frames = 0;
  bool out_is_neutral = false;
  int64_t out_since = 0, last_send = 0, last_try = 0;
  bool greet = true;  // HELLO + NEUTRAL pending after a (re)connect
  bool neutral_pending = false, stop_neutral_done = false;
  ServoCommand latest{};
  bool latest_pending = false;
  uint8_t out_first_seq = 0;  // sequence number of the first frame in `out`
  PendingAcks pending;

  auto fault = [&](int& f) {
    ::close(f);
    f = -1;
    connected_.store(false);
    write_errors_.fetch_add(1, std::memory_order_relaxed);
    out_len = out_off = out_frames = 0;
    latest_pending = false;  // a reconnect starts at neutral; only later frames are sent
    pending.clear();         // the link fault is counted; its unACKed frames are not ACK timeouts too
  };

  for (;;) {
    const bool stopping = !running_.load();
    const int64_t now = now_ns();
    ServoCommand c;
    while (ring_.try_pop(c)) {
      latest = c;
      latest_pending = true;
    }
    if (fd < 0) latest_pending = false;  // frames from an outage are stale: a reconnect starts at neutral
    if (neutral_request_.exchange(false)) neutral_pending = true;
    if (stopping && !stop_neutral_done) neutral_pending = true;

    if (fd < 0) {
      if (stopping) break;
      if (now - last_try >= to_ns(params_.reopen_interval_s)) {
        last_try = now;
        fd = open_port();
        if (fd >= 0) {
          connected_.store(true);
          reconnects_.fetch_add(1, std::memory_order_relaxed);
          parser = wire::Parser{};
          greet = true;
        }
      }
    }

    // compose the next frame(s)
    if (fd >= 0 && out_len == 0) {
      out_first_seq = seq;
      if (greet) {
        out_len = wire::encode_empty(wire::kHello, seq++, out.data());
        out_len += wire::encode_pulses(wire::kNeutral, seq++, neutral_cmd_, out.data() + out_len);
        out_frames = 2;
        out_is_neutral = true;
        greet = false;
        neutral_pending = false;
      } else if (neutral_pending) {
        out_len = wire::encode_pulses(wire::kNeutral, seq++, neutral_cmd_, out.data());
        out_frames = 1;
        out_is_neutral = true;
        neutral_pending = false;
        latest_pending = false;
      } else if (latest_pending && !stopping) {
        out_len = wire::encode_pulses(latest.neutral ? wire::kNeutral : wire::kServo, seq++, latest, out.data());
        out_frames = 1;
        out_is_neutral = latest.neutral;
        latest_pending = false;
      } else if (now - last_send >= to_ns(params_.heartbeat_s) && !stopping) {
        out_len = wire::encode_empty(wire::kHeartbeat, seq++, out.data());
        out_frames = 1;
        out_is_neutral = at_neutral_.load(std::memory_order_relaxed);
      }
      out_off = 0;
      out_since = now;
    }

    // send
    if (fd >= 0 && out_len > out_off) {
      const ssize_t w = ::write(fd, out.data() + out_off, out_len - out_off);
      if (w > 0) out_off += static_cast<size_t>(w);
      if (out_off == out_len) {
        sent_.fetch_add(out_frames, std::memory_order_relaxed);
        uint64_t lost = 0;
        for (size_t i = 0; i < out_frames; ++i) lost += pending.sent(static_cast<uint8_t>(out_first_seq + i), now);
        if (lost != 0) ack_timeouts_.fetch_add(lost, std::memory_order_relaxed);
        at_neutral_.store(out_is_neutral, std::memory_order_relaxed);
        if (stopping && out_is_neutral) stop_neutral_done = true;
        out_len = out_off = out_frames = 0;
        last_send = now;
      } else if (w < 0 && errno != EAGAIN && errno != EINTR) {
        fault(fd);
      } else if (now - out_since > to_ns(params_.write_stall_s)) {
        fault(fd);  // the board stopped draining the link
      }
    }
    if (stopping && (stop_neutral_done || fd < 0)) break;
    if (const uint64_t late = pending.expire(now, to_ns(params_.ack_timeout_s)); late != 0)
      ack_timeouts_.fetch_add(late, std::memory_order_relaxed);

    // wait for board bytes, room to write, a wake-up from the loop, or the next heartbeat/retry
    pollfd pfd[2] = {{wake_fd_, POLLIN, 0}, {fd, static_cast<short>(POLLIN | (out_len > out_off ? POLLOUT : 0)), 0}};
    const int timeout_ms = stopping ? 5 : 10;
    const int n = ::poll(pfd, fd >= 0 ? 2 : 1, timeout_ms);
    if (n <= 0) continue;
    if (pfd[0].revents & POLLIN) {
      uint64_t v = 0;
      (void)!::read(wake_fd_, &v, sizeof v);
    }
    if (fd < 0) continue;
    if (pfd[1].revents & (POLLHUP | POLLERR | POLLNVAL)) {
      fault(fd);
      continue;
    }
    if (pfd[1].revents & POLLIN) {
      uint8_t buf[256];
      const ssize_t r = ::read(fd, buf, sizeof buf);
      if (r < 0 && errno != EAGAIN && errno != EINTR) {
        fault(fd);
        continue;
      }
      const uint64_t crc_before = parser.crc_errors();
      for (ssize_t i = 0; i < r; ++i) {
        if (!parser.push(buf[i])) continue;
        const wire::Frame& f = parser.frame();
        if (f.type != wire::kAck || f.length != 5) {
          rx_corrupt_.fetch_add(1, std::memory_order_relaxed);
          continue;
        }
        acks_.fetch_add(1, std::memory_order_relaxed);
        if (const uint64_t skipped = pending.acked(f.payload[1]); skipped != 0)
          ack_timeouts_.fetch_add(skipped, std::memory_order_relaxed);
        if (f.payload[2] & wire::kAckWatchdogTripped) trips_.fetch_add(1, std::memory_order_relaxed);
      }
      rx_corrupt_.fetch_add(parser.crc_errors() - crc_before, std::memory_order_relaxed);
    }
  }
  if (fd >= 0) ::close(fd);  // the NEUTRAL frame is already in the tty's queue
  connected_.store(false);
}

}  // namespace hapticd::device
