#include "study/protocol/scene_overrides.hpp"

namespace heritage::study {

namespace {

// A shading of the requested model that keeps the material's colour.
engine::Shading reshade(const engine::Shading& current, const std::string& model) {
  glm::dvec3 color = std::visit(
      [](const auto& s) -> glm::dvec3 {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, engine::CookTorranceShading>) return s.base_color_linear;
        else if constexpr (std::is_same_v<T, engine::KajiyaKayShading>) return s.thread_color_linear;
        else return s.diffuse_color_linear;
      },
      current);
  if (model == "cook_torrance") {
    engine::CookTorranceShading s;
    s.base_color_linear = color;
    return s;
  }
  if (model == "kajiya_kay") {
    engine::KajiyaKayShading s;
    s.thread_color_linear = color;
    return s;
  }
  engine::BlinnPhongShading s;
  s.diffuse_color_linear = color;
  return s;
}

}  // namespace

common::Status apply_protocol(engine::Scene& scene, const Protocol& protocol, const Task& task,
                              const std::optional<std::string>& shader_override) {
  const std::string file = task.scene_path.string();
  if (scene.vase) {
    auto& c = scene.vase->contact;
    c.stiffness_N_per_m = protocol.rigid_contact.stiffness_N_per_m;
    c.damping_Ns_per_m = protocol.rigid_contact.damping_Ns_per_m;
    c.friction_coefficient = protocol.rigid_contact.friction_coefficient;
  }
  if (scene.hoop) {
    auto& p = scene.hoop->puncture;
    p.alpha_N_per_m_pow_beta = protocol.puncture.alpha_N_per_m_pow_beta;
    p.beta = protocol.puncture.beta;
    p.yield_force_N = protocol.puncture.yield_force_N;
    p.drop_force_N = protocol.puncture.pop_drop_N;
    p.drop_time_s = protocol.puncture.pop_duration_s;
    p.friction_coefficient = protocol.puncture.friction_coefficient;
    p.grip_normal_force_N = protocol.puncture.shaft_normal_force_N;
  }
  if (scene.glazing && task.within_level != "embroidery") {
    auto& g = *scene.glazing;
    g.time_limit_s = task.time_limit_s;
    if (task.target_distance_m) g.target_distance_m = *task.target_distance_m;
    if (task.brush_radius_m) scene.tool.tip_radius_m = *task.brush_radius_m;
    if (task.completion_coverage_fraction) g.completion_coverage_fraction = *task.completion_coverage_fraction;
    if (task.uniformity_tolerance_fraction) g.uniformity_tolerance_fraction = *task.uniformity_tolerance_fraction;
  }
  if (scene.embroidery && task.within_level != "ceramic") {
    auto& e = *scene.embroidery;
    e.time_limit_s = task.time_limit_s;
    if (task.stitch_count) e.stitch_count = *task.stitch_count;
    if (task.stitch_spacing_m) e.spacing_m = *task.stitch_spacing_m;
    if (task.line_separation_m) e.line_separation_m = *task.line_separation_m;
    if (task.error_tolerance_m) e.tolerance_m = *task.error_tolerance_m;
  }
  if (shader_override) {
    // The override applies to the task's own material: the fabric for
    // embroidery, the vase for glazing.
    const std::string target = scene.hoop && task.within_level != "ceramic" ? scene.hoop->fabric_material
                               : scene.vase                                 ? scene.vase->material
                                                                            : std::string();
    bool found = false;
    for (auto& m : scene.materials) {
      if (m.name != target) continue;
      m.shading = reshade(m.shading, *shader_override);
      found = true;
    }
    engine::sync_shading_effects(scene);  // the effect set names exactly the shading models in use
    if (!found)
      return common::bad_input(file, "/materials", "has no material '" + target + "' for the shader override");
  }
  return engine::validate_scene(scene);
}

common::Result<engine::Scene> scene_for_task(const Protocol& protocol, const Task& task,
                                             const std::optional<std::string>& shader_override) {
  auto scene = engine::load_scene(task.scene_path);
  HERITAGE_TRY(scene);
  HERITAGE_TRY(apply_protocol(*scene, protocol, task, shader_override));
  return scene;
}

}  // namespace heritage::study
