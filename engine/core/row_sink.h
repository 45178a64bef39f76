// A destination for fixed-width rows of doubles, filled on the real-time thread: what a driver hands a
// recording without knowing it (the simulated glove's ground truth → the run recorder's truth.bin,
// engine/record/recorder.h `SideLog`). An implementation never blocks for long, allocates, locks or
// throws in begin_row()/commit_row().
#pragma once

#include <cstddef>

namespace hapticd {

class RowSink {
 public:
  virtual ~RowSink() = default;
  // width() doubles to fill in place, then commit_row(); nullptr when there is no room (the row is
  // dropped and counted by the sink; do not commit).
  virtual double* begin_row() noexcept = 0;
  virtual void commit_row() noexcept = 0;
  virtual std::size_t width() const noexcept = 0;
};

}  // namespace hapticd
