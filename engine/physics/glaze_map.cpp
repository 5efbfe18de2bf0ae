#include "engine/physics/glaze_map.hpp"

#include <algorithm>
#include <cmath>

namespace heritage::engine::physics {

GlazeMap GlazeMap::build(const VaseSurface& surface, const GlazingTaskSpec& task, double tool_radius_m) {
  GlazeMap m;
  m.task_ = task;
  m.width_ = task.map_width;
  m.height_ = task.map_height;
  m.sigma_m_ = 0.5 * tool_radius_m;
  const double length = surface.side_length_m();
  const double row_arc = length / m.height_;
  for (int j = 0; j < m.height_; ++j) {
    const double arc = (j + 0.5) * row_arc;
    const glm::dvec2 p = surface.side_point_at_arc(arc);
    m.row_arc_m_.push_back(arc);
    m.row_radius_m_.push_back(p.x);
    m.texel_area_m2_.push_back(row_arc * 2.0 * M_PI * p.x / m.width_);
  }
  m.target_row_begin_ = std::clamp(static_cast<int>(std::lround(task.target_band_begin * m.height_)), 0, m.height_);
  m.target_row_end_ = std::clamp(static_cast<int>(std::lround(task.target_band_end * m.height_)), m.target_row_begin_ + 1,
                                 m.height_);
  for (int j = m.target_row_begin_; j < m.target_row_end_; ++j) m.target_area_m2_ += m.texel_area_m2(j) * m.width_;
  return m;
}

std::size_t GlazeMap::memory_bytes() const {
  return sizeof(*this) + (row_arc_m_.capacity() + row_radius_m_.capacity() + texel_area_m2_.capacity()) * sizeof(double);
}

GlazeState make_glaze_state(const GlazeMap& map) {
  GlazeState s;
  s.thickness_m.assign(static_cast<std::size_t>(map.texel_count()), 0.0);
  return s;
}

void glaze_deposit(const VaseSurface& surface, const GlazeMap& map, GlazeState& s, const glm::dvec3& brush_m,
                   double vase_angle_rad, double dt_s) {
  const glm::dvec2 q = surface.to_meridian(brush_m);
  const VaseSurface::Closest c = surface.closest_local(q, s.surface_hint_edge);
  s.surface_hint_edge = c.edge;
  const double distance = surface.inside(q) ? -c.distance_m : c.distance_m;
  s.brush_distance_m = distance;
  const GlazingTaskSpec& task = map.task();
  const double z = (distance - task.target_distance_m) / task.distance_sigma_m;
  if (std::fabs(z) > 3.0 || !surface.is_side_edge(c.edge)) return;
  const double rate = task.deposition_rate_m_per_s * std::exp(-0.5 * z * z);

  // The foot point in map coordinates: the map turns with the vase.
  const glm::dvec3 r = brush_m - surface.base_center_m();
  const double world_angle = std::atan2(r.z, r.x);
  double body = (world_angle - vase_angle_rad) / (2.0 * M_PI);
  body -= std::floor(body);
  const double foot_arc = surface.side_arc_m(c.edge, c.point);
  const double sigma = map.footprint_sigma_m();
  const double reach = 3.0 * sigma;
  const double row_arc = surface.side_length_m() / map.height();
  const int j0 = std::max(0, static_cast<int>(std::floor((foot_arc - reach) / row_arc - 0.5)));
  const int j1 = std::min(map.height() - 1, static_cast<int>(std::ceil((foot_arc + reach) / row_arc - 0.5)));
  const double threshold = map.coverage_threshold_m();
  const int w = map.width();
  const double inv2s2 = 0.5 / (sigma * sigma);
  for (int j = j0; j <= j1; ++j) {
    const double da = map.row_arc_m(j) - foot_arc;
    if (std::fabs(da) > reach) continue;
    const double radius = map.row_radius_m(j);
    const double row_weight = std::exp(-da * da * inv2s2);
    // Columns within reach around the circumference (at most the whole row).
    const double col_angle = 2.0 * M_PI / w;
    const int half = std::min(w / 2, static_cast<int>(std::ceil(reach / std::max(radius * col_angle, 1e-12))));
    const double foot_col = body * w - 0.5;
    const int c0 = static_cast<int>(std::floor(foot_col)) - half + 1;
    for (int ci = c0; ci < c0 + 2 * half; ++ci) {
      const double dl = (ci - foot_col) * col_angle * radius;
      if (std::fabs(dl) > reach) continue;
      const int col = ((ci % w) + w) % w;
      double& t = s.thickness_m[static_cast<std::size_t>(j * w + col)];
      const double before = t;
      t += rate * row_weight * std::exp(-dl * dl * inv2s2) * dt_s;
      if (before < threshold && t >= threshold && map.in_target(j)) s.covered_target_area_m2 += map.texel_area_m2(j);
    }
  }
}

}  // namespace heritage::engine::physics
