// A material's shading parameters as a closed set (std::variant over the
// three models of brdf_reference.hpp), how they are handed to a compiled
// program's uniforms, and how one model's parameters are carried over to
// another when `heritage render --shader` overrides a scene's choice.
#pragma once

#include <variant>

#include "engine/render/brdf_reference.hpp"
#include "engine/render/shader_program.hpp"
#include "engine/render/shader_variant.hpp"

namespace heritage::render {

using MaterialShading = std::variant<brdf::CookTorrance, brdf::KajiyaKay, brdf::BlinnPhong>;

ShadingModel model_of(const MaterialShading& shading);

// The same material seen through another model. Colours carry over; the
// highlight sharpness maps by the usual Blinn-Phong/GGX equivalence
// s = 2 / alpha^2 - 2 (and p = s for Kajiya-Kay). Identity when the model
// already matches.
MaterialShading convert_shading(const MaterialShading& shading, ShadingModel target);

// One directional light and the environment the glazes mirror. Every model's
// ambient is its material's k_a times this light's colour.
struct LightSetup {
  glm::vec3 direction_world{0.0f, 0.0f, 1.0f};  // unit, towards the light
  glm::vec3 color{1.0f};                        // linear RGB radiance scale
  glm::vec3 env_sky{0.0f};                      // linear RGB, reflected by glazes from above
  glm::vec3 env_ground{0.0f};                   // linear RGB, reflected from below
};

// A glaze layer from the glaze material's Cook-Torrance parameters and the
// task's target thickness (a full layer); the Blinn-Phong twin's highlight
// maps from it as convert_shading() does.
brdf::GlazeLayer glaze_layer_from(const brdf::CookTorrance& glaze_material, float full_thickness_m);

// Sets the u_glaze_* uniforms of a GLAZE_MAP program (Cook-Torrance or Blinn-Phong).
void set_glaze_uniforms(const ShaderProgram& program, const brdf::GlazeLayer& glaze);

// Sets the u_ct_*/u_kk_*/u_bp_* uniforms; CHECKs that the program's model
// matches. Each model's uniforms fold in the light's colour (and
// Cook-Torrance's the environment): brdf::kajiya_kay_terms, and without a
// glaze map brdf::cook_torrance_terms and brdf::blinn_phong_terms. They must
// be set again when the light changes.
void set_material_uniforms(const ShaderProgram& program, const MaterialShading& shading, const LightSetup& light);
void set_light_uniforms(const ShaderProgram& program, const LightSetup& light);

}  // namespace heritage::render
