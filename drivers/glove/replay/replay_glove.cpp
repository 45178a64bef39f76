#include "drivers/glove/replay/replay_glove.h"

#include <cmath>

#include "engine/core/error.h"

namespace hapticd::glove {

ReplayGlove::ReplayGlove(const std::filesystem::path& file, double loop_rate_hz, bool repeat)
    : file_(file), rate_hz_(loop_rate_hz), repeat_(repeat) {
  bool truncated = false;
  log_ = read_glove_log(file, &truncated);
  if (!(rate_hz_ > 0.0)) throw InputError(describe() + ": the replaying loop's rate must be > 0 Hz");
  if (!(log_.header.loop_rate_hz > 0.0)) throw InputError(file.string() + ": the glove log has no loop rate");
  end_tick_ = 0;
  bool has_end = false;
  for (const GloveLogRecord& r : log_.records) {
    if (r.kind == GloveLogKind::kEnd) {
      end_tick_ = r.tick;
      has_end = true;
    } else if (!has_end && r.tick + 1 > end_tick_) {
      end_tick_ = r.tick + 1;  // a log cut short (the run was killed) ends after its last record
    }
  }
  health_.connected = false;
}

void ReplayGlove::start() {
  next_ = 0;
  calls_ = 0;
  base_call_ = 0;
  any_frame_ = false;
  recorded_lost_ = false;
  health_ = GloveHealth{};
  health_.connected = true;
}

uint64_t ReplayGlove::recorded_tick(uint64_t k) const noexcept {
  if (rate_hz_ == log_.header.loop_rate_hz) return k;
  return static_cast<uint64_t>(std::floor(static_cast<double>(k) * log_.header.loop_rate_hz / rate_hz_ + 1e-9));
}

int ReplayGlove::read(GloveFrame* out, int max_frames) noexcept {
  uint64_t k = recorded_tick(calls_ - base_call_);
  if (repeat_ && k >= end_tick_ && end_tick_ > 0) {
    base_call_ = calls_;
    next_ = 0;
    k = 0;
    recorded_lost_ = false;
  }
  ++calls_;
  int n = 0;
  bool frame_lost = false;  // a frame of this tick was recorded with its tracking-lost flag set
  while (next_ < log_.records.size() && log_.records[next_].tick <= k) {
    const GloveLogRecord& r = log_.records[next_++];
    if (r.kind == GloveLogKind::kTracking) {
      recorded_lost_ = r.tracking_lost;
    } else if (r.kind == GloveLogKind::kFrame) {
      frame_lost = frame_lost || r.tracking_lost;
      if (n < max_frames) {
        out[n++] = r.frame;
      } else {
        ++health_.frames_overrun;  // a smaller max_frames than the recording's: keep the newest
        if (n > 0) {               // (max_frames 0: keep nothing, write nothing)
          for (int i = 1; i < n; ++i) out[i - 1] = out[i];
          out[n - 1] = r.frame;
        }
      }
      account_sensors(health_, r.frame);
      ++health_.frames_received;
    }
  }
  if (n > 0) {
    any_frame_ = true;
    last_frame_call_ = calls_ - 1;
  }
  health_.seconds_since_last_frame = any_frame_ ? static_cast<double>(calls_ - 1 - last_frame_call_) / rate_hz_
                                                : static_cast<double>(calls_) / rate_hz_;
  // every lost signal counts the same: the recorded state, or a frame flagged lost (this tick only)
  health_.tracking_lost = recorded_lost_ || frame_lost;
  if (k >= end_tick_) {  // past the recording: the glove is gone
    health_.connected = false;
    health_.tracking_lost = true;
  }
  return n;
}

}  // namespace hapticd::glove
