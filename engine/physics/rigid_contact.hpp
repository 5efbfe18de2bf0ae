// Eq. (3): the vase's rigid contact as a god-object proxy that stays on the
// surface, and the penalty F = -k_c d - b_c v on the tool-proxy distance, with
// optional Coulomb friction against the turning surface. The proxy tracks the
// tool by continuous collision, so a fast tool can never pass through. A tool
// that starts inside gets a force ramped in over ramp_time_s (no kick).
#pragma once

#include <glm/vec3.hpp>

#include "engine/physics/vase_surface.hpp"
#include "engine/scene/scene.hpp"

namespace heritage::engine::physics {

struct ContactState {
  bool in_contact = false;
  bool ramping = false;          // the tool started inside; force scale ramps 0 -> 1
  double ramp_elapsed_s = 0;     // [s]
  glm::dvec3 proxy_m{0.0};       // [m] god-object position (= tool when free)
  double proxy_angle_rad = 0;    // [rad] meridian of the proxy, scene frame
  int edge = 1;                  // boundary edge the proxy is on
  double penetration_m = 0;      // [m] |tool - proxy| while in contact
  glm::dvec3 normal{0.0, 1.0, 0.0};  // outward unit normal at the proxy
  glm::dvec3 force_N{0.0};       // [N] last contact force
};

struct ContactStep {
  glm::dvec3 force_N{0.0};
  bool began = false;
  bool ended = false;
};

// Places the proxy for the first sample (handles a tool that starts inside).
void contact_init(const VaseSurface& surface, ContactState& state, const glm::dvec3& tool_m);

// One tick. tool_m / velocity are the device sample; angular velocity turns the
// surface under the tool for friction. Never allocates; inputs must be finite.
ContactStep contact_step(const VaseSurface& surface, const ContactParams& params,
                         double angular_velocity_rad_per_s, ContactState& state, const glm::dvec3& tool_m,
                         const glm::dvec3& velocity_m_per_s, double dt_s);

}  // namespace heritage::engine::physics
