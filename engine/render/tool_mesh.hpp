// The hand tool as render meshes: an embroidery needle (a steel shaft with a
// conical point and an eye) or a glazing brush (bamboo handle, metal ferrule,
// bristle tuft). Built in the tool frame: the tip (the device point) at the
// origin, the body along +y. Each part carries the material it is drawn with.
#pragma once

#include <glm/glm.hpp>

#include <vector>

#include "engine/render/brdf_reference.hpp"
#include "engine/render/mesh.hpp"
#include "engine/scene/scene.hpp"

namespace heritage::render {

struct ToolPart {
  const char* name;
  Mesh mesh;
  brdf::CookTorrance shading;  // tools are drawn as dielectrics or metals with Eq. (1)
};

std::vector<ToolPart> tool_parts(const engine::ToolSpec& tool);

// Tool frame to scene frame: tip at tip_m, the body tilted by tilt_rad from
// +y towards -x (a right-handed user's grip seen from the default camera).
glm::mat4 tool_model_matrix(const glm::dvec3& tip_m, double tilt_rad);

}  // namespace heritage::render
