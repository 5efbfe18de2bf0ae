#include "engine/tasks/embroidery_task.hpp"

#include <algorithm>
#include <cmath>

namespace heritage::engine::tasks {

EmbroideryState make_embroidery_state(const std::vector<StencilTarget>& stencil) {
  EmbroideryState s;
  s.errors_m.reserve(stencil.size());
  return s;
}

StitchResult record_puncture(const std::vector<StencilTarget>& stencil, EmbroideryState& s, glm::dvec2 puncture_plane_m,
                             double time_s) {
  StitchResult r;
  if (s.done || s.next_target >= static_cast<int>(stencil.size())) return r;
  const StencilTarget& target = stencil[static_cast<std::size_t>(s.next_target)];
  r.stitched = true;
  r.target = s.next_target;
  r.error_m = std::hypot(puncture_plane_m.x - target.plane_m.x, puncture_plane_m.y - target.plane_m.y);
  s.errors_m.push_back(r.error_m);  // within the reserved capacity: one per target
  ++s.next_target;
  if (s.next_target == static_cast<int>(stencil.size())) {
    s.done = true;
    s.completed = true;
    s.tct_s = time_s;
    r.finished = true;
  }
  return r;
}

bool check_time_limit(const EmbroideryTaskSpec& task, EmbroideryState& s, double time_s) {
  if (s.done || time_s < task.time_limit_s) return false;
  s.done = true;
  s.completed = false;
  s.tct_s = task.time_limit_s;
  return true;
}

EmbroideryMetrics embroidery_metrics(const EmbroideryTaskSpec& task, const std::vector<StencilTarget>& stencil,
                                     const EmbroideryState& s, double elapsed_s) {
  EmbroideryMetrics m;
  m.targets = static_cast<int>(stencil.size());
  m.stitched = static_cast<int>(s.errors_m.size());
  double sum = 0;
  int beyond = 0;
  for (double e : s.errors_m) {
    sum += e;
    m.max_error_mm = std::max(m.max_error_mm, e * 1e3);
    if (e > task.tolerance_m) ++beyond;
  }
  if (m.stitched > 0) {
    m.mean_error_mm = sum / m.stitched * 1e3;
    m.error_rate_percent = 100.0 * beyond / m.stitched;
  }
  m.done = s.done;
  m.completed = s.completed;
  m.tct_s = s.done ? s.tct_s : elapsed_s;
  return m;
}

}  // namespace heritage::engine::tasks
