#include "tests/drivers/glove/pty_glove.h"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <stdexcept>

#include "drivers/glove/serial/protocol.h"

namespace hapticd::glove::test {

PtyGlove::PtyGlove(std::string link_path, uint32_t seed) : link_(std::move(link_path)), rng_(seed) { open_pty(); }

PtyGlove::~PtyGlove() {
  close_pty();
  ::unlink(link_.c_str());
}

std::string PtyGlove::slave_name() const { return slave_name_; }

void PtyGlove::open_pty() {
  termios raw{};
  cfmakeraw(&raw);
  char name[256] = {};
  if (openpty(&master_, &slave_, name, &raw, nullptr) != 0) throw std::runtime_error("openpty failed");
  slave_name_ = name;
  // point the link at the new slave atomically (a replug looks like the same /dev path coming back)
  const std::string tmp = link_ + ".tmp";
  ::unlink(tmp.c_str());
  if (::symlink(slave_name_.c_str(), tmp.c_str()) != 0 || ::rename(tmp.c_str(), link_.c_str()) != 0)
    throw std::runtime_error("cannot link " + link_);
  pace_t0_ = std::chrono::steady_clock::now();
  paced_bytes_ = 0;
  answering_.store(true);
  answer_ = std::thread([this] { answer_main(); });
}

void PtyGlove::close_pty() {
  answering_.store(false);
  if (answer_.joinable()) answer_.join();
  std::lock_guard<std::mutex> lock(write_mutex_);
  if (master_ >= 0) ::close(master_);
  if (slave_ >= 0) ::close(slave_);
  master_ = slave_ = -1;
}

void PtyGlove::unplug() {
  close_pty();
  ::unlink(link_.c_str());
}

void PtyGlove::replug() {
  if (master_ < 0) open_pty();
}

int PtyGlove::commands_received(uint8_t type) const {
  std::lock_guard<std::mutex> lock(cmd_mutex_);
  return cmd_counts_[type];
}

void PtyGlove::answer_main() {
  FrameParser parser;
  uint8_t buf[512];
  while (answering_.load()) {
    pollfd p{master_, POLLIN, 0};
    if (::poll(&p, 1, 5) <= 0 || !(p.revents & POLLIN)) continue;
    const ssize_t n = ::read(master_, buf, sizeof buf);
    if (n <= 0) continue;
    parser.feed(buf, static_cast<size_t>(n), [&](const uint8_t* f, size_t) {
      const uint8_t type = gw_frame_type(f);
      const uint8_t token = gw_frame_payload(f)[0];
      {
        std::lock_guard<std::mutex> lock(cmd_mutex_);
        ++cmd_counts_[type];
      }
      uint8_t out[GW_MAX_FRAME];
      size_t len = 0;
      if (type == GW_T_CMD_IDENTIFY) {
        gw_identity id{};
        id.token = token;
        id.fw_major = 1;
        id.sensor_count = 12;
        id.sensor_mask = 0x0FFF;
        id.frame_rate_hz = 100;
        id.acc_range = acc_range_;
        id.gyro_range = gyro_range_;
        id.mag_gain = mag_gain_;
        len = gw_encode_identity(out, sizeof out, &id);
        if (identity_v10_) {  // firmware 1.0: the same frame without the three range bytes
          const uint8_t* pl = out + GW_HEADER_BYTES;
          len = gw_encode_frame(out, sizeof out, GW_T_IDENTITY,
                                std::vector<uint8_t>(pl, pl + GW_IDENTITY_V10_BYTES).data(), GW_IDENTITY_V10_BYTES);
        }
      } else if (type == GW_T_CMD_SET_RANGES) {
        const uint8_t* a = gw_frame_payload(f);
        const bool valid = a[1] <= 3 && a[2] <= 3 && a[3] <= 7;
        const OnSetRanges m = on_set_ranges_;
        if (valid && m == OnSetRanges::kApply) set_ranges(a[1], a[2], a[3]);
        len = gw_encode_ack(out, sizeof out, token, type,
                            valid && m != OnSetRanges::kRefuse ? GW_ACK_OK : GW_ACK_BAD_ARGUMENT);
      } else if (type >= 0x10) {
        len =
            gw_encode_ack(out, sizeof out, token, type, type <= GW_T_CMD_IDENTIFY ? GW_ACK_OK : GW_ACK_UNKNOWN_COMMAND);
      }
      if (len) {
        std::lock_guard<std::mutex> frame_lock(frame_mutex_);
        std::lock_guard<std::mutex> lock(write_mutex_);
        if (master_ >= 0) [[maybe_unused]]
          ssize_t w = ::write(master_, out, len);
      }
    });
  }
}

std::vector<uint8_t> PtyGlove::encode(const GloveFrame& f) {
  std::vector<uint8_t> out(GW_MAX_FRAME);
  out.resize(encode_data_frame(f, out.data(), out.size()));
  return out;
}

void PtyGlove::write_all(const uint8_t* p, size_t n) {
  size_t off = 0;
  while (off < n) {
    ssize_t w;
    {
      std::lock_guard<std::mutex> lock(write_mutex_);
      if (master_ < 0) return;  // unplugged: bytes go nowhere
      w = ::write(master_, p + off, n - off);
    }
    if (w > 0) {
      off += static_cast<size_t>(w);
    } else if (w < 0 && errno != EAGAIN && errno != EINTR) {
      return;
    } else {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
}

void PtyGlove::send_bytes(const std::vector<uint8_t>& bytes) {
  std::lock_guard<std::mutex> frame_lock(frame_mutex_);
  if (pace_baud_ <= 0) {
    write_all(bytes.data(), bytes.size());
    return;
  }
  // absolute schedule: byte k leaves at t0 + 10·k/baud, written in chunks of about 1 ms
  const size_t chunk = std::max<size_t>(1, static_cast<size_t>(pace_baud_ / 10 / 1000));
  for (size_t off = 0; off < bytes.size(); off += chunk) {
    const size_t n = std::min(chunk, bytes.size() - off);
    const auto due = pace_t0_ + std::chrono::nanoseconds(
                                    static_cast<int64_t>(1e9 * 10.0 * static_cast<double>(paced_bytes_) / pace_baud_));
    const auto now = std::chrono::steady_clock::now();
    if (due > now)
      std::this_thread::sleep_until(due);
    else if (now - due > std::chrono::milliseconds(50))
      pace_t0_ += now - due;  // we were descheduled: don't burst
    write_all(bytes.data() + off, n);
    paced_bytes_ += n;
  }
}

bool PtyGlove::send_frame(const GloveFrame& f, const ByteFaults& faults) {
  const std::vector<uint8_t> clean = encode(f);
  if (faults.flip_per_byte <= 0 && faults.drop_per_byte <= 0 && faults.insert_per_byte <= 0) {
    send_bytes(clean);
    return true;
  }
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<uint8_t> out;
  bool intact = true;
  for (uint8_t b : clean) {
    if (u(rng_) < faults.insert_per_byte) {
      out.push_back(static_cast<uint8_t>(rng_()));
      intact = false;
    }
    if (u(rng_) < faults.drop_per_byte) {
      intact = false;
      continue;
    }
    if (u(rng_) < faults.flip_per_byte) {
      b ^= static_cast<uint8_t>(1u << (rng_() % 8));
      intact = false;
    }
    out.push_back(b);
  }
  send_bytes(out);
  return intact;
}

void PtyGlove::send_truncated(const GloveFrame& f, size_t keep) {
  std::vector<uint8_t> b = encode(f);
  b.resize(std::min(keep, b.size()));
  send_bytes(b);
}

}  // namespace hapticd::glove::test
