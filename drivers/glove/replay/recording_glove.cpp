#include "drivers/glove/replay/recording_glove.h"

#include <chrono>

#include "engine/core/error.h"

namespace hapticd::glove {

RecordingGlove::RecordingGlove(std::unique_ptr<GloveDriver> inner, std::filesystem::path file, double loop_rate_hz,
                               bool lossless, size_t ring_records)
    : inner_(std::move(inner)),
      file_(std::move(file)),
      rate_hz_(loop_rate_hz),
      lossless_(lossless),
      ring_(ring_records) {
  if (!inner_) throw InputError("nothing to record: no glove driver");
}

RecordingGlove::~RecordingGlove() { stop(); }

void RecordingGlove::start() {
  if (running_.load()) return;
  std::filesystem::create_directories(file_.parent_path().empty() ? "." : file_.parent_path());
  // open the file first: a bad directory fails before the hardware starts
  auto writer = std::make_shared<GloveLogWriter>(file_, GloveLogHeader{rate_hz_, inner_->describe()});
  inner_->start();
  writer->set_ranges(inner_->sensor_ranges());  // known once the glove has answered (glove.raw version 2)
  running_.store(true);
  writer_ = std::thread([this, writer] {
    try {
      GloveLogRecord r;
      for (;;) {
        const bool more = running_.load(std::memory_order_acquire);
        bool any = false;
        while (ring_.try_pop(r)) {
          writer->write(r);
          written_.fetch_add(1, std::memory_order_relaxed);
          any = true;
        }
        if (!more) break;
        if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      GloveLogRecord end;
      end.kind = GloveLogKind::kEnd;
      end.tick = tick_;
      writer->write(end);
      writer->close();
    } catch (const std::exception& e) {
      error_ = e.what();
      failed_.store(true);
      GloveLogRecord sink;
      while (ring_.try_pop(sink)) {
      }
    }
  });
}

void RecordingGlove::stop() noexcept {
  if (!running_.exchange(false)) return;
  inner_->stop();
  if (writer_.joinable()) writer_.join();
}

std::string RecordingGlove::error() const { return failed_.load() ? error_ : std::string(); }

void RecordingGlove::push(const GloveLogRecord& r) const noexcept {
  if (ring_.try_push(r)) return;
  if (!lossless_ || failed_.load(std::memory_order_relaxed)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  // offline: wait for the writer (the loop has no deadline; the log must be complete)
  while (!ring_.try_push(r)) {
    if (failed_.load(std::memory_order_relaxed)) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    std::this_thread::yield();
  }
}

int RecordingGlove::read(GloveFrame* out, int max_frames) noexcept {
  const int n = inner_->read(out, max_frames);
  if (running_.load(std::memory_order_relaxed)) {
    GloveLogRecord r;
    r.kind = GloveLogKind::kFrame;
    r.tick = tick_;
    for (int i = 0; i < n; ++i) {
      r.frame = out[i];
      push(r);
    }
  }
  ++tick_;
  return n;
}

GloveHealth RecordingGlove::health() const noexcept {
  const GloveHealth h = inner_->health();
  if (h.tracking_lost != last_lost_ && running_.load(std::memory_order_relaxed)) {
    last_lost_ = h.tracking_lost;
    GloveLogRecord r;
    r.kind = GloveLogKind::kTracking;
    r.tracking_lost = h.tracking_lost;
    r.tick = tick_ == 0 ? 0 : tick_ - 1;  // the tick whose read() this health() follows
    push(r);
  }
  return h;
}

}  // namespace hapticd::glove
