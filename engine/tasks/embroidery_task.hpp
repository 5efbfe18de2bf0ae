// Task 2, the satin stitch: each puncture is scored against the next stencil
// target in order (Euclidean error in the fabric plane), and the task is done
// when every target is stitched or at the time limit. It reads punctures from
// the step and emits stitch/task events; it never touches the store.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "engine/scene/scene.hpp"
#include "engine/tasks/stencil.hpp"

namespace heritage::engine::tasks {

struct EmbroideryState {
  int next_target = 0;
  std::vector<double> errors_m;  // [m] per stitched target, in order; capacity = targets
  bool done = false;
  bool completed = false;        // all targets stitched (not timed out)
  double tct_s = 0;              // [s] time of completion or of the time limit
};

EmbroideryState make_embroidery_state(const std::vector<StencilTarget>& stencil);

struct StitchResult {
  bool stitched = false;
  int target = -1;
  double error_m = 0;
  bool finished = false;  // this stitch was the last
};

// Scores one puncture at a fabric-plane point (x, z relative to the hoop centre).
StitchResult record_puncture(const std::vector<StencilTarget>& stencil, EmbroideryState& state,
                             glm::dvec2 puncture_plane_m, double time_s);
// Ends the task at the time limit; returns true when it ended now.
bool check_time_limit(const EmbroideryTaskSpec& task, EmbroideryState& state, double time_s);

struct EmbroideryMetrics {
  int targets = 0;
  int stitched = 0;
  double mean_error_mm = 0;      // over stitched targets (0 when none)
  double max_error_mm = 0;
  double error_rate_percent = 0;  // stitched targets beyond tolerance, % of stitched
  bool done = false;
  bool completed = false;
  double tct_s = 0;              // [s] completion time, or the elapsed time while running
};

EmbroideryMetrics embroidery_metrics(const EmbroideryTaskSpec& task, const std::vector<StencilTarget>& stencil,
                                     const EmbroideryState& state, double elapsed_s);

}  // namespace heritage::engine::tasks
