// A lock-free single-producer single-consumer ring of fixed-width rows of doubles: the loop thread
// fills a row in place, the writer thread drains it. Width and depth are fixed at construction.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hapticd::record {

class RowRing {
 public:
  RowRing(std::size_t width, std::size_t min_rows) : width_(width), rows_(round_up_pow2(min_rows)), buf_(width_ * rows_, 0.0) {}
  RowRing(const RowRing&) = delete;
  RowRing& operator=(const RowRing&) = delete;

  std::size_t width() const noexcept { return width_; }
  std::size_t capacity() const noexcept { return rows_; }

  // Producer: a row to fill, or nullptr when full; then commit_push().
  double* try_begin_push() noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= rows_) return nullptr;
    return &buf_[(head & (rows_ - 1)) * width_];
  }
  void commit_push() noexcept { head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

  // Consumer: the oldest row, or nullptr when empty; then pop().
  const double* front() const noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return nullptr;
    return &buf_[(tail & (rows_ - 1)) * width_];
  }
  void pop() noexcept { tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

 private:
  static std::size_t round_up_pow2(std::size_t n) {
    std::size_t c = 2;
    while (c < n) c <<= 1;
    return c;
  }
  const std::size_t width_;
  const std::size_t rows_;
  std::vector<double> buf_;
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
};

}  // namespace hapticd::record
