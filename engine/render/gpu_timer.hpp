// GPU time per pass from GL_TIME_ELAPSED queries. Each named pass owns a
// small ring of queries so reading a result never stalls on the frame being
// drawn; results arrive a few frames late. Only one pass may be open at a
// time (a GL rule for this query target). On a software rasterizer these
// times are CPU time. An interactive loop calls collect() (not waiting) once
// per frame and reads latest_ms(); the sample history is bounded
// (kMaxSamples, allocated up front), so a long session neither grows nor
// allocates.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/render/gl_handle.hpp"

namespace heritage::render {

class GpuTimer {
 public:
  static constexpr int kRing = 4;
  static constexpr std::size_t kMaxSamples = 4096;  // kept for median_ms(); later ones only update latest_ms()

  explicit GpuTimer(std::string pass_name);
  const std::string& pass_name() const { return name_; }

  void begin();
  void end();
  // Collects finished queries; with wait=true blocks until all are done.
  void collect(bool wait = false);
  // The first kMaxSamples elapsed times collected [ns], in submission order.
  const std::vector<std::uint64_t>& samples_ns() const { return samples_ns_; }
  std::uint64_t collected() const { return collected_; }  // all, including those past kMaxSamples
  std::optional<double> median_ms() const;  // of samples_ns(); allocates (a summary, not per frame)
  // The newest collected pass time [ms]: a frame or a few behind the one
  // just drawn (the ring never stalls); nullopt before the first result.
  std::optional<double> latest_ms() const;

 private:
  std::string name_;
  std::array<GlTimeQuery, kRing> queries_;
  std::array<bool, kRing> pending_{};
  int next_ = 0;
  bool open_ = false;
  std::vector<std::uint64_t> samples_ns_;
  std::uint64_t collected_ = 0;
  std::uint64_t latest_ns_ = 0;
};

}  // namespace heritage::render
