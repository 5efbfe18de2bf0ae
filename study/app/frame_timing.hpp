// Timing of the participant window: per task, each frame's interval and
// each shown snapshot's age (snapshot published on the servo thread ->
// buffers swapped), for the console's medians and `--measure`'s JSON.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "common/result.hpp"
#include "engine/haptics/servo_loop.hpp"

namespace heritage::study::app {

std::int64_t monotonic_ns();

// The q-quantile of v, linearly interpolated; 0 when v is empty.
double quantile(std::vector<double> v, double q);

class FrameTiming {
 public:
  // A participant frame shown at shown_ns. During a trial of task_id whose
  // snapshot was published at published_ns (> 0) it is recorded; every
  // frame sets the start of the next interval.
  void frame_shown(const std::string* task_id, std::int64_t published_ns, std::int64_t shown_ns);

  struct Medians {
    double frame_ms = 0;
    double latency_ms = 0;
  };
  // The medians of the task's last 120 frames (the task is listed in the JSON from then on).
  Medians recent(const std::string& task_id);

  struct Context {  // what the JSON says about the display
    std::string gl_renderer;
    bool software_rasterizer = false;
    bool render = true;
    bool stereo_preview = false;
    bool openxr_session = false;
    int width_px = 0, height_px = 0;
  };
  // The figures as JSON at path; the servo loop's (when it ran the servo thread) with them.
  common::Status write(const std::filesystem::path& path, const Context& context,
                       const engine::haptics::ServoLoop* loop) const;

 private:
  struct Task {
    std::vector<double> frame_ms;
    std::vector<double> latency_ms;
  };
  std::map<std::string, Task> tasks_;
  std::int64_t last_swap_ns_ = 0;
};

}  // namespace heritage::study::app
