#include "engine/step.hpp"

#include <cmath>

#include <glm/geometric.hpp>

namespace heritage::engine {

namespace {

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void emit(State& s, EventKind kind, const glm::dvec3& at, double value = 0, int index = -1, bool flag = false) {
  s.events.push(Event{kind, s.tick, s.time_s, at, value, index, flag});
}

}  // namespace

ForceCommand step(const Model& model, State& state, const DeviceSample& sample, double dt_s) {
  if (!std::isfinite(dt_s) || !(dt_s > 0)) {
    ++state.warnings.bad_dt;
    state.force = ForceCommand{};
    return state.force;
  }
  state.time_s += dt_s;
  ++state.tick;
  const double two_pi = 2.0 * M_PI;
  if (model.vase_surface()) {
    state.vase_angle_rad = std::fmod(state.vase_angle_rad + model.scene().vase->angular_velocity_rad_per_s * dt_s, two_pi);
    if (state.vase_angle_rad < 0) state.vase_angle_rad += two_pi;
  }
  const glm::dvec3 tool = sample.position_m;
  const glm::dvec3 velocity = sample.velocity_m_per_s;
  if (!finite(tool) || !finite(velocity)) {
    // Safe state: no force, nothing integrated from the bad sample.
    ++state.warnings.nonfinite_input;
    state.force = ForceCommand{};
    return state.force;
  }
  double h = dt_s;
  if (h > model.max_step_s()) {
    h = model.max_step_s();
    ++state.warnings.dt_clamped;
  }
  const Scene& scene = model.scene();
  if (!state.started) {
    state.started = true;
    state.tool_m = tool;
    if (state.contact) physics::contact_init(*model.vase_surface(), *state.contact, tool);
    if (state.puncture) physics::puncture_init(*scene.hoop, *state.puncture, tool);
  }
  const glm::dvec3 previous = state.tool_m;
  glm::dvec3 force{0.0};

  if (state.contact) {
    const physics::ContactStep c = physics::contact_step(*model.vase_surface(), scene.vase->contact,
                                                         scene.vase->angular_velocity_rad_per_s, *state.contact, tool,
                                                         velocity, h);
    force += c.force_N;
    if (c.began) emit(state, EventKind::contact_begin, state.contact->proxy_m);
    if (c.ended) emit(state, EventKind::contact_end, tool);
  }

  bool punctured = false;
  glm::dvec3 puncture_point{0.0};
  if (state.puncture) {
    physics::PunctureState& p = *state.puncture;
    const physics::PunctureStep r = physics::puncture_step(*scene.hoop, p, previous, tool, velocity, h);
    force += r.force_N;
    if (r.punctured) {
      punctured = true;
      puncture_point = r.puncture_point_m;
      emit(state, EventKind::puncture, r.puncture_point_m, r.pop_force_N, -1, r.reentry);
    }
    if (r.exited) emit(state, EventKind::hole_exit, r.exit_point_m, 0.0, r.exited_hole);
    if (state.fabric) {
      // The needle drives the fabric: pinned under the tip while it presses,
      // dragged by the shaft friction once through.
      physics::FabricState& f = *state.fabric;
      f.pinned_node = -1;
      f.load_node = -1;
      if (p.phase == physics::PuncturePhase::deformation) {
        f.pinned_node = model.fabric()->nearest_free_node(p.contact_m);
        f.pinned_displacement_m = -p.depth_m;
      } else if (p.phase == physics::PuncturePhase::yield || p.phase == physics::PuncturePhase::friction) {
        f.load_node = model.fabric()->nearest_free_node(p.contact_m);
        f.load_N = -p.axial_force_N;
      }
    }
  }
  if (state.fabric) physics::fabric_step(*model.fabric(), *state.fabric, h);

  if (state.glaze && !(state.glazing && state.glazing->done))
    physics::glaze_deposit(*model.vase_surface(), *model.glaze_map(), *state.glaze, tool, state.vase_angle_rad, h);

  if (state.glazing && !state.glazing->done) {
    if (tasks::update_glazing(*model.glaze_map(), *state.glaze, *state.glazing, (sample.buttons & button_done) != 0,
                              state.time_s)) {
      // The deposits of the unfinished period still belong to the map.
      physics::glaze_flush(*model.vase_surface(), *model.glaze_map(), *state.glaze);
      emit(state, EventKind::task_done, tool, state.glazing->tct_s, glazing_task_index, state.glazing->completed);
    }
  }
  if (state.embroidery && !state.embroidery->done) {
    tasks::EmbroideryState& e = *state.embroidery;
    if (punctured) {
      const glm::dvec2 plane{puncture_point.x - scene.hoop->center_m.x, puncture_point.z - scene.hoop->center_m.z};
      const tasks::StitchResult r = tasks::record_puncture(*model.stencil(), e, plane, state.time_s);
      if (r.stitched) emit(state, EventKind::stitch_completed, puncture_point, r.error_m, r.target);
      if (r.finished) emit(state, EventKind::task_done, puncture_point, e.tct_s, embroidery_task_index, true);
    }
    if (tasks::check_time_limit(*scene.embroidery, e, state.time_s))
      emit(state, EventKind::task_done, tool, e.tct_s, embroidery_task_index, false);
  }

  if (!finite(force)) {
    ++state.warnings.nonfinite_force;
    force = glm::dvec3(0.0);
  }
  const double magnitude = glm::length(force);
  if (magnitude > scene.tool.max_force_N) force *= scene.tool.max_force_N / magnitude;
  state.tool_m = tool;
  state.force.force_N = force;
  return state.force;
}

}  // namespace heritage::engine
