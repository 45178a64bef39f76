// The one bounded, lock-free, single-producer single-consumer ring (wait-free on both sides). One
// thread pushes, one thread pops: client commands (DDS listener → loop), glove frames (serial reader →
// loop), servo commands (loop → serial writer), recorded rows and glove-log records (loop → writer).
// Capacity is fixed at construction and rounded up to a power of two (at least 2); nothing allocates,
// locks or throws after construction. A slot holds `width` values of T (1 by default; a recorder row is
// one slot of width doubles) and is copied by plain assignment, so T must be trivially copyable.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>

namespace hapticd {

// Keeps the producer's and consumer's indices on separate cache lines (no false sharing).
inline constexpr std::size_t kCacheLine_B = 64;

template <typename T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "SpscRing slots are copied by assignment");

 public:
  // Holds at least min_capacity slots of `width` values each.
  explicit SpscRing(std::size_t min_capacity, std::size_t width = 1)
      : capacity_(round_up_pow2(min_capacity)),
        mask_(capacity_ - 1),
        width_(width == 0 ? 1 : width),
        slots_(std::make_unique<T[]>(capacity_ * width_)) {}
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // ---- producer
  // False when full (the item is not queued).
  bool try_push(const T& item) noexcept {
    T* slot = try_begin_push();
    if (slot == nullptr) return false;
    *slot = item;
    commit_push();
    return true;
  }
  // The next free slot to fill in place (width values), or nullptr when full; then commit_push().
  T* try_begin_push() noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ >= capacity_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ >= capacity_) return nullptr;
    }
    return &slots_[(head & mask_) * width_];
  }
  void commit_push() noexcept { head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

  // ---- consumer
  // False when empty.
  bool try_pop(T& out) noexcept {
    const T* slot = front();
    if (slot == nullptr) return false;
    out = *slot;
    pop();
    return true;
  }
  // The oldest slot (width values), or nullptr when empty; then pop().
  const T* front() noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return nullptr;
    }
    return &slots_[(tail & mask_) * width_];
  }
  void pop() noexcept { tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

  // Approximate when called concurrently; exact from the consumer for what it may pop.
  std::size_t size() const noexcept {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire));
  }
  bool empty() const noexcept { return size() == 0; }
  std::size_t capacity() const noexcept { return capacity_; }
  std::size_t width() const noexcept { return width_; }

 private:
  static std::size_t round_up_pow2(std::size_t n) {
    std::size_t c = 2;
    while (c < n) c <<= 1;
    return c;
  }

  const std::size_t capacity_;
  const std::size_t mask_;
  const std::size_t width_;
  std::unique_ptr<T[]> slots_;
  // 64-bit counters never wrap in practice (2^64 items); index = counter & mask.
  alignas(kCacheLine_B) std::atomic<std::uint64_t> head_{0};  // written by the producer
  std::uint64_t tail_cache_ = 0;                              // producer's view of tail_
  alignas(kCacheLine_B) std::atomic<std::uint64_t> tail_{0};  // written by the consumer
  std::uint64_t head_cache_ = 0;                              // consumer's view of head_
};

}  // namespace hapticd
