// Small scenes built in code for the engine's physics and task tests, with
// analytic geometry (a cylinder vase, a vase with a shoulder and a neck, a
// hoop at the origin), and a driver that steps a Model along a trajectory.
#pragma once

#include <functional>
#include <vector>

#include "engine/model.hpp"
#include "engine/scene/scene.hpp"
#include "engine/state.hpp"
#include "engine/step.hpp"

namespace heritage::engine::testing_scenes {

inline Material porcelain() { return Material{"porcelain", MaterialKind::rigid, CookTorranceShading{}}; }
inline Material silk() { return Material{"silk", MaterialKind::soft, KajiyaKayShading{}}; }

// A cylinder of radius 40 mm and height 100 mm on the origin, not turning.
inline Scene cylinder_scene() {
  Scene s;
  s.name = "cylinder";
  s.effects = {Effect::rigid_contact, Effect::shading_cook_torrance};
  s.materials = {porcelain()};
  VaseSpec v;
  v.material = "porcelain";
  v.base_center_m = {0, 0, 0};
  v.profile = {{0.04, 0.0}, {0.04, 0.1}};
  v.interpolation = ProfileInterpolation::linear;
  v.angular_velocity_rad_per_s = 0.0;
  v.contact.stiffness_N_per_m = 800;
  v.contact.damping_Ns_per_m = 1.0;
  s.vase = v;
  return s;
}

// A shoulder (convex corner at r = 40 mm, h = 50 mm) and a neck (concave corner at r = 20 mm, h = 60 mm).
inline Scene shoulder_scene() {
  Scene s = cylinder_scene();
  s.vase->profile = {{0.04, 0.0}, {0.04, 0.05}, {0.02, 0.06}, {0.02, 0.1}};
  return s;
}

// A hoop of radius 50 mm at the origin (fabric plane y = 0) with the default puncture parameters.
inline Scene hoop_scene(bool fabric = true) {
  Scene s;
  s.name = "hoop";
  s.effects = {Effect::puncture, Effect::shading_kajiya_kay};
  if (fabric) s.effects = s.effects.with(Effect::fabric_deformation);
  s.materials = {silk()};
  HoopSpec h;
  h.fabric_material = "silk";
  h.center_m = {0, 0, 0};
  h.radius_m = 0.05;
  s.hoop = h;
  s.tool.kind = ToolKind::needle;
  return s;
}

inline Model build(const Scene& s) {
  auto m = Model::build(s);
  CHECK(m.ok());
  return std::move(m).value();
}

inline DeviceSample sample(glm::dvec3 p, glm::dvec3 v = glm::dvec3(0.0), std::uint32_t buttons = 0) {
  DeviceSample d;
  d.position_m = p;
  d.velocity_m_per_s = v;
  d.buttons = buttons;
  return d;
}

struct Tick {
  glm::dvec3 position_m{0.0};
  glm::dvec3 force_N{0.0};
  double time_s = 0;
};

// Steps along path(t) for duration at dt, with velocities by finite difference.
inline std::vector<Tick> drive(const Model& model, State& state, const std::function<glm::dvec3(double)>& path,
                               double duration_s, double dt_s = 1e-3, std::vector<Event>* events = nullptr) {
  std::vector<Tick> out;
  const int n = static_cast<int>(duration_s / dt_s + 0.5);
  glm::dvec3 previous = path(0.0);
  for (int i = 0; i <= n; ++i) {
    const double t = i * dt_s;
    const glm::dvec3 p = path(t);
    const glm::dvec3 v = i == 0 ? glm::dvec3(0.0) : (p - previous) / dt_s;
    const ForceCommand f = step(model, state, sample(p, v), dt_s);
    if (events) events->insert(events->end(), state.events.begin(), state.events.end());
    state.events.clear();
    out.push_back({p, f.force_N, state.time_s});
    previous = p;
  }
  return out;
}

}  // namespace heritage::engine::testing_scenes
