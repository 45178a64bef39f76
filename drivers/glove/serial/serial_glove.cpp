#include "drivers/glove/serial/serial_glove.h"

#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>

#include "drivers/serial/serial_port.h"
#include "engine/core/error.h"
#include "engine/core/monotonic_clock.h"

namespace hapticd::glove {
namespace {

int64_t now_ns() noexcept { return static_cast<int64_t>(monotonic_ns()); }

}  // namespace

SerialGloveParams parse_serial_spec(const std::string& spec) {
  SerialGloveParams p;
  const SerialTarget t = parse_serial_target(spec, p.baud);
  p.path = t.path;
  p.baud = t.baud;
  return p;
}

SerialGlove::SerialGlove(SerialGloveParams params)
    : params_(std::move(params)), ring_(params_.ring_frames), scratch_(1) {
  GloveDriver::set_tracking_timeout(params_.tracking_timeout_s);
  timeout_s_.store(params_.tracking_timeout_s);
}

SerialGlove::~SerialGlove() { stop(); }

void SerialGlove::set_tracking_timeout(double seconds) noexcept {
  GloveDriver::set_tracking_timeout(seconds);
  params_.tracking_timeout_s = seconds;
  timeout_s_.store(seconds);
}

std::string SerialGlove::describe() const { return "serial:" + params_.path + "@" + std::to_string(params_.baud); }

int SerialGlove::open_port() const {
  std::string error;
  return serial::open_port(params_.path, params_.baud, &error);
}

void SerialGlove::start() {
  if (running_.load()) return;
  std::string error;
  first_fd_ = serial::open_port(params_.path, params_.baud, &error);
  if (first_fd_ < 0) throw RuntimeFailure("glove: " + error);
  start_ns_ = now_ns();
  connected_.store(true);
  running_.store(true);
  reader_ = std::thread([this] { reader_main(); });
}

void SerialGlove::stop() noexcept {
  if (!running_.exchange(false)) return;
  if (reader_.joinable()) reader_.join();
  connected_.store(false);
}

uint8_t SerialGlove::send_command(uint8_t type, const std::vector<uint8_t>& args) {
  std::lock_guard<std::mutex> lock(cmd_mutex_);
  const uint8_t token = next_token_++;
  if (next_token_ == 0) next_token_ = 1;
  std::vector<uint8_t> payload{token};
  payload.insert(payload.end(), args.begin(), args.end());
  std::vector<uint8_t> frame(GW_MAX_FRAME);
  frame.resize(
      gw_encode_frame(frame.data(), frame.size(), type, payload.data(), static_cast<uint16_t>(payload.size())));
  if (frame.empty()) throw InputError("glove command too long");
  pending_.push_back(std::move(frame));
  return token;
}

void SerialGlove::flush_commands(int fd) noexcept {
  std::vector<std::vector<uint8_t>> out;
  {
    std::lock_guard<std::mutex> lock(cmd_mutex_);
    if (pending_.empty()) return;
    out.swap(pending_);
  }
  for (const auto& f : out) {
    size_t off = 0;
    // a command is a few bytes: the tty accepts it at once unless the port is gone
    for (int tries = 0; off < f.size() && tries < 100; ++tries) {
      const ssize_t w = ::write(fd, f.data() + off, f.size() - off);
      if (w > 0) {
        off += static_cast<size_t>(w);
      } else if (w < 0 && errno != EAGAIN && errno != EINTR) {
        break;
      } else {
        ::usleep(1000);
      }
    }
  }
}

void SerialGlove::handle_frame(const uint8_t* frame, size_t len, int64_t t_ns) noexcept {
  const uint8_t type = gw_frame_type(frame);
  if (type == GW_T_DATA) {
    GloveFrame& f = scratch_[0];
    if (!decode_data_frame(frame, len, f)) {
      ++payload_corrupt_;
      return;
    }
    const SequenceUnwrapper::Result r =
        unwrap_.update(static_cast<uint16_t>(f.sequence), static_cast<uint32_t>(f.glove_time_us));
    f.sequence = r.sequence;
    f.glove_time_us = r.time_us;
    f.host_time_ns = t_ns;
    if (r.gap) dropped_.fetch_add(r.gap, std::memory_order_relaxed);
    if (!ring_.try_push(f)) ring_full_.fetch_add(1, std::memory_order_relaxed);
    received_.fetch_add(1, std::memory_order_relaxed);
    last_frame_ns_.store(t_ns, std::memory_order_release);
  } else if (type == GW_T_ACK || type == GW_T_IDENTITY) {
    last_ack_token_.store(gw_frame_payload(frame)[0], std::memory_order_relaxed);
    acks_.fetch_add(1, std::memory_order_relaxed);
  }
  // host → glove types echoed back (a loopback cable) are ignored
}

void SerialGlove::reader_main() noexcept {
  int fd = first_fd_;
  first_fd_ = -1;
  if (params_.send_start) send_command(GW_T_CMD_START);
  std::array<uint8_t, 4096> buf{};
  const auto reopen = std::chrono::duration<double>(params_.reopen_interval_s);
  auto disconnect = [&] {
    ::close(fd);
    fd = -1;
    connected_.store(false);
    parser_.reset();  // a half frame from the old port must not join the new one
  };
  while (running_.load(std::memory_order_relaxed)) {
    if (fd < 0) {
      const auto until = std::chrono::steady_clock::now() + reopen;
      while (running_.load(std::memory_order_relaxed) && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (!running_.load()) break;
      fd = open_port();
      if (fd >= 0) {
        unwrap_.reset();  // a replugged Nano reboots: its sequence starts again
        reconnects_.fetch_add(1, std::memory_order_relaxed);
        connected_.store(true);
        if (params_.send_start) send_command(GW_T_CMD_START);
      }
      continue;
    }
    flush_commands(fd);
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, 10);
    if (r < 0) {
      if (errno == EINTR) continue;
      disconnect();
      continue;
    }
    if (r == 0) continue;
    bool gone = (p.revents & (POLLERR | POLLNVAL)) != 0;
    if (p.revents & (POLLIN | POLLHUP)) {
      const ssize_t n = ::read(fd, buf.data(), buf.size());
      const int64_t t = now_ns();
      if (n > 0) {
        parser_.feed(buf.data(), static_cast<size_t>(n),
                     [&](const uint8_t* f, size_t len) { handle_frame(f, len, t); });
        corrupt_.store(parser_.stats().frames_corrupt + payload_corrupt_, std::memory_order_relaxed);
        discarded_.store(parser_.stats().bytes_discarded, std::memory_order_relaxed);
      } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
        gone = true;  // EIO: the pty master closed / the USB device vanished
      }
    }
    if (gone) disconnect();
  }
  if (fd >= 0) {
    // best effort: tell the glove to stop streaming
    std::vector<uint8_t> stop_frame(GW_OVERHEAD_BYTES + 1);
    const uint8_t token = 0;
    gw_encode_frame(stop_frame.data(), stop_frame.size(), GW_T_CMD_STOP, &token, 1);
    [[maybe_unused]] const ssize_t w = ::write(fd, stop_frame.data(), stop_frame.size());
    ::close(fd);
  }
}

int SerialGlove::read(GloveFrame* out, int max_frames) noexcept {
  const size_t n = ring_.size();
  if (n == 0 || max_frames <= 0) return 0;
  const size_t take = std::min(n, static_cast<size_t>(max_frames));
  GloveFrame skipped;
  for (size_t i = take; i < n; ++i) {  // older than the newest max_frames: accounted, then dropped
    ring_.try_pop(skipped);
    account_sensors(loop_health_, skipped);
    ++loop_health_.frames_overrun;
  }
  for (size_t i = 0; i < take; ++i) {
    ring_.try_pop(out[i]);
    account_sensors(loop_health_, out[i]);
  }
  return static_cast<int>(take);
}

GloveHealth SerialGlove::health() const noexcept {
  GloveHealth h = loop_health_;
  h.frames_received = received_.load(std::memory_order_relaxed);
  h.frames_dropped = dropped_.load(std::memory_order_relaxed);
  h.frames_corrupt = corrupt_.load(std::memory_order_relaxed);
  h.bytes_discarded = discarded_.load(std::memory_order_relaxed);
  h.frames_overrun += ring_full_.load(std::memory_order_relaxed);
  h.reconnects = reconnects_.load(std::memory_order_relaxed);
  h.connected = connected_.load(std::memory_order_relaxed);
  const int64_t last = last_frame_ns_.load(std::memory_order_acquire);
  const int64_t since = running_.load(std::memory_order_relaxed) ? now_ns() - (last ? last : start_ns_) : 0;
  h.seconds_since_last_frame = static_cast<double>(since) * 1e-9;
  h.tracking_lost = !h.connected || h.seconds_since_last_frame > timeout_s_.load(std::memory_order_relaxed);
  return h;
}

}  // namespace hapticd::glove
