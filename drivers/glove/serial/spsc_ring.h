// Single-producer single-consumer ring of trivially copyable values: the serial reader thread pushes
// decoded frames, the loop's read() pops them. Lock-free, allocation-free after construction.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <type_traits>

namespace hapticd::glove {

template <class T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  // capacity is rounded up to a power of two.
  explicit SpscRing(size_t capacity) {
    size_t c = 1;
    while (c < capacity) c <<= 1;
    mask_ = c - 1;
    slots_ = std::make_unique<T[]>(c);
  }
  size_t capacity() const noexcept { return mask_ + 1; }

  // Producer. False when full (the value is not stored).
  bool push(const T& v) noexcept {
    const size_t t = tail_.load(std::memory_order_relaxed);
    if (t - head_.load(std::memory_order_acquire) > mask_) return false;
    slots_[t & mask_] = v;
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }
  // Consumer.
  size_t size() const noexcept {
    return tail_.load(std::memory_order_acquire) - head_.load(std::memory_order_relaxed);
  }
  bool pop(T& out) noexcept {
    const size_t h = head_.load(std::memory_order_relaxed);
    if (h == tail_.load(std::memory_order_acquire)) return false;
    out = slots_[h & mask_];
    head_.store(h + 1, std::memory_order_release);
    return true;
  }
  // Consumer: drops n values without copying them.
  void skip(size_t n) noexcept { head_.store(head_.load(std::memory_order_relaxed) + n, std::memory_order_release); }

 private:
  std::unique_ptr<T[]> slots_;
  size_t mask_ = 0;
  alignas(64) std::atomic<size_t> head_{0};
  alignas(64) std::atomic<size_t> tail_{0};
};

}  // namespace hapticd::glove
