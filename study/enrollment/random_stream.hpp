// A deterministic, portable random stream for allocation and simulated
// enrollment: std::mt19937_64 (its output is fixed by the C++ standard) with
// our own unbiased bounded draws and Fisher-Yates shuffle, because the
// standard distributions differ between library implementations and the same
// seed must give the same allocation table everywhere.
#pragma once

#include <cstdint>
#include <random>
#include <string_view>
#include <utility>
#include <vector>

namespace heritage::study {

class RandomStream {
 public:
  // `purpose` separates independent streams derived from one protocol seed
  // (e.g. "allocation/F", "sub_arm/F/mode=multimodal").
  RandomStream(std::uint64_t seed, std::string_view purpose) : engine_(mix(seed, purpose)) {}

  std::uint64_t next() { return engine_(); }

  // Uniform in [0, n), n >= 1, without modulo bias (rejection sampling).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    for (;;) {
      const std::uint64_t x = engine_();
      if (x < limit) return x % n;
    }
  }

  template <typename T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[below(i)]);
  }

  // SplitMix64 finaliser over the seed and an FNV-1a hash of `purpose`.
  static std::uint64_t mix(std::uint64_t seed, std::string_view purpose) {
    std::uint64_t h = 1469598103934665603ULL;
    for (const char c : purpose) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
    std::uint64_t z = seed ^ (h + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2));
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace heritage::study
