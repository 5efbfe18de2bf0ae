// The glaze on the rotating vase: a texture-space thickness map over the side
// of the vase (u = angle in the vase's own turning frame / 2 pi, v = arc
// fraction from base to rim), and the brush's deposition into it. The rate
// falls as a Gaussian of the brush-surface distance error and of the texel's
// distance from the brush's foot point, so thickness grows with dwell. The
// glazing task (engine/tasks/glazing_task.hpp) turns the map into metrics.
#pragma once

#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

#include "engine/physics/vase_surface.hpp"
#include "engine/scene/scene.hpp"

namespace heritage::engine::physics {

class GlazeMap {
 public:
  // tool_radius_m sets the footprint (Gaussian sigma = radius / 2).
  static GlazeMap build(const VaseSurface& surface, const GlazingTaskSpec& task, double tool_radius_m);

  int width() const { return width_; }
  int height() const { return height_; }
  int texel_count() const { return width_ * height_; }
  // Area of one texel of row j [m^2] and whether the row is in the target band.
  double texel_area_m2(int row) const { return texel_area_m2_[static_cast<std::size_t>(row)]; }
  bool in_target(int row) const { return row >= target_row_begin_ && row < target_row_end_; }
  int target_row_begin() const { return target_row_begin_; }
  int target_row_end() const { return target_row_end_; }
  double target_area_m2() const { return target_area_m2_; }
  double row_arc_m(int row) const { return row_arc_m_[static_cast<std::size_t>(row)]; }
  double row_radius_m(int row) const { return row_radius_m_[static_cast<std::size_t>(row)]; }
  // The footprint along row j, in columns m from the foot point's column: it
  // spans at most `column_half(j)` columns either side, the Gaussian's scale
  // per squared column is `column_scale(j)` = (column width / sigma)^2 / 2, and
  // column_gauss(j)[m] = exp(-column_scale(j) m^2) for m = -column_half(j)..column_half(j)
  // (the pointer is to m = 0).
  // Deposition factors the per-texel exp into these constants and two exps
  // per row (the texel weights are the same to rounding).
  int column_half(int row) const { return column_half_[static_cast<std::size_t>(row)]; }
  double column_scale(int row) const { return column_scale_[static_cast<std::size_t>(row)]; }
  const double* column_gauss(int row) const {
    return column_gauss_.data() + column_gauss_begin_[static_cast<std::size_t>(row)];
  }
  const GlazingTaskSpec& task() const { return task_; }
  double footprint_sigma_m() const { return sigma_m_; }
  double coverage_threshold_m() const { return task_.coverage_threshold_fraction * task_.target_thickness_m; }
  std::size_t memory_bytes() const;

 private:
  GlazingTaskSpec task_;
  int width_ = 0, height_ = 0;
  double sigma_m_ = 0;
  std::vector<double> row_arc_m_, row_radius_m_, texel_area_m2_;
  std::vector<int> column_half_;
  std::vector<double> column_scale_;
  std::vector<double> column_gauss_;             // every row's table, one after the other
  std::vector<std::size_t> column_gauss_begin_;  // where row j's table starts
  int target_row_begin_ = 0, target_row_end_ = 0;
  double target_area_m2_ = 0;
};

struct GlazeState {
  std::vector<double> thickness_m;  // [m] row-major, row * width + column
  double covered_target_area_m2 = 0;  // target area at or above the coverage threshold
  int surface_hint_edge = 1;        // where the last closest-point search ended
  double brush_distance_m = 0;      // [m] last signed brush-surface distance (+ outside)
  // The deposits of the current deposition period, not yet in the map (see glaze_deposit).
  struct Pending {
    double elapsed_s = 0;      // [s] of the period so far
    double amount_m = 0;       // [m] their centre thicknesses, summed
    double amount_arc_m2 = 0;  // [m^2] sum of amount x foot point's arc
    double amount_turn_m = 0;  // [m] sum of amount x turns from body_origin, in (-1/2, 1/2]
    double body_origin = 0;    // the period's first foot point [turns around the vase]
  } pending;
};

GlazeState make_glaze_state(const GlazeMap& map);

// Deposits for one tick. vase_angle_rad is the turntable angle (the map turns
// with the vase). Work is bounded by the footprint; nothing when out of reach.
// With the task's deposition_period_s longer than dt_s, the ticks' deposits
// are merged: each period's amounts go into the map as one footprint at their
// amount-weighted centroid when the period is over (their total and centroid
// exact; the spread of the foot points within a period, at most about 0.5 mm
// at 8 ms on the shipped vase against a 4 mm footprint sigma, is what is
// lost). The brush distance is still updated every tick.
void glaze_deposit(const VaseSurface& surface, const GlazeMap& map, GlazeState& state, const glm::dvec3& brush_m,
                   double vase_angle_rad, double dt_s);
// Puts the current period's deposits into the map now (the task ended).
void glaze_flush(const VaseSurface& surface, const GlazeMap& map, GlazeState& state);

}  // namespace heritage::engine::physics
