// The porcelain vase as a render mesh: the scene's profile curve (the same
// r(h) the contact model uses, engine/physics/vase_surface.hpp) lathed about
// the turntable axis, with a flat foot and an open mouth whose lip shows the
// wall thickness. Built in the vase frame (axis +y, base centre at the
// origin); vase_model_matrix() places it in the scene at a turntable angle.
#pragma once

#include <glm/glm.hpp>

#include "engine/render/mesh.hpp"
#include "engine/scene/scene.hpp"

namespace heritage::render {

struct VaseMeshOptions {
  int segments = 96;          // slices around the axis
  int profile_samples = 96;   // points along the profile curve
  float wall_thickness_m = 0.003f;  // [m] shown at the lip
};

// uv: u around the axis, v along the outer side's arc length from the foot
// (0) to the rim (1), so the blue-and-white pattern wraps the body. The lip
// and inner neck reuse v = 1.
Mesh vase_mesh(const engine::VaseSpec& vase, const VaseMeshOptions& options = {});

// Vase frame to scene frame: the base centre, turned by the turntable angle
// (> 0 turns +x toward +z, as the scene defines it).
glm::mat4 vase_model_matrix(const engine::VaseSpec& vase, double turntable_angle_rad);
glm::mat4 vase_model_matrix(const glm::dvec3& base_center_m, double turntable_angle_rad);

// The turntable under the vase: a low disc in the vase frame.
Mesh turntable_mesh(const engine::VaseSpec& vase);

}  // namespace heritage::render
