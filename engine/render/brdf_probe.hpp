// The probe pass: evaluates one shading model on the GPU for per-pixel input
// vectors (n, v, l, geometric tangent, thread-map code and shade) and reads
// the result back, so GPU output can be compared pixel by pixel with
// brdf_reference.hpp. A test and benchmark instrument, not a scene renderer.
#pragma once

#include <glm/glm.hpp>

#include <vector>

#include "common/result.hpp"
#include "engine/render/material_shading.hpp"
#include "engine/render/shader_program.hpp"

namespace heritage::render {

struct ProbeInput {
  glm::vec3 n{0.0f, 0.0f, 1.0f};
  glm::vec3 v{0.0f, 0.0f, 1.0f};
  glm::vec3 l{0.0f, 0.0f, 1.0f};
  glm::vec3 tangent{1.0f, 0.0f, 0.0f};  // geometric tangent (Kajiya-Kay)
  glm::vec2 code{1.0f, 0.0f};           // thread-map code (cos 2t, sin 2t)
  float shade = 1.0f;                   // thread shade / albedo scale
  float glaze_thickness_m = 0.0f;       // [m] read only with a glaze layer
};

// Renders inputs (laid out width_px per row) through the probe variant of the
// shading's model. linear_output: RGBA32F and the linear radiance; otherwise
// RGBA8 holding sRGB codes scaled to [0, 1]. With a glaze layer (Cook-Torrance
// and Blinn-Phong only) the glaze variant applies it at each input's
// thickness. Returns RGB per input.
common::Result<std::vector<glm::vec3>> run_probe(ShaderCache& cache, const MaterialShading& shading,
                                                 const LightSetup& light, const std::vector<ProbeInput>& inputs,
                                                 int width_px, bool linear_output,
                                                 const brdf::GlazeLayer* glaze = nullptr);

// The CPU reference for one probe input, term by term as probe.frag.glsl does.
glm::vec3 reference_probe(const MaterialShading& shading, const LightSetup& light, const ProbeInput& input,
                          const brdf::GlazeLayer* glaze = nullptr);

}  // namespace heritage::render
