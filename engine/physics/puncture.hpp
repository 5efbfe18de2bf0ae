// Eqs. (4)-(6): the three-phase needle puncture, a state machine per insertion.
//   approach -> deformation (F1 = alpha x^beta) -> yield (the pop: the force
//   falls from F_yield to F_yield - dF, shaped over drop_time_s) -> friction
//   (F3 = mu F_normal through a stick-slip proxy, plus a lateral hold) -> exit,
//   which records a hole. Re-entering a hole skips the yield. The phase only
//   returns to approach once the tip is exit_hysteresis_m above the fabric, so
//   a force hovering at F_yield cannot chatter. The crossing is found on the
//   segment between two samples, so a needle crossing within one tick still
//   punctures. The fabric is the plane y = hoop centre, inside the hoop.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "engine/scene/scene.hpp"

namespace heritage::engine::physics {

enum class PuncturePhase : std::uint8_t {
  approach,     // above the fabric (or outside the hoop); no force
  deformation,  // Eq. (4): pressing the fabric down
  yield,        // Eq. (5): the pop, shaped over drop_time_s
  friction,     // Eq. (6): the shaft slides through the hole
  under,        // below the fabric without having pierced it (came in beside the hoop)
};

std::string_view puncture_phase_name(PuncturePhase phase);

struct PunctureState {
  PuncturePhase phase = PuncturePhase::approach;
  double depth_m = 0;             // [m] x of Eq. (4): tip depth below the fabric plane
  double phase_time_s = 0;        // [s] time in the current phase
  double anchor_y_m = 0;          // [m] stick-slip friction proxy along the shaft
  double friction_cap_N = 0;      // [N] current bound of the axial friction force
  double axial_force_N = 0;       // [N] last axial force on the needle (+y up)
  glm::dvec2 contact_m{0.0};      // [m] fabric-plane (x, z) of the needle in the fabric
  int hole = -1;                  // hole the needle is in (yield/friction), -1 otherwise
  std::vector<glm::dvec2> holes;  // fabric-plane (x, z) of recorded holes; capacity max_holes
  std::uint32_t holes_dropped = 0;  // holes not recorded because the list was full
  glm::dvec3 force_N{0.0};        // [N] last puncture force
};

struct PunctureStep {
  glm::dvec3 force_N{0.0};
  bool punctured = false;        // entered the shaft phase this tick
  bool reentry = false;          // ... through an existing hole
  glm::dvec3 puncture_point_m{0.0};  // where it went through (on the fabric plane)
  double pop_force_N = 0;        // force at the pop (0 on re-entry)
  bool exited = false;           // withdrew this tick; hole index in state.hole
  int exited_hole = -1;
  glm::dvec3 exit_point_m{0.0};
};

// Sizes the hole list (the only allocation).
PunctureState make_puncture_state(const HoopSpec& hoop);
// Sets the phase for the first sample (a needle that starts below the fabric is `under`).
void puncture_init(const HoopSpec& hoop, PunctureState& state, const glm::dvec3& tool_m);

// One tick; previous_tool_m is the last sample (the crossing is searched between them).
PunctureStep puncture_step(const HoopSpec& hoop, PunctureState& state, const glm::dvec3& previous_tool_m,
                           const glm::dvec3& tool_m, const glm::dvec3& velocity_m_per_s, double dt_s);

// Eq. (4) alone, for tests and plots: alpha x^beta for x > 0, else 0.
double deformation_force_N(const PunctureParams& params, double depth_m);
// The depth at which Eq. (4) reaches F_yield.
double yield_depth_m(const PunctureParams& params);

}  // namespace heritage::engine::physics
