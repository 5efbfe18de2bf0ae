#include "study/protocol/scene_overrides.hpp"

namespace heritage::study {

common::Status apply_protocol(engine::Scene& scene, const Protocol& protocol, const Task& task,
                              std::optional<engine::ShadingModel> shader_override) {
  const std::string file = task.scene_path.string();
  const std::optional<engine::TaskKind> kind = scene.task_kind();
  if (!kind) return common::bad_input(file, "/tasks", "must hold exactly one task (glazing or embroidery) for a study");
  if (scene.vase) scene.vase->contact = protocol.rigid_contact;
  if (scene.hoop) scene.hoop->puncture = protocol.puncture;
  switch (*kind) {
    case engine::TaskKind::glazing: {
      auto& g = *scene.glazing;
      g.time_limit_s = task.time_limit_s;
      if (task.target_distance_m) g.target_distance_m = *task.target_distance_m;
      if (task.brush_radius_m) scene.tool.tip_radius_m = *task.brush_radius_m;
      if (task.completion_coverage_fraction) g.completion_coverage_fraction = *task.completion_coverage_fraction;
      if (task.uniformity_tolerance_fraction) g.uniformity_tolerance_fraction = *task.uniformity_tolerance_fraction;
      break;
    }
    case engine::TaskKind::embroidery: {
      auto& e = *scene.embroidery;
      e.time_limit_s = task.time_limit_s;
      if (task.stitch_count) e.stitch_count = *task.stitch_count;
      if (task.stitch_spacing_m) e.spacing_m = *task.stitch_spacing_m;
      if (task.line_separation_m) e.line_separation_m = *task.line_separation_m;
      if (task.error_tolerance_m) e.tolerance_m = *task.error_tolerance_m;
      break;
    }
  }
  if (shader_override) {
    // The override applies to the task's own material: the fabric for
    // embroidery, the vase for glazing.
    const engine::Material* target = scene.task_material(*kind);
    if (!target) return common::bad_input(file, "/materials", "has no material of the task for the shader override");
    for (auto& m : scene.materials)
      if (&m == target) m.shading = engine::reshade(m.shading, *shader_override);
    engine::sync_shading_effects(scene);  // the effect set names exactly the shading models in use
  }
  return engine::validate_scene(scene);
}

common::Result<engine::Scene> scene_for_task(const Protocol& protocol, const Task& task,
                                             const std::optional<std::string>& shader_override) {
  std::optional<engine::ShadingModel> model;
  if (shader_override) {
    model = engine::shading_model_named(*shader_override);
    if (!model)
      return common::bad_input(task.scene_path.string(), "/materials",
                               "unknown shader override '" + *shader_override + "'");
  }
  auto scene = engine::load_scene(task.scene_path);
  HERITAGE_TRY(scene);
  HERITAGE_TRY(apply_protocol(*scene, protocol, task, model));
  return scene;
}

}  // namespace heritage::study
