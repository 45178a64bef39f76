#include "drivers/glove/serial/serial_glove.h"

#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "drivers/serial/serial_port.h"
#include "engine/core/error.h"
#include "engine/core/monotonic_clock.h"

namespace hapticd::glove {
namespace {

int64_t now_ns() noexcept { return static_cast<int64_t>(monotonic_ns()); }

constexpr const char* kAckResults[] = {"ok", "bad argument", "unknown command", "busy"};

SensorRanges ranges_of(const gw_identity& id) {
  SensorRanges r;
  r.acc = static_cast<AccRange>(id.acc_range);
  r.gyro = static_cast<GyroRange>(id.gyro_range);
  r.mag = static_cast<MagGain>(id.mag_gain);
  return r;
}

bool same_ranges(const SensorRanges& a, const SensorRanges& b) {
  return a.acc == b.acc && a.gyro == b.gyro && a.mag == b.mag;
}

// An identity's range codes are the SET_RANGES codes: 0..3, 0..3, 0..7.
bool valid_codes(const gw_identity& id) { return id.acc_range <= 3 && id.gyro_range <= 3 && id.mag_gain <= 7; }

std::vector<uint8_t> range_args(const SensorRanges& r) {
  return {static_cast<uint8_t>(r.acc), static_cast<uint8_t>(r.gyro), static_cast<uint8_t>(r.mag)};
}

}  // namespace

namespace {
constexpr std::array<const char*, 8> kMagGainNames = {"0.88", "1.3", "1.9", "2.5", "4.0", "4.7", "5.6", "8.1"};
constexpr std::array<double, 8> kMagGains_Ga = {0.88, 1.3, 1.9, 2.5, 4.0, 4.7, 5.6, 8.1};
}  // namespace

std::string describe_ranges(const SensorRanges& r) {
  const int acc = 2 << static_cast<int>(r.acc);
  const int gyro = 250 << static_cast<int>(r.gyro);
  return "±" + std::to_string(acc) + " g, ±" + std::to_string(gyro) + " °/s, ±" +
         kMagGainNames[static_cast<size_t>(r.mag) & 7u] + " Ga";
}

AccRange acc_range_from_g(double g) {
  for (int i = 0; i < 4; ++i)
    if (g == static_cast<double>(2 << i)) return static_cast<AccRange>(i);
  throw InputError("glove option 'acc_range_g': one of 2, 4, 8, 16 (got " + std::to_string(g) + ")");
}

GyroRange gyro_range_from_dps(double dps) {
  for (int i = 0; i < 4; ++i)
    if (dps == static_cast<double>(250 << i)) return static_cast<GyroRange>(i);
  throw InputError("glove option 'gyro_range_dps': one of 250, 500, 1000, 2000 (got " + std::to_string(dps) + ")");
}

MagGain mag_gain_from_Ga(double ga) {
  for (size_t i = 0; i < kMagGains_Ga.size(); ++i)
    if (std::abs(ga - kMagGains_Ga[i]) < 1e-9) return static_cast<MagGain>(i);
  throw InputError("glove option 'mag_gain_Ga': one of 0.88, 1.3, 1.9, 2.5, 4.0, 4.7, 5.6, 8.1 (got " +
                   std::to_string(ga) + ")");
}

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
  if (params_.identify) {
    try {
      handshake(first_fd_);
    } catch (...) {
      ::close(first_fd_);
      first_fd_ = -1;
      throw;
    }
  } else if (params_.ranges.acc && params_.ranges.gyro && params_.ranges.mag) {
    in_use_ = SensorRanges{*params_.ranges.acc, *params_.ranges.gyro, *params_.ranges.mag};
  }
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

uint8_t SerialGlove::take_token() {
  std::lock_guard<std::mutex> lock(cmd_mutex_);
  const uint8_t token = next_token_++;
  if (next_token_ == 0) next_token_ = 1;
  return token;
}

std::vector<uint8_t> SerialGlove::ask(int fd, uint8_t type, const std::vector<uint8_t>& args, uint8_t answer_type) {
  const char* what = type == GW_T_CMD_IDENTIFY ? "IDENTIFY" : "SET_RANGES";
  for (int attempt = 0; attempt < params_.answer_tries; ++attempt) {
    const uint8_t token = take_token();  // a new token per try: a late answer to an old try is ignored
    std::vector<uint8_t> payload{token};
    payload.insert(payload.end(), args.begin(), args.end());
    std::array<uint8_t, GW_MAX_FRAME> cmd{};
    const size_t n =
        gw_encode_frame(cmd.data(), cmd.size(), type, payload.data(), static_cast<uint16_t>(payload.size()));
    if (::write(fd, cmd.data(), n) != static_cast<ssize_t>(n))
      throw RuntimeFailure("glove " + params_.path + ": cannot send " + what);
    const int64_t deadline = now_ns() + static_cast<int64_t>(params_.answer_timeout_s * 1e9);
    std::array<uint8_t, 4096> buf{};
    std::vector<uint8_t> answer;
    while (answer.empty() && now_ns() < deadline) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 10) <= 0) continue;
      const ssize_t got = ::read(fd, buf.data(), buf.size());
      if (got <= 0) continue;
      parser_.feed(buf.data(), static_cast<size_t>(got), [&](const uint8_t* f, size_t len) {
        // DATA before START is ignored: the glove streams from power-on (PROTOCOL.md Start-up)
        if (answer.empty() && gw_frame_type(f) == answer_type && gw_frame_payload(f)[0] == token)
          answer.assign(f, f + len);
      });
    }
    if (!answer.empty()) return answer;
  }
  char each[32];
  std::snprintf(each, sizeof each, "%g", params_.answer_timeout_s);
  throw RuntimeFailure(
      "glove " + params_.path + ": no answer to " + what + " (" + std::to_string(params_.answer_tries) + " tries, " +
      each + " s each): is it a hapticd glove (firmware 1.1 or later) at " + std::to_string(params_.baud) + " baud?");
}

void SerialGlove::handshake(int fd) {
  gw_identity id{};
  auto identify = [&] {
    const std::vector<uint8_t> f = ask(fd, GW_T_CMD_IDENTIFY, {}, GW_T_IDENTITY);
    gw_decode_identity(gw_frame_payload(f.data()), gw_frame_payload_len(f.data()), &id);
    if (id.ranges_known && !valid_codes(id))
      throw RuntimeFailure("glove " + params_.path + ": IDENTITY reports impossible range codes " +
                           std::to_string(id.acc_range) + ", " + std::to_string(id.gyro_range) + ", " +
                           std::to_string(id.mag_gain));
  };
  identify();
  const RangeRequest& req = params_.ranges;
  const bool known = id.ranges_known != 0;
  const SensorRanges reported = known ? ranges_of(id) : SensorRanges{};
  if (!req.any()) {
    if (!known)
      throw RuntimeFailure("glove " + params_.path + ": firmware " + std::to_string(id.fw_major) + "." +
                           std::to_string(id.fw_minor) +
                           " does not report its ranges; flash firmware 1.1 or set glove.options acc_range_g, "
                           "gyro_range_dps and mag_gain_Ga");
    in_use_ = reported;
    return;
  }
  if (!known && !(req.acc && req.gyro && req.mag))
    throw RuntimeFailure("glove " + params_.path +
                         ": firmware 1.0 does not report its ranges, so glove.options must set all three of "
                         "acc_range_g, gyro_range_dps and mag_gain_Ga (or flash firmware 1.1)");
  SensorRanges want = reported;
  if (req.acc) want.acc = *req.acc;
  if (req.gyro) want.gyro = *req.gyro;
  if (req.mag) want.mag = *req.mag;
  if (known && same_ranges(want, reported)) {
    in_use_ = reported;
    return;
  }
  const std::vector<uint8_t> ack = ask(fd, GW_T_CMD_SET_RANGES, range_args(want), GW_T_ACK);
  const uint8_t result = gw_frame_payload(ack.data())[2];
  if (result != GW_ACK_OK)
    throw RuntimeFailure("glove " + params_.path + " refused SET_RANGES " + describe_ranges(want) + " (" +
                         (result < 4 ? kAckResults[result] : "result " + std::to_string(result)) + "); it reports " +
                         (known ? describe_ranges(reported) : std::string("no ranges (firmware 1.0)")));
  if (!known) {
    in_use_ = want;  // firmware 1.0 acknowledged: the ranges are the ones it accepted
    return;
  }
  identify();
  if (!same_ranges(ranges_of(id), want))
    throw RuntimeFailure("glove " + params_.path + " reports " + describe_ranges(ranges_of(id)) +
                         " after SET_RANGES; the scene requested " + describe_ranges(want));
  in_use_ = want;
}

void SerialGlove::reconfirm() noexcept {
  // a rebooted glove has its default ranges: set ours again, and drop DATA until IDENTITY confirms
  confirmed_.store(false, std::memory_order_relaxed);
  try {
    if (params_.ranges.any() && in_use_) send_command(GW_T_CMD_SET_RANGES, range_args(*in_use_));
    send_command(GW_T_CMD_IDENTIFY);
  } catch (...) {  // out of memory queueing a command: the next reopen or restart tries again
  }
}

void SerialGlove::on_identity(const uint8_t* frame) noexcept {
  gw_identity id{};
  if (!gw_decode_identity(gw_frame_payload(frame), gw_frame_payload_len(frame), &id)) return;
  const bool ok = !id.ranges_known || !in_use_ || same_ranges(ranges_of(id), *in_use_);
  mismatch_.store(!ok, std::memory_order_relaxed);
  confirmed_.store(ok, std::memory_order_relaxed);
}

uint8_t SerialGlove::send_command(uint8_t type, const std::vector<uint8_t>& args) {
  const uint8_t token = take_token();
  std::lock_guard<std::mutex> lock(cmd_mutex_);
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
    if (r.gap) dropped_.fetch_add(r.gap, std::memory_order_relaxed);
    if (r.restarted && params_.identify) reconfirm();  // a watchdog reset: the glove is back at its defaults
    if (!confirmed_.load(std::memory_order_relaxed)) {
      dropped_.fetch_add(1, std::memory_order_relaxed);  // ranges not confirmed since the reopen or restart
      return;
    }
    f.sequence = r.sequence;
    f.glove_time_us = r.time_us;
    f.host_time_ns = t_ns;
    if (!ring_.try_push(f)) ring_full_.fetch_add(1, std::memory_order_relaxed);
    received_.fetch_add(1, std::memory_order_relaxed);
    // a frame without sensors proves the link, not the hand: it does not hold off the tracking timeout
    if (f.sensor_count > 0) last_frame_ns_.store(t_ns, std::memory_order_release);
  } else if (type == GW_T_ACK || type == GW_T_IDENTITY) {
    if (type == GW_T_IDENTITY) on_identity(frame);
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
        if (params_.identify) reconfirm();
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
  h.tracking_lost = !h.connected || h.seconds_since_last_frame > timeout_s_.load(std::memory_order_relaxed) ||
                    mismatch_.load(std::memory_order_relaxed);
  return h;
}

}  // namespace hapticd::glove
