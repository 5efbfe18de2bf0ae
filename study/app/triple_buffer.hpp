// A lock-free triple buffer: one writer thread (the haptic servo loop)
// publishes whole values that are too large or not trivially copyable for a
// Seqlock (an engine::Snapshot with its fabric and glaze arrays), and one
// reader thread (the render thread) takes the newest. The three slots are
// built once, in the constructor, from a prototype, so neither side ever
// allocates, locks or waits: the writer fills its back slot in place and
// swaps it with the middle one; the reader swaps the middle one to the front
// when something new is there. Readers may skip values; it is not a queue.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace heritage::study::app {

template <typename T>
class TripleBuffer {
 public:
  explicit TripleBuffer(const T& prototype) : slots_{prototype, prototype, prototype} {}
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  // Writer only: the slot to fill, then publish() it.
  T& back() noexcept { return slots_[back_]; }
  void publish() noexcept {
    const std::uint8_t old = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = old & kIndex;
  }

  // Reader only: moves the newest published value to the front; false when
  // nothing was published since the last call (the front stays as it was).
  bool refresh() noexcept {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndex;
    return true;
  }
  const T& front() const noexcept { return slots_[front_]; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<T, 3> slots_;
  std::uint8_t back_ = 0;                  // writer's slot
  std::atomic<std::uint8_t> middle_{1};    // the exchanged slot, with the fresh bit
  std::uint8_t front_ = 2;                 // reader's slot
};

}  // namespace heritage::study::app
