#include "engine/tasks/glazing_task.hpp"

#include <cmath>

namespace heritage::engine::tasks {

GlazingMetrics glazing_metrics(const physics::GlazeMap& map, const physics::GlazeState& glaze, const GlazingState& state,
                               double elapsed_s) {
  GlazingMetrics m;
  const int w = map.width();
  double area = 0, sum = 0, covered = 0;
  const double threshold = map.coverage_threshold_m();
  for (int j = map.target_row_begin(); j < map.target_row_end(); ++j) {
    const double a = map.texel_area_m2(j);
    for (int i = 0; i < w; ++i) {
      const double t = glaze.thickness_m[static_cast<std::size_t>(j * w + i)];
      area += a;
      sum += a * t;
      if (t >= threshold) covered += a;
    }
  }
  m.done = state.done;
  m.completed = state.completed;
  m.tct_s = state.done ? state.tct_s : elapsed_s;
  if (!(area > 0)) return m;
  m.coverage_fraction = covered / area;
  const double mean = sum / area;
  m.mean_thickness_m = mean;
  if (!(mean > 0)) return m;  // unglazed: wholly uneven, CV 0
  double var = 0, uneven = 0;
  const double tol = map.task().uniformity_tolerance_fraction * mean;
  for (int j = map.target_row_begin(); j < map.target_row_end(); ++j) {
    const double a = map.texel_area_m2(j);
    for (int i = 0; i < w; ++i) {
      const double dev = glaze.thickness_m[static_cast<std::size_t>(j * w + i)] - mean;
      var += a * dev * dev;
      if (std::fabs(dev) > tol) uneven += a;
    }
  }
  m.cv = std::sqrt(var / area) / mean;
  m.uneven_percent = 100.0 * uneven / area;
  return m;
}

bool update_glazing(const physics::GlazeMap& map, const physics::GlazeState& glaze, GlazingState& state,
                    bool participant_done, double time_s) {
  if (state.done) return false;
  const bool covered = glaze.covered_target_area_m2 >= map.task().completion_coverage_fraction * map.target_area_m2();
  if (covered || participant_done) {
    state.done = true;
    state.completed = true;
    state.tct_s = time_s;
    return true;
  }
  if (time_s >= map.task().time_limit_s) {
    state.done = true;
    state.completed = false;
    state.tct_s = map.task().time_limit_s;
    return true;
  }
  return false;
}

}  // namespace heritage::engine::tasks
