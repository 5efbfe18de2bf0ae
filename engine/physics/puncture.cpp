#include "engine/physics/puncture.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace heritage::engine::physics {

std::string_view puncture_phase_name(PuncturePhase phase) {
  switch (phase) {
    case PuncturePhase::approach: return "approach";
    case PuncturePhase::deformation: return "deformation";
    case PuncturePhase::yield: return "yield";
    case PuncturePhase::friction: return "friction";
    case PuncturePhase::under: return "under";
  }
  return "?";
}

double deformation_force_N(const PunctureParams& p, double depth_m) {
  return depth_m > 0 ? p.alpha_N_per_m_pow_beta * std::pow(depth_m, p.beta) : 0.0;
}

double yield_depth_m(const PunctureParams& p) { return std::pow(p.yield_force_N / p.alpha_N_per_m_pow_beta, 1.0 / p.beta); }

PunctureState make_puncture_state(const HoopSpec& hoop) {
  PunctureState s;
  s.holes.reserve(static_cast<std::size_t>(hoop.puncture.max_holes));
  return s;
}

namespace {

struct Local {
  glm::dvec2 plane;  // (x, z) relative to the hoop centre
  double depth;      // below the fabric plane, + down
};

Local local(const HoopSpec& hoop, const glm::dvec3& p) {
  return {{p.x - hoop.center_m.x, p.z - hoop.center_m.z}, hoop.center_m.y - p.y};
}

glm::dvec3 on_plane(const HoopSpec& hoop, glm::dvec2 plane) {
  return {hoop.center_m.x + plane.x, hoop.center_m.y, hoop.center_m.z + plane.y};
}

int find_hole(const PunctureState& s, glm::dvec2 at, double radius) {
  int best = -1;
  double best_d = radius;
  for (std::size_t i = 0; i < s.holes.size(); ++i) {
    const double d = glm::length(s.holes[i] - at);
    if (d <= best_d) {
      best = static_cast<int>(i);
      best_d = d;
    }
  }
  return best;
}

// The stick-slip friction proxy along the shaft: a stiff spring to an anchor
// that slides once the spring force would exceed the cap (|F| <= cap always).
double axial_friction(const PunctureParams& p, PunctureState& s, double tip_y) {
  double f = p.grip_stiffness_N_per_m * (s.anchor_y_m - tip_y);
  if (f > s.friction_cap_N) {
    f = s.friction_cap_N;
    s.anchor_y_m = tip_y + f / p.grip_stiffness_N_per_m;
  } else if (f < -s.friction_cap_N) {
    f = -s.friction_cap_N;
    s.anchor_y_m = tip_y + f / p.grip_stiffness_N_per_m;
  }
  return f;
}

// The hole holds the shaft laterally; beyond lateral_max_force_N the weave gives way (the hole moves).
glm::dvec2 lateral_hold(const PunctureParams& p, PunctureState& s, glm::dvec2 plane, glm::dvec2 velocity) {
  if (p.lateral_stiffness_N_per_m <= 0) return glm::dvec2(0.0);
  glm::dvec2 e = plane - s.contact_m;
  const double el = glm::length(e);
  const double max_e = p.lateral_max_force_N / p.lateral_stiffness_N_per_m;
  if (el > max_e) {
    s.contact_m = plane - e * (max_e / el);
    e = plane - s.contact_m;
  }
  glm::dvec2 f = -p.lateral_stiffness_N_per_m * e - p.lateral_damping_Ns_per_m * velocity;
  const double fl = glm::length(f);
  if (fl > p.lateral_max_force_N && fl > 0) f *= p.lateral_max_force_N / fl;
  return f;
}

}  // namespace

void puncture_init(const HoopSpec& hoop, PunctureState& state, const glm::dvec3& tool_m) {
  const Local l = local(hoop, tool_m);
  state.phase = l.depth > 0 ? PuncturePhase::under : PuncturePhase::approach;
  state.depth_m = l.depth;
  state.phase_time_s = 0;
  state.force_N = glm::dvec3(0.0);
}

PunctureStep puncture_step(const HoopSpec& hoop, PunctureState& s, const glm::dvec3& previous_tool_m,
                           const glm::dvec3& tool_m, const glm::dvec3& velocity_m_per_s, double dt_s) {
  const PunctureParams& p = hoop.puncture;
  PunctureStep out;
  const Local prev = local(hoop, previous_tool_m);
  const Local now = local(hoop, tool_m);
  const glm::dvec2 v_plane{velocity_m_per_s.x, velocity_m_per_s.z};
  s.depth_m = now.depth;
  s.phase_time_s += dt_s;
  double axial = 0;
  glm::dvec2 lateral{0.0};

  auto enter = [&](PuncturePhase phase) {
    s.phase = phase;
    s.phase_time_s = 0;
  };

  if (s.phase == PuncturePhase::under && now.depth <= 0) enter(PuncturePhase::approach);

  if (s.phase == PuncturePhase::approach && now.depth > 0) {
    // Crossed the fabric plane since the last sample: where?
    const double span = now.depth - prev.depth;
    const double t0 = span > 0 ? std::clamp(-prev.depth / span, 0.0, 1.0) : 1.0;
    const glm::dvec2 crossing = prev.plane + t0 * (now.plane - prev.plane);
    if (glm::length(crossing) >= hoop.radius_m) {
      enter(PuncturePhase::under);
    } else if (const int h = find_hole(s, crossing, p.hole_radius_m); h >= 0) {
      // Re-entry: the needle finds the hole, no yield (Eq. 6 at once).
      enter(PuncturePhase::friction);
      s.hole = h;
      s.contact_m = s.holes[static_cast<std::size_t>(h)];
      s.anchor_y_m = tool_m.y;
      s.friction_cap_N = p.friction_coefficient * p.grip_normal_force_N;
      out.punctured = true;
      out.reentry = true;
      out.puncture_point_m = on_plane(hoop, s.contact_m);
    } else {
      enter(PuncturePhase::deformation);
      s.contact_m = crossing;
    }
  }

  if (s.phase == PuncturePhase::deformation) {
    if (now.depth <= 0) {
      enter(PuncturePhase::approach);
    } else if (glm::length(now.plane) >= hoop.radius_m) {
      enter(PuncturePhase::under);
    } else {
      s.contact_m = now.plane;
      const double x_yield = yield_depth_m(p);
      const double f1 = deformation_force_N(p, now.depth);  // Eq. (4)
      if (f1 >= p.yield_force_N || now.depth >= x_yield) {
        // Eq. (5): the pop. The hole is where the depth reached x_yield on the way.
        const double span = now.depth - prev.depth;
        const double t = (prev.depth < x_yield && span > 0) ? std::clamp((x_yield - prev.depth) / span, 0.0, 1.0) : 1.0;
        s.contact_m = prev.plane + t * (now.plane - prev.plane);
        enter(PuncturePhase::yield);
        s.hole = -1;
        s.friction_cap_N = p.yield_force_N;
        s.anchor_y_m = tool_m.y + p.yield_force_N / p.grip_stiffness_N_per_m;
        out.punctured = true;
        out.pop_force_N = p.yield_force_N;
        out.puncture_point_m = on_plane(hoop, s.contact_m);
      } else {
        axial = f1;
      }
    }
  }

  if (s.phase == PuncturePhase::yield || s.phase == PuncturePhase::friction) {
    if (now.depth <= -p.exit_hysteresis_m) {
      // Exit: withdrawal records the hole (a re-entered hole is already recorded).
      out.exited = true;
      out.exit_point_m = on_plane(hoop, s.contact_m);
      if (s.hole < 0) {
        if (s.holes.size() < s.holes.capacity()) {
          s.holes.push_back(s.contact_m);
          s.hole = static_cast<int>(s.holes.size()) - 1;
        } else {
          ++s.holes_dropped;
        }
      }
      out.exited_hole = s.hole;
      s.hole = -1;
      enter(PuncturePhase::approach);
    } else {
      if (s.phase == PuncturePhase::yield) {
        const double u = p.drop_time_s > 0 ? std::min(1.0, s.phase_time_s / p.drop_time_s) : 1.0;
        const double smooth = u * u * (3.0 - 2.0 * u);
        s.friction_cap_N = p.yield_force_N - p.drop_force_N * smooth;  // Eq. (5), shaped
        if (u >= 1.0) enter(PuncturePhase::friction);
      } else {
        s.friction_cap_N = p.friction_coefficient * p.grip_normal_force_N;  // Eq. (6)
      }
      axial = axial_friction(p, s, tool_m.y);
      lateral = lateral_hold(p, s, now.plane, v_plane);
    }
  }

  s.axial_force_N = axial;
  s.force_N = glm::dvec3(lateral.x, axial, lateral.y);
  out.force_N = s.force_N;
  return out;
}

}  // namespace heritage::engine::physics
