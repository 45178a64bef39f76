// Latest-value handoff between exactly one producer thread and one consumer thread (a triple buffer).
// The producer never blocks, locks or allocates: publish() copies into a free slot and swaps it in.
// The consumer takes the newest value published since its last take(); older ones are skipped.
// Used to hand the loop's per-tick snapshot to the DDS publisher.
#pragma once

#include <atomic>
#include <cstdint>

namespace hapticd {

template <typename T>
class LatestValue {
 public:
  // Producer side. Real-time safe (T's copy assignment must be too: use plain fixed-size structs).
  void publish(const T& value) noexcept {
    slots_[back_] = value;
    const uint32_t prev = middle_.exchange(back_ | kFreshBit, std::memory_order_acq_rel);
    back_ = prev & kIndexMask;
    version_.fetch_add(1, std::memory_order_release);
    version_.notify_one();  // futex wake only when the consumer waits: no lock
  }

  // Consumer side: copies the newest value into out and returns true if one arrived since the last take.
  bool take(T& out) noexcept {
    if ((middle_.load(std::memory_order_acquire) & kFreshBit) == 0) return false;
    const uint32_t prev = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = prev & kIndexMask;
    out = slots_[front_];
    return true;
  }

  // Consumer side: blocks until the version differs from seen (or wake() is called).
  uint32_t wait_for_change(uint32_t seen) const noexcept {
    version_.wait(seen, std::memory_order_acquire);
    return version_.load(std::memory_order_acquire);
  }
  uint32_t version() const noexcept { return version_.load(std::memory_order_acquire); }
  // Wakes a waiting consumer without new data (used to stop it).
  void wake() noexcept {
    version_.fetch_add(1, std::memory_order_release);
    version_.notify_all();
  }

 private:
  static constexpr uint32_t kFreshBit = 4;
  static constexpr uint32_t kIndexMask = 3;
  T slots_[3]{};
  uint32_t back_ = 0;                // producer-owned slot
  std::atomic<uint32_t> middle_{1};  // shared slot index | fresh bit
  uint32_t front_ = 2;               // consumer-owned slot
  std::atomic<uint32_t> version_{0};
};

}  // namespace hapticd
