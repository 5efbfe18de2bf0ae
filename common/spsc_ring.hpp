// A lock-free single-producer single-consumer ring of fixed capacity, for
// events and telemetry leaving the haptic servo thread (DESIGN.md, threads).
// All storage is allocated once, in the constructor; push() and pop() never
// allocate, lock or throw, and push() returns false when the ring is full so
// that the producer can count the drop. Exactly one thread may push and
// exactly one (other) thread may pop. It is not a general MPMC queue.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <new>
#include <type_traits>

#include "common/check.hpp"

namespace heritage::common {

template <typename T>
class SpscRing {
  static_assert(std::is_default_constructible_v<T>, "slots are constructed up front, in the constructor");
  static_assert(std::is_nothrow_copy_assignable_v<T> && std::is_nothrow_move_assignable_v<T>,
                "push/pop must not throw on the servo thread");

 public:
  // capacity: the number of elements the ring holds when full (>= 1). The
  // storage is rounded up to a power of two; capacity() reports the request.
  explicit SpscRing(std::size_t capacity) : capacity_(capacity) {
    CHECK_GE(capacity, std::size_t{1});
    std::size_t slots = 1;
    while (slots < capacity) slots <<= 1;
    mask_ = slots - 1;
    slots_ = std::make_unique<T[]>(slots);
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  std::size_t capacity() const noexcept { return capacity_; }

  // Producer only. False (and nothing written) when the ring is full.
  bool push(const T& value) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ >= capacity_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ >= capacity_) return false;
    }
    slots_[head & mask_] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer only. False when the ring is empty.
  bool pop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return false;
    }
    out = std::move(slots_[tail & mask_]);
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Either thread; exact only when the other thread is idle.
  std::size_t size_approx() const noexcept {
    const std::size_t tail = tail_.load(std::memory_order_acquire);
    const std::size_t head = head_.load(std::memory_order_acquire);
    return head - tail;
  }
  bool empty_approx() const noexcept { return size_approx() == 0; }

 private:
  // Producer and consumer indices on separate cache lines (no false sharing);
  // each side caches the other's index to touch the shared line less often.
  static constexpr std::size_t kLine = 64;
  std::size_t capacity_;
  std::size_t mask_ = 0;
  std::unique_ptr<T[]> slots_;
  alignas(kLine) std::atomic<std::size_t> head_{0};  // written by the producer
  std::size_t tail_cache_ = 0;                        // producer's copy of tail_
  alignas(kLine) std::atomic<std::size_t> tail_{0};  // written by the consumer
  std::size_t head_cache_ = 0;                        // consumer's copy of head_
};

}  // namespace heritage::common
