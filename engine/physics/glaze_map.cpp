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
  // The footprint's columns per row (see column_gauss).
  const double reach = 3.0 * m.sigma_m_;
  const double inv2s2 = 0.5 / (m.sigma_m_ * m.sigma_m_);
  const double col_angle = 2.0 * M_PI / m.width_;
  for (int j = 0; j < m.height_; ++j) {
    const double radius = m.row_radius_m_[static_cast<std::size_t>(j)];
    const int half = std::min(m.width_ / 2, static_cast<int>(std::ceil(reach / std::max(radius * col_angle, 1e-12))));
    const double column_m = col_angle * radius;
    const double scale = column_m * column_m * inv2s2;
    m.column_half_.push_back(half);
    m.column_scale_.push_back(scale);
    m.column_gauss_begin_.push_back(m.column_gauss_.size() + static_cast<std::size_t>(half));
    for (int k = -half; k <= half; ++k) m.column_gauss_.push_back(std::exp(-scale * k * k));
  }
  return m;
}

std::size_t GlazeMap::memory_bytes() const {
  return sizeof(*this) +
         (row_arc_m_.capacity() + row_radius_m_.capacity() + texel_area_m2_.capacity() + column_scale_.capacity() +
          column_gauss_.capacity()) * sizeof(double) +
         column_half_.capacity() * sizeof(int) + column_gauss_begin_.capacity() * sizeof(std::size_t);
}

GlazeState make_glaze_state(const GlazeMap& map) {
  GlazeState s;
  s.thickness_m.assign(static_cast<std::size_t>(map.texel_count()), 0.0);
  return s;
}

namespace {

// Adds one footprint of `amount_m` (the thickness at its centre [m]) centred at
// (foot_arc along the profile [m], body: the fraction of a turn around the vase).
void splat(const VaseSurface& surface, const GlazeMap& map, GlazeState& s, double foot_arc, double body, double amount_m) {
  const double sigma = map.footprint_sigma_m();
  const double reach = 3.0 * sigma;
  const double row_arc = surface.side_length_m() / map.height();
  const int j0 = std::max(0, static_cast<int>(std::floor((foot_arc - reach) / row_arc - 0.5)));
  const int j1 = std::min(map.height() - 1, static_cast<int>(std::ceil((foot_arc + reach) / row_arc - 0.5)));
  const double threshold = map.coverage_threshold_m();
  const int w = map.width();
  const double inv2s2 = 0.5 / (sigma * sigma);
  const double col_angle = 2.0 * M_PI / w;
  // Columns are counted from the foot point's column: ci = base + m, at
  // (m - phi) columns from the foot point, phi in [0, 1). The texel weight
  // exp(-dl^2 / 2 sigma^2), dl = (m - phi) x column width, factors as
  // exp(-a phi^2) * exp(2 a phi)^m * exp(-a m^2) with a = column_scale(j):
  // the last factor is the map's table, the middle one a power of the row's
  // step from its first column within reach (its start folded into the row's
  // amplitude). The powers run as four interleaved products (step^(k + c) times
  // step^4), so no chain of products runs through the row, and a block of
  // kBlock columns restarts from an exact exp. A row whose columns are far
  // wider than the footprint (a above kMaxFactoredScale, where exp(2 a phi)
  // could overflow) takes an exp per texel instead.
  constexpr int kBlock = 32;
  constexpr double kMaxFactoredScale = 50.0;
  const double foot_col = body * w - 0.5;
  const double base = std::floor(foot_col);
  const double phi = foot_col - base;
  const int base_col = static_cast<int>(base);
  int base_mod = base_col % w;
  if (base_mod < 0) base_mod += w;
  for (int j = j0; j <= j1; ++j) {
    const double da = map.row_arc_m(j) - foot_arc;
    if (std::fabs(da) > reach) continue;
    const double radius = map.row_radius_m(j);
    // Columns within reach around the circumference (at most the whole row).
    const int half = map.column_half(j);
    const int m0 = 1 - half;
    const double a = map.column_scale(j);
    const bool factored = a <= kMaxFactoredScale;
    // The columns within reach: dl grows with m (every operation in it is
    // monotonic), so they are the contiguous run [first, last].
    auto dl_of = [&](int m) { return (base_col + m - foot_col) * col_angle * radius; };
    int first = m0, last = half;
    while (first <= last && std::fabs(dl_of(first)) > reach) ++first;
    while (last >= first && std::fabs(dl_of(last)) > reach) --last;
    if (first > last) continue;
    const double* gauss = map.column_gauss(j);
    const double amplitude =
        amount_m * std::exp(-(da * da * inv2s2 + (factored ? a * phi * phi - 2.0 * a * phi * first : 0.0)));
    const double step = factored ? std::exp(2.0 * a * phi) : 1.0;
    int col = base_mod + first;
    if (col < 0) col += w;
    if (col >= w) col -= w;
    const bool target_row = map.in_target(j);
    double* row = s.thickness_m.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(w);
    const int n = last - first + 1;
    int crossed = 0;
    auto add = [&](double weight) {
      double& t = row[col];
      const double before = t;
      t = before + weight;
      crossed += static_cast<int>(before < threshold) & static_cast<int>(t >= threshold);
      col = col + 1 == w ? 0 : col + 1;
    };
    if (factored) {
      // Four interleaved powers: step^(k + c) for c = 0..3, times step^4 per group.
      const double step2 = step * step;
      const double step4 = step2 * step2;
      double p0 = 1.0, p1 = step, p2 = step2, p3 = step2 * step;
      const double* g = gauss + first;
      for (int k = 0; k < n; k += 4) {
        if (k != 0 && k % kBlock == 0) {
          const double exact = std::exp(2.0 * a * phi * k);
          p0 = exact;
          p1 = exact * step;
          p2 = exact * step2;
          p3 = exact * (step2 * step);
        }
        add(amplitude * (p0 * g[k]));
        if (k + 1 < n) add(amplitude * (p1 * g[k + 1]));
        if (k + 2 < n) add(amplitude * (p2 * g[k + 2]));
        if (k + 3 < n) add(amplitude * (p3 * g[k + 3]));
        p0 *= step4;
        p1 *= step4;
        p2 *= step4;
        p3 *= step4;
      }
    } else {
      for (int k = 0; k < n; ++k) {
        const double dl = dl_of(first + k);
        add(amplitude * std::exp(-dl * dl * inv2s2));
      }
    }
    if (target_row) {
      const double row_area = map.texel_area_m2(j);
      // One add per texel that crossed, not crossed x area: the same sum, to the bit, as adding them in turn.
      for (int i = 0; i < crossed; ++i) s.covered_target_area_m2 += row_area;
    }
  }
}

}  // namespace

void glaze_deposit(const VaseSurface& surface, const GlazeMap& map, GlazeState& s, const glm::dvec3& brush_m,
                   double vase_angle_rad, double dt_s) {
  const glm::dvec2 q = surface.to_meridian(brush_m);
  const VaseSurface::Closest c = surface.closest_local(q, s.surface_hint_edge);
  s.surface_hint_edge = c.edge;
  const double distance = surface.inside(q) ? -c.distance_m : c.distance_m;
  s.brush_distance_m = distance;
  const GlazingTaskSpec& task = map.task();
  const double z = (distance - task.target_distance_m) / task.distance_sigma_m;
  const bool deposits = std::fabs(z) <= 3.0 && surface.is_side_edge(c.edge);
  const double amount_m = deposits ? task.deposition_rate_m_per_s * std::exp(-0.5 * z * z) * dt_s : 0.0;
  // The foot point in map coordinates: the map turns with the vase.
  auto body_of = [&] {
    const glm::dvec3 r = brush_m - surface.base_center_m();
    double body = (std::atan2(r.z, r.x) - vase_angle_rad) / (2.0 * M_PI);
    return body - std::floor(body);
  };
  GlazeState::Pending& p = s.pending;
  const double period_s = task.deposition_period_s;
  if (!(period_s > dt_s)) {
    // Every step (a step as long as the period, or longer, as an overrun's):
    // a period still open from shorter steps goes in first.
    if (p.elapsed_s > 0) glaze_flush(surface, map, s);
    if (deposits) splat(surface, map, s, surface.side_arc_m(c.edge, c.point), body_of(), amount_m);
    return;
  }
  // Merged: the period's deposits add up to one at their amount-weighted
  // centroid (turns measured from the period's first deposit, the short way).
  if (deposits) {
    const double body = body_of();
    if (p.amount_m == 0) p.body_origin = body;
    double turn = body - p.body_origin;  // in (-1, 1): both are in [0, 1)
    if (turn > 0.5) turn -= 1.0;
    else if (turn <= -0.5) turn += 1.0;
    p.amount_m += amount_m;
    p.amount_arc_m2 += amount_m * surface.side_arc_m(c.edge, c.point);
    p.amount_turn_m += amount_m * turn;
  }
  p.elapsed_s += dt_s;
  // The steps' sum may fall short of the period by rounding (8 x 1e-3 < 0.008).
  if (p.elapsed_s >= period_s * (1.0 - 1e-9)) glaze_flush(surface, map, s);
}

void glaze_flush(const VaseSurface& surface, const GlazeMap& map, GlazeState& s) {
  GlazeState::Pending& p = s.pending;
  if (p.amount_m > 0) {
    double body = p.body_origin + p.amount_turn_m / p.amount_m;
    body -= std::floor(body);
    splat(surface, map, s, p.amount_arc_m2 / p.amount_m, body, p.amount_m);
  }
  p = GlazeState::Pending{};
}

}  // namespace heritage::engine::physics
