// triple_buffer.hpp: a lock-free latest-value mailbox between two threads.
//
// One writer, one reader. The writer fills its back slot and publishes it with one atomic
// exchange; the reader takes the newest published slot with another. Neither ever
// waits, and a slow reader only misses intermediate values. T must be copyable for
// read() and read_fresh(); take_fresh() hands the reader the newest slot in place instead
// (large values such as a soft body's surface BVH, each slot with its own, set up by
// for_each_slot() before either thread runs).
#pragma once

#include <atomic>
#include <cstdint>

namespace hapto {

template <typename T>
class TripleBuffer {
 public:
  // writer: the slot to fill, then publish()
  T& back() noexcept { return slots_[back_]; }
  void publish() noexcept {
    // hand the back slot over as the newest, take the old middle one to write next
    const std::uint8_t old =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = old & kIndex;
  }
  void write(const T& value) noexcept {
    back() = value;
    publish();
  }

  // reader: true when a newer value than the last read was published
  bool read(T& out) noexcept {
    if (middle_.load(std::memory_order_acquire) & kFresh) {
      const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = old & kIndex;
      out = slots_[front_];
      return true;
    }
    out = slots_[front_];
    return false;
  }
  // reader: a newer value was published than the last read or take
  bool fresh() const noexcept { return (middle_.load(std::memory_order_acquire) & kFresh) != 0; }
  // reader: the newest slot itself when a newer value was published (nullptr otherwise);
  // the writer leaves it alone until the reader's next read or take
  const T* take_fresh() noexcept {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) return nullptr;
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndex;
    return &slots_[front_];
  }
  // set-up, before either thread runs: f(slot) on each of the three
  template <typename F>
  void for_each_slot(F&& f) {
    for (T& slot : slots_) f(slot);
  }

  // reader: copy only when a newer value was published (large values, every tick)
  bool read_fresh(T& out) noexcept {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) return false;
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndex;
    out = slots_[front_];
    return true;
  }

 private:
  static constexpr std::uint8_t kIndex = 0x3, kFresh = 0x4;
  T slots_[3]{};
  std::uint8_t back_ = 0;                // writer's
  std::uint8_t front_ = 1;               // reader's
  std::atomic<std::uint8_t> middle_{2};  // shared, with the fresh bit
};

}  // namespace hapto
