// The interactive window's frame-time log: one row per presented frame with
// the wall-clock frame interval and the GPU time of each shader pass, kept in
// memory (preallocated) and written as CSV on request. The render thread owns
// it; nothing here is shared with the haptic thread.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/result.hpp"

namespace heritage::render {

struct FrameTimeRow {
  std::uint64_t frame = 0;
  double frame_interval_ms = 0.0;  // wall clock, present to present
  double gpu_pass_ms = 0.0;        // GL_TIME_ELAPSED of the surface pass; < 0 if not yet known
};

class FrameTimeLog {
 public:
  explicit FrameTimeLog(std::size_t capacity_frames);
  // Appends a row; once full, further rows are counted as dropped.
  void record(const FrameTimeRow& row);
  const std::vector<FrameTimeRow>& rows() const { return rows_; }
  std::uint64_t dropped() const { return dropped_; }
  // Median and 99th percentile of the frame interval [ms]; 0 if empty.
  double median_interval_ms() const;
  double p99_interval_ms() const;
  common::Status write_csv(const std::string& path) const;

 private:
  std::size_t capacity_;
  std::vector<FrameTimeRow> rows_;
  std::uint64_t dropped_ = 0;
};

}  // namespace heritage::render
