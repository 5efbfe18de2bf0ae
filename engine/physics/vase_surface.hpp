// The vase as a closed solid of revolution about the turntable axis (+y): its
// profile curve sampled into a meridian polyline, with the geometric queries
// the contact proxy and the glaze map need (inside test, closest boundary
// point, first hit of a moving point). It is geometry only: no forces, no
// rotation (the solid is symmetric, so turning it changes no query).
#pragma once

#include <optional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "engine/scene/scene.hpp"

namespace heritage::engine::physics {

// The profile curve r(h) through the scene's control points (linear or
// monotone cubic), evaluated exactly; h in [0, height]. The renderer lathes it.
double profile_radius_m(const VaseSpec& vase, double height_m);
// `segments` + 1 points of the profile curve, equally spaced in height.
std::vector<ProfilePoint> sample_profile(const VaseSpec& vase, int segments);

class VaseSurface {
 public:
  // Samples the profile with vase.profile_samples segments. The spec must be valid.
  static VaseSurface build(const VaseSpec& vase);

  // Meridian coordinates: x = rho (distance from the axis), y = height above the base.
  glm::dvec2 to_meridian(const glm::dvec3& p_m) const;
  const glm::dvec3& base_center_m() const { return base_center_m_; }
  double height_m() const { return boundary_.back().y; }

  // The closed boundary polyline, from the axis at the base, out along the base,
  // up the side and in along the lid back to the axis. Edge i joins vertex i and i+1.
  const std::vector<glm::dvec2>& boundary() const { return boundary_; }
  int edge_count() const { return static_cast<int>(boundary_.size()) - 1; }
  int first_side_edge() const { return 1; }
  int last_side_edge() const { return edge_count() - 2; }
  bool is_side_edge(int edge) const { return edge >= first_side_edge() && edge <= last_side_edge(); }

  // Inside the solid in meridian coordinates; x may be negative (behind the axis).
  bool inside(glm::dvec2 q) const;
  // Radius of the sampled profile at height h (clamped to the side).
  double radius_at(double height_m) const;

  struct Closest {
    glm::dvec2 point{0.0};  // on the boundary, meridian coordinates
    int edge = 0;
    double distance_m = 0;
  };
  // Closest boundary point by a descent along the polyline from `start_edge`
  // (history-dependent, as a god-object must be: it never jumps across the vase).
  Closest closest_local(glm::dvec2 q, int start_edge) const;
  Closest closest_global(glm::dvec2 q) const;

  struct Hit {
    double t = 0;             // segment parameter in [0, 1]
    glm::dvec3 point_m{0.0};  // scene frame
    int edge = 0;             // boundary edge hit
  };
  // The first point where the straight segment from -> to enters the solid
  // (continuous collision: a tool crossing the vase within one tick is caught).
  std::optional<Hit> first_hit(const glm::dvec3& from_m, const glm::dvec3& to_m) const;

  // Arc length along the side from the base rim to a side point, and in total.
  double side_arc_m(int edge, glm::dvec2 point) const;
  double side_length_m() const { return side_arc_.back(); }
  // The side point at an arc length (for the glaze map's texel rows).
  glm::dvec2 side_point_at_arc(double arc_m) const;
  // Outward unit normal of a boundary edge, meridian coordinates.
  glm::dvec2 edge_normal(int edge) const;

  std::size_t memory_bytes() const;

 private:
  // The largest i with v[i] <= x in a non-decreasing v (v.front() <= x), the
  // answer of a binary search, from a uniform bucket table and a short scan:
  // the per-tick profile lookups (radius_at, side_point_at_arc) are O(1).
  struct StepIndex {
    std::vector<double> v;
    std::vector<int> bucket_start;  // per bucket: the answer at the bucket's lower edge
    double x0 = 0, buckets_per_unit = 0;
    static StepIndex build(std::vector<double> values);
    int last_at_or_below(double x) const;
  };

  glm::dvec3 base_center_m_{0.0};
  std::vector<glm::dvec2> boundary_;  // see boundary()
  std::vector<double> side_arc_;      // cumulative arc at side vertices 1..edge_count()-1
  StepIndex side_heights_;            // boundary_[1 .. n-2].y
  StepIndex side_arcs_;               // side_arc_
};

}  // namespace heritage::engine::physics
