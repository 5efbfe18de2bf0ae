// Applies a protocol to a scene before engine::Model::build(): the protocol's
// physical parameters (Eqs. 3-6, assigned whole: they are the engine's own
// structs), the task's parameters (stencil, tolerances, target distance,
// time limit) and a condition's shader override (the Blinn-Phong ablation).
// This is the "protocol -> model" step of the data flow; both the
// interactive session and simulated participants use it, so they run the
// same model for the same condition.
#pragma once

#include <optional>
#include <string>

#include "common/result.hpp"
#include "engine/scene/scene.hpp"
#include "engine/scene/shading_model.hpp"
#include "study/protocol/protocol.hpp"

namespace heritage::study {

// Loads task.scene_path, applies the protocol and the optional shader
// override, as stored for the condition ("cook_torrance" | "kajiya_kay" |
// "blinn_phong"), to the task's material, and validates the result. Errors
// name the scene file.
common::Result<engine::Scene> scene_for_task(const Protocol& protocol, const Task& task,
                                             const std::optional<std::string>& shader_override);

// The same, on a scene already loaded (for tests and callers that cache
// scenes). The scene must hold exactly one task (glazing or embroidery).
common::Status apply_protocol(engine::Scene& scene, const Protocol& protocol, const Task& task,
                              std::optional<engine::ShadingModel> shader_override);

}  // namespace heritage::study
