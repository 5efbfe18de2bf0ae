#include "engine/physics/vase_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "common/check.hpp"

namespace heritage::engine::physics {

namespace {

// Fritsch-Carlson monotone cubic slopes of r(h) at the control points.
std::vector<double> pchip_slopes(const std::vector<ProfilePoint>& p) {
  const std::size_t n = p.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  std::vector<double> delta(n - 1), w(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    w[k] = p[k + 1].height_m - p[k].height_m;
    delta[k] = (p[k + 1].radius_m - p[k].radius_m) / w[k];
  }
  d[0] = delta[0];
  d[n - 1] = delta[n - 2];
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (delta[k - 1] * delta[k] <= 0) {
      d[k] = 0;
    } else {
      const double w1 = 2 * w[k] + w[k - 1], w2 = w[k] + 2 * w[k - 1];
      d[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k]);
    }
  }
  // End slopes limited so the end intervals stay monotone too.
  if (n > 2) {
    for (std::size_t e : {std::size_t{0}, n - 1}) {
      const double de = delta[e == 0 ? 0 : n - 2];
      if (d[e] * de <= 0) d[e] = 0;
      else if (std::fabs(d[e]) > 3 * std::fabs(de)) d[e] = 3 * de;
    }
  }
  return d;
}

glm::dvec2 closest_on_segment(glm::dvec2 a, glm::dvec2 b, glm::dvec2 q, double& t) {
  const glm::dvec2 ab = b - a;
  const double len2 = ab.x * ab.x + ab.y * ab.y;
  t = len2 > 0 ? std::clamp(((q.x - a.x) * ab.x + (q.y - a.y) * ab.y) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}


}  // namespace

double profile_radius_m(const VaseSpec& vase, double h) {
  const auto& p = vase.profile;
  CHECK_GE(p.size(), std::size_t{2});
  if (h <= p.front().height_m) return p.front().radius_m;
  if (h >= p.back().height_m) return p.back().radius_m;
  std::size_t k = 0;
  while (k + 2 < p.size() && h > p[k + 1].height_m) ++k;
  const double w = p[k + 1].height_m - p[k].height_m;
  const double s = (h - p[k].height_m) / w;
  if (vase.interpolation == ProfileInterpolation::linear)
    return p[k].radius_m + s * (p[k + 1].radius_m - p[k].radius_m);
  const std::vector<double> d = pchip_slopes(p);
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  return h00 * p[k].radius_m + h10 * w * d[k] + h01 * p[k + 1].radius_m + h11 * w * d[k + 1];
}

std::vector<ProfilePoint> sample_profile(const VaseSpec& vase, int segments) {
  CHECK_GE(segments, 1);
  const double h0 = vase.profile.front().height_m, h1 = vase.profile.back().height_m;
  std::vector<double> heights;
  for (int i = 0; i <= segments; ++i) heights.push_back(h0 + (h1 - h0) * i / segments);
  if (vase.interpolation == ProfileInterpolation::linear) {
    // Keep the corners: the control points are part of every linear sampling.
    for (const auto& p : vase.profile) heights.push_back(p.height_m);
    std::sort(heights.begin(), heights.end());
    heights.erase(std::unique(heights.begin(), heights.end(),
                              [&](double a, double b) { return b - a < 1e-12 * std::max(1.0, h1 - h0); }),
                  heights.end());
  }
  std::vector<ProfilePoint> out;
  out.reserve(heights.size());
  for (double h : heights) out.push_back(ProfilePoint{profile_radius_m(vase, h), h});
  return out;
}

VaseSurface VaseSurface::build(const VaseSpec& vase) {
  VaseSurface s;
  s.base_center_m_ = vase.base_center_m;
  const std::vector<ProfilePoint> side = vase.interpolation == ProfileInterpolation::linear
                                             ? vase.profile
                                             : sample_profile(vase, vase.profile_samples);
  s.boundary_.reserve(side.size() + 2);
  s.boundary_.emplace_back(0.0, side.front().height_m);
  for (const auto& p : side) s.boundary_.emplace_back(p.radius_m, p.height_m);
  s.boundary_.emplace_back(0.0, side.back().height_m);
  s.side_arc_.reserve(side.size());
  s.side_arc_.push_back(0.0);
  for (std::size_t k = 1; k < side.size(); ++k)
    s.side_arc_.push_back(s.side_arc_.back() + std::hypot(side[k].radius_m - side[k - 1].radius_m,
                                                          side[k].height_m - side[k - 1].height_m));
  std::vector<double> heights;
  heights.reserve(side.size());
  for (const auto& p : side) heights.push_back(p.height_m);
  s.side_heights_ = StepIndex::build(std::move(heights));
  s.side_arcs_ = StepIndex::build(s.side_arc_);
  return s;
}

VaseSurface::StepIndex VaseSurface::StepIndex::build(std::vector<double> values) {
  CHECK(!values.empty());
  StepIndex ix;
  ix.v = std::move(values);
  const int n = static_cast<int>(ix.v.size());
  const double span = ix.v.back() - ix.v.front();
  ix.x0 = ix.v.front();
  ix.buckets_per_unit = span > 0 ? n / span : 0.0;
  ix.bucket_start.resize(static_cast<std::size_t>(n));
  int i = 0;
  for (int b = 0; b < n; ++b) {
    // With every value equal (no span) all queries land in bucket 0.
    const double edge = ix.buckets_per_unit > 0 ? ix.x0 + b / ix.buckets_per_unit : ix.x0;
    while (i + 1 < n && ix.v[static_cast<std::size_t>(i + 1)] <= edge) ++i;
    ix.bucket_start[static_cast<std::size_t>(b)] = i;
  }
  return ix;
}

int VaseSurface::StepIndex::last_at_or_below(double x) const {
  const int n = static_cast<int>(v.size());
  const double f = (x - x0) * buckets_per_unit;
  const int b = !(f > 0) ? 0 : f >= n - 1 ? n - 1 : static_cast<int>(f);
  int i = bucket_start[static_cast<std::size_t>(b)];
  // The bucket's start is the answer at its lower edge; rounding in f may put
  // x a little on either side of it, so the scan goes both ways.
  while (i > 0 && v[static_cast<std::size_t>(i)] > x) --i;
  while (i + 1 < n && v[static_cast<std::size_t>(i + 1)] <= x) ++i;
  return i;
}

glm::dvec2 VaseSurface::to_meridian(const glm::dvec3& p) const {
  const glm::dvec3 r = p - base_center_m_;
  // glm::length, sqrt(x^2 + z^2): metre-scale values, nothing to overflow.
  // std::hypot's guarded, correctly rounded path cost 5 % of a power-sim
  // replicate; the two differ by an ulp.
  return {glm::length(glm::dvec2(r.x, r.z)), r.y};
}

double VaseSurface::radius_at(double h) const {
  // Side vertices are boundary_[1 .. n-2], increasing in height.
  const std::size_t first = 1, last = boundary_.size() - 2;
  if (h <= boundary_[first].y) return boundary_[first].x;
  if (h >= boundary_[last].y) return boundary_[last].x;
  // The segment [lo, lo + 1] with y[lo] <= h < y[lo + 1] (side vertex k is boundary_[k + 1]).
  const std::size_t lo = static_cast<std::size_t>(side_heights_.last_at_or_below(h)) + 1;
  const glm::dvec2 a = boundary_[lo], b = boundary_[lo + 1];
  return a.x + (b.x - a.x) * (h - a.y) / (b.y - a.y);
}

bool VaseSurface::inside(glm::dvec2 q) const {
  if (!(q.y > boundary_.front().y && q.y < boundary_.back().y)) return false;
  return q.x < radius_at(q.y);
}

VaseSurface::Closest VaseSurface::closest_local(glm::dvec2 q, int start_edge) const {
  int e = std::clamp(start_edge, 0, edge_count() - 1);
  double t = 0;
  glm::dvec2 c = closest_on_segment(boundary_[e], boundary_[e + 1], q, t);
  double d = glm::distance(c, q);
  // Descend along the polyline only through a vertex: while the closest point
  // is interior to the current edge, the proxy stays there (god-object history).
  for (int guard = 0; guard < edge_count(); ++guard) {
    int next = -1;
    if (t <= 0.0 && e > 0) next = e - 1;
    else if (t >= 1.0 && e + 1 < edge_count()) next = e + 1;
    if (next < 0) break;
    double tn = 0;
    const glm::dvec2 cn = closest_on_segment(boundary_[next], boundary_[next + 1], q, tn);
    const double dn = glm::distance(cn, q);
    if (!(dn < d - 1e-15)) break;
    e = next;
    c = cn;
    d = dn;
    t = tn;
  }
  return Closest{c, e, d};
}

VaseSurface::Closest VaseSurface::closest_global(glm::dvec2 q) const {
  Closest best{boundary_[0], 0, std::numeric_limits<double>::infinity()};
  for (int e = 0; e < edge_count(); ++e) {
    double t = 0;
    const glm::dvec2 c = closest_on_segment(boundary_[e], boundary_[e + 1], q, t);
    const double d = glm::distance(c, q);
    if (d < best.distance_m) best = Closest{c, e, d};
  }
  return best;
}

std::optional<VaseSurface::Hit> VaseSurface::first_hit(const glm::dvec3& from, const glm::dvec3& to) const {
  const glm::dvec3 a = from - base_center_m_, d = to - from;
  if (inside(to_meridian(from))) return Hit{0.0, from, closest_global(to_meridian(from)).edge};
  // rho(t)^2 = A t^2 + B t + C; h(t) = a.y + t d.y.
  const double A = d.x * d.x + d.z * d.z, B = 2 * (a.x * d.x + a.z * d.z), C = a.x * a.x + a.z * a.z;
  const double h_lo = boundary_.front().y, h_hi = boundary_.back().y;
  double best_t = std::numeric_limits<double>::infinity();
  int best_edge = -1;
  auto consider = [&](double t, int edge) {
    if (t >= 0.0 && t <= 1.0 && t < best_t) {
      best_t = t;
      best_edge = edge;
    }
  };
  // The flat base and lid.
  if (d.y != 0.0) {
    for (int cap = 0; cap < 2; ++cap) {
      const double hc = cap == 0 ? h_lo : h_hi;
      const double rc = cap == 0 ? boundary_[1].x : boundary_[boundary_.size() - 2].x;
      if ((cap == 0) != (d.y > 0.0)) continue;  // entering the base goes up, the lid down
      const double t = (hc - a.y) / d.y;
      if (t >= 0.0 && t <= 1.0 && (A * t + B) * t + C <= rc * rc) consider(t, cap == 0 ? 0 : edge_count() - 1);
    }
  }
  // The side frusta overlapping the segment's height range.
  const double y0 = std::min(a.y, a.y + d.y), y1 = std::max(a.y, a.y + d.y);
  if (y1 >= h_lo && y0 <= h_hi) {
    // The first side edge whose top is >= y0 (the last if none): from the
    // height index, then a short walk to the exact answer a binary search gives.
    const int first = first_side_edge(), last = last_side_edge();
    int e = std::clamp(side_heights_.last_at_or_below(y0), first, last);
    while (e > first && boundary_[static_cast<std::size_t>(e)].y >= y0) --e;
    while (e < last && boundary_[static_cast<std::size_t>(e) + 1].y < y0) ++e;
    for (; e <= last && boundary_[e].y <= y1; ++e) {
      const glm::dvec2 p0 = boundary_[e], p1 = boundary_[e + 1];
      const double m = (p1.x - p0.x) / (p1.y - p0.y);
      const double c0 = p0.x + m * (a.y - p0.y), c1 = m * d.y;  // rho_surface(t) = c0 + c1 t
      const double qa = A - c1 * c1, qb = B - 2 * c0 * c1, qc = C - c0 * c0;
      double roots[2];
      int nr = 0;
      if (std::fabs(qa) < 1e-300 + 1e-14 * (std::fabs(A) + c1 * c1)) {
        if (qb != 0.0) roots[nr++] = -qc / qb;
      } else {
        const double disc = qb * qb - 4 * qa * qc;
        if (disc >= 0) {
          const double sq = std::sqrt(disc);
          const double qq = -0.5 * (qb + (qb >= 0 ? sq : -sq));
          if (qq != 0.0) roots[nr++] = qc / qq;
          roots[nr++] = qq / qa;
        }
      }
      for (int i = 0; i < nr; ++i) {
        const double t = roots[i];
        const double h = a.y + t * d.y;
        if (h < p0.y - 1e-12 || h > p1.y + 1e-12) continue;
        if (c0 + c1 * t < 0) continue;
        // Only a crossing into the solid counts: rho^2 - r^2 must be decreasing.
        const double slope = 2 * A * t + B - 2 * (c0 + c1 * t) * c1;
        if (slope > 0) continue;
        consider(t, e);
      }
    }
  }
  if (best_edge < 0) return std::nullopt;
  return Hit{best_t, from + best_t * d, best_edge};
}

double VaseSurface::side_arc_m(int edge, glm::dvec2 point) const {
  if (edge < first_side_edge()) return 0.0;
  if (edge > last_side_edge()) return side_arc_.back();
  const std::size_t k = static_cast<std::size_t>(edge - 1);
  return side_arc_[k] + glm::distance(point, boundary_[static_cast<std::size_t>(edge)]);
}

glm::dvec2 VaseSurface::side_point_at_arc(double arc) const {
  if (arc <= 0) return boundary_[1];
  if (arc >= side_arc_.back()) return boundary_[boundary_.size() - 2];
  // Segment k (vertices k+1, k+2): the last with side_arc_[k] <= arc, as upper_bound finds it.
  const std::size_t k = static_cast<std::size_t>(side_arcs_.last_at_or_below(arc));
  const double len = side_arc_[k + 1] - side_arc_[k];
  const double s = len > 0 ? (arc - side_arc_[k]) / len : 0.0;
  return boundary_[k + 1] + s * (boundary_[k + 2] - boundary_[k + 1]);
}

glm::dvec2 VaseSurface::edge_normal(int edge) const {
  const glm::dvec2 t = boundary_[static_cast<std::size_t>(edge) + 1] - boundary_[static_cast<std::size_t>(edge)];
  const double len = std::hypot(t.x, t.y);
  if (!(len > 0)) return {1.0, 0.0};
  // The polyline runs counter-clockwise (base -> side -> lid) around the solid's
  // cross-section in (rho, h), so the outward normal is the tangent turned right.
  return {t.y / len, -t.x / len};
}

std::size_t VaseSurface::memory_bytes() const {
  auto index_bytes = [](const StepIndex& ix) {
    return ix.v.capacity() * sizeof(double) + ix.bucket_start.capacity() * sizeof(int);
  };
  return sizeof(*this) + boundary_.capacity() * sizeof(glm::dvec2) + side_arc_.capacity() * sizeof(double) +
         index_bytes(side_heights_) + index_bytes(side_arcs_);
}

}  // namespace heritage::engine::physics
