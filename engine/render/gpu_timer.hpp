// GPU time per pass from GL_TIME_ELAPSED queries. Each named pass owns a
// small ring of queries so reading a result never stalls on the frame being
// drawn; results arrive a few frames late. Only one pass may be open at a
// time (a GL rule for this query target). On a software rasterizer these
// times are CPU time.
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

  explicit GpuTimer(std::string pass_name);
  const std::string& pass_name() const { return name_; }

  void begin();
  void end();
  // Collects finished queries; with wait=true blocks until all are done.
  void collect(bool wait = false);
  // All elapsed times collected so far [ns].
  const std::vector<std::uint64_t>& samples_ns() const { return samples_ns_; }
  std::optional<double> median_ms() const;

 private:
  std::string name_;
  std::array<GlTimeQuery, kRing> queries_;
  std::array<bool, kRing> pending_{};
  int next_ = 0;
  bool open_ = false;
  std::vector<std::uint64_t> samples_ns_;
};

}  // namespace heritage::render
