// The interactive window's frame-time log: one row per presented frame with
// the wall-clock frame interval and the GPU time of the surface pass, kept in
// memory (preallocated) and written as CSV on request. The render thread owns
// it; nothing here is shared with the haptic thread. Recording never
// allocates (rows past the capacity are counted as dropped).
//
// Use in a window loop (render thread):
//   render::FrameTimeLog frames(120 * 60 * 20);      // 20 min at 120 Hz, ~0.6 MB
//   for (;;) {
//     renderer->update(snapshot);
//     renderer->draw(camera, light);                 // timed by surface_timer()
//     glfwSwapBuffers(window);
//     renderer->surface_timer().collect();           // non-blocking
//     frames.record_present(std::chrono::steady_clock::now(), renderer->surface_timer().latest_ms());
//   }
//   frames.write_csv(path);  // frame,frame_interval_ms,gpu_pass_ms
//   frames.median_interval_ms(), frames.p99_interval_ms(), frames.dropped() for a summary.
// The first present only starts the clock; each later one adds a row with
// the interval since the previous present. gpu_pass_ms is the newest pass
// time the timer had (a few frames late), or -1 before the first.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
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
  // A frame was presented at `now`: records the interval since the previous
  // present (frame numbers count from 0), or only starts the clock the first
  // time. A missing GPU time is stored as -1.
  void record_present(std::chrono::steady_clock::time_point now, std::optional<double> gpu_pass_ms);
  std::uint64_t frames_presented() const { return presents_; }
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
  std::uint64_t presents_ = 0;
  std::chrono::steady_clock::time_point last_present_{};
};

}  // namespace heritage::render
