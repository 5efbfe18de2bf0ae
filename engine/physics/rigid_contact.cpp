#include "engine/physics/rigid_contact.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace heritage::engine::physics {

namespace {

glm::dvec3 radial(double angle) { return {std::cos(angle), 0.0, std::sin(angle)}; }
glm::dvec3 tangential(double angle) { return {-std::sin(angle), 0.0, std::cos(angle)}; }

double angle_of(const VaseSurface& s, const glm::dvec3& p, double fallback) {
  const glm::dvec3 r = p - s.base_center_m();
  if (r.x * r.x + r.z * r.z < 1e-24) return fallback;
  return std::atan2(r.z, r.x);
}

glm::dvec3 to_scene(const VaseSurface& s, double angle, glm::dvec2 meridian) {
  return s.base_center_m() + meridian.x * radial(angle) + glm::dvec3(0.0, meridian.y, 0.0);
}

glm::dvec3 normal_3d(const VaseSurface& s, double angle, int edge) {
  const glm::dvec2 n = s.edge_normal(edge);
  return n.x * radial(angle) + glm::dvec3(0.0, n.y, 0.0);
}

}  // namespace

void contact_init(const VaseSurface& surface, ContactState& state, const glm::dvec3& tool_m) {
  state = ContactState{};
  const glm::dvec2 q = surface.to_meridian(tool_m);
  state.proxy_angle_rad = angle_of(surface, tool_m, 0.0);
  const VaseSurface::Closest c = surface.closest_global(q);
  state.edge = c.edge;
  if (surface.inside(q)) {
    // Started inside: put the proxy on the nearest surface and ramp the force in.
    state.in_contact = true;
    state.ramping = true;
    state.proxy_m = to_scene(surface, state.proxy_angle_rad, c.point);
    state.normal = normal_3d(surface, state.proxy_angle_rad, c.edge);
  } else {
    state.proxy_m = tool_m;
  }
}

ContactStep contact_step(const VaseSurface& surface, const ContactParams& params, double angular_velocity_rad_per_s,
                         ContactState& state, const glm::dvec3& tool_m, const glm::dvec3& velocity_m_per_s,
                         double dt_s) {
  ContactStep out;
  if (!state.in_contact) {
    // Continuous collision from the last free position (the proxy) to the tool.
    const auto hit = surface.first_hit(state.proxy_m, tool_m);
    if (!hit) {
      state.proxy_m = tool_m;
      state.proxy_angle_rad = angle_of(surface, tool_m, state.proxy_angle_rad);
      state.penetration_m = 0;
      state.force_N = glm::dvec3(0.0);
      return out;
    }
    state.in_contact = true;
    out.began = true;
    state.proxy_angle_rad = angle_of(surface, hit->point_m, state.proxy_angle_rad);
    state.edge = hit->edge;
    state.proxy_m = hit->point_m;
  }

  // Follow the tool round the axis from the proxy's own meridian. Near or behind
  // the axis the turn is bounded, so the proxy never flips to the far side.
  const glm::dvec3 rel = tool_m - surface.base_center_m();
  const glm::dvec3 pr = state.proxy_m - surface.base_center_m();
  const double proxy_rho = std::sqrt(pr.x * pr.x + pr.z * pr.z);  // metres: no overflow for hypot to guard
  const double rho_floor = std::max(0.5 * proxy_rho, 1e-4);
  {
    const double s = glm::dot(rel, radial(state.proxy_angle_rad));
    const double q = glm::dot(rel, tangential(state.proxy_angle_rad));
    state.proxy_angle_rad += std::atan2(q, std::max(s, rho_floor));
    state.proxy_angle_rad = std::remainder(state.proxy_angle_rad, 2.0 * M_PI);
  }
  const double s = glm::dot(rel, radial(state.proxy_angle_rad));
  const VaseSurface::Closest c = surface.closest_local({s, rel.y}, state.edge);
  state.edge = c.edge;
  const glm::dvec3 proxy = to_scene(surface, state.proxy_angle_rad, c.point);
  const glm::dvec3 outward = normal_3d(surface, state.proxy_angle_rad, c.edge);

  // Release when the tool is outside and the straight way from the proxy to it is free.
  if (!surface.inside(surface.to_meridian(tool_m))) {
    const glm::dvec3 start = proxy + 1e-9 * outward;
    if (!surface.first_hit(start, tool_m)) {
      state = ContactState{false, false, 0.0, tool_m, angle_of(surface, tool_m, state.proxy_angle_rad), c.edge,
                           0.0, outward, glm::dvec3(0.0)};
      out.ended = true;
      return out;
    }
  }

  state.proxy_m = proxy;
  const glm::dvec3 d = proxy - tool_m;  // Eq. (3): -d, with d the tool's penetration past the proxy
  const double depth = glm::length(d);
  const glm::dvec3 n = depth > 1e-12 ? d / depth : outward;
  state.normal = n;
  state.penetration_m = depth;
  const double depth_rate = -glm::dot(velocity_m_per_s, n);
  // Eq. (3): F = k_c d + b_c d', unilateral (a surface can push, never pull).
  const double fn = std::max(0.0, params.stiffness_N_per_m * depth + params.damping_Ns_per_m * depth_rate);
  glm::dvec3 force = fn * n;
  if (params.friction_coefficient > 0 && fn > 0) {
    const glm::dvec3 r = proxy - surface.base_center_m();
    const glm::dvec3 surface_velocity = angular_velocity_rad_per_s * glm::dvec3(-r.z, 0.0, r.x);
    glm::dvec3 slip = velocity_m_per_s - surface_velocity;
    slip -= glm::dot(slip, n) * n;
    const double speed = glm::length(slip);
    force -= params.friction_coefficient * fn * slip / std::max(speed, params.friction_velocity_m_per_s);
  }
  if (state.ramping) {
    state.ramp_elapsed_s += dt_s;
    force *= std::min(1.0, state.ramp_elapsed_s / params.ramp_time_s);
    if (state.ramp_elapsed_s >= params.ramp_time_s) state.ramping = false;
  }
  state.force_N = force;
  out.force_N = force;
  return out;
}

}  // namespace heritage::engine::physics
