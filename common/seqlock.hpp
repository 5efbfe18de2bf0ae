// A seqlock for publishing a trivially copyable snapshot from one writer
// thread (the haptic servo loop) to any number of readers (the renderer, the
// study thread). The writer never waits: store() is wait-free, never locks,
// allocates or throws. Readers retry while a store is in progress, so they
// always see one whole snapshot, never a torn mix of two. The payload is held
// in relaxed atomic words (Boehm, "Can seqlocks get along with programming
// language memory models?", 2012), so there is no data race in the C++ sense.
// It is for small-to-medium snapshots written at most at kHz rates; it is not
// a queue (readers may skip versions; use SpscRing for events).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace heritage::common {

template <typename T>
class Seqlock {
  static_assert(std::is_trivially_copyable_v<T>, "a snapshot is copied word by word");
  static_assert(std::is_default_constructible_v<T>);

 public:
  Seqlock() noexcept { store_words(T{}); }
  explicit Seqlock(const T& initial) noexcept { store_words(initial); }
  Seqlock(const Seqlock&) = delete;
  Seqlock& operator=(const Seqlock&) = delete;

  // Writer thread only (one writer at a time).
  void store(const T& value) noexcept {
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);  // odd: a write is in progress
    std::atomic_thread_fence(std::memory_order_release);
    store_words(value);
    seq_.store(s + 2, std::memory_order_release);
  }

  // Any thread. Spins only while a store overlaps the copy.
  T load() const noexcept {
    T out;
    while (!try_load(out)) {
    }
    return out;
  }

  // One attempt; false if a store overlapped it (out is then unspecified).
  bool try_load(T& out) const noexcept {
    const std::uint64_t s1 = seq_.load(std::memory_order_acquire);
    if (s1 & 1u) return false;
    std::array<std::uint64_t, kWords> buf;
    for (std::size_t i = 0; i < kWords; ++i) buf[i] = words_[i].load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);
    if (seq_.load(std::memory_order_relaxed) != s1) return false;
    std::memcpy(static_cast<void*>(&out), buf.data(), sizeof(T));
    return true;
  }

  // How many stores have completed; readers use it to see whether anything new arrived.
  std::uint64_t version() const noexcept { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);

  void store_words(const T& value) noexcept {
    std::array<std::uint64_t, kWords> buf{};
    std::memcpy(buf.data(), static_cast<const void*>(&value), sizeof(T));
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(buf[i], std::memory_order_relaxed);
  }

  alignas(64) std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace heritage::common
