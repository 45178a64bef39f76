// A bounded, lock-free, single-producer single-consumer queue (wait-free on both sides).
// One thread pushes (e.g. the DDS listener), one thread pops (the loop, at the start of a tick).
// Capacity is fixed at construction and rounded up to a power of two; push and pop never allocate,
// lock or throw. T must be trivially copyable: a slot is overwritten by plain assignment.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>

namespace hapticd::loop {

// Keeps the producer's and consumer's indices on separate cache lines (no false sharing).
inline constexpr std::size_t kCacheLine_B = 64;

template <typename T>
class SpscQueue {
  static_assert(std::is_trivially_copyable_v<T>, "SpscQueue slots are copied by assignment");

 public:
  // Holds at least min_capacity items (rounded up to a power of two, at least 2).
  explicit SpscQueue(std::size_t min_capacity) : capacity_(round_up_pow2(min_capacity)), mask_(capacity_ - 1),
                                                 slots_(std::make_unique<T[]>(capacity_)) {}
  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;

  // Producer side. False when full (the item is not queued).
  bool try_push(const T& item) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ >= capacity_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ >= capacity_) return false;
    }
    slots_[head & mask_] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer side. False when empty.
  bool try_pop(T& out) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return false;
    }
    out = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Approximate when called concurrently; exact when both sides are idle.
  std::size_t size() const noexcept {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire));
  }
  bool empty() const noexcept { return size() == 0; }
  std::size_t capacity() const noexcept { return capacity_; }

 private:
  static std::size_t round_up_pow2(std::size_t n) {
    std::size_t c = 2;
    while (c < n) c <<= 1;
    return c;
  }

  const std::size_t capacity_;
  const std::size_t mask_;
  std::unique_ptr<T[]> slots_;
  // 64-bit counters never wrap in practice (2^64 items); index = counter & mask.
  alignas(kCacheLine_B) std::atomic<std::uint64_t> head_{0};  // written by the producer
  std::uint64_t tail_cache_ = 0;                               // producer's view of tail_
  alignas(kCacheLine_B) std::atomic<std::uint64_t> tail_{0};  // written by the consumer
  std::uint64_t head_cache_ = 0;                               // consumer's view of head_
};

}  // namespace hapticd::loop
