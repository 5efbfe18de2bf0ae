#include "engine/render/material_shading.hpp"

#include <algorithm>
#include <cmath>

namespace heritage::render {

ShadingModel model_of(const MaterialShading& shading) {
  if (std::holds_alternative<brdf::CookTorrance>(shading)) return ShadingModel::cook_torrance;
  if (std::holds_alternative<brdf::KajiyaKay>(shading)) return ShadingModel::kajiya_kay;
  return ShadingModel::blinn_phong;
}

namespace {

float shininess_from_roughness(float perceptual_roughness) {
  const float r = std::max(perceptual_roughness, brdf::kMinPerceptualRoughness);
  const float alpha = r * r;
  return std::max(1.0f, 2.0f / (alpha * alpha) - 2.0f);
}

float roughness_from_shininess(float s) {
  const float alpha = std::sqrt(2.0f / (std::max(s, 1.0f) + 2.0f));
  return std::clamp(std::sqrt(alpha), brdf::kMinPerceptualRoughness, 1.0f);
}

struct Common {
  glm::vec3 color;
  glm::vec3 specular;
  float k_a, k_d, k_s, shininess;
};

Common common_of(const MaterialShading& s) {
  if (const auto* ct = std::get_if<brdf::CookTorrance>(&s)) {
    // A glaze's highlight is white with strength near f0 at normal incidence,
    // scaled up because Blinn-Phong has no Fresnel rise.
    const float ks = std::clamp(4.0f * std::max({ct->f0.r, ct->f0.g, ct->f0.b}), 0.05f, 1.0f);
    return {ct->albedo, glm::vec3(1.0f), ct->k_a, 0.9f, ks, shininess_from_roughness(ct->perceptual_roughness)};
  }
  if (const auto* kk = std::get_if<brdf::KajiyaKay>(&s))
    return {kk->color, kk->specular_color, kk->k_a, kk->k_d, kk->k_s, kk->p};
  const auto& bp = std::get<brdf::BlinnPhong>(s);
  return {bp.color, bp.specular_color, bp.k_a, bp.k_d, bp.k_s, bp.shininess};
}

}  // namespace

MaterialShading convert_shading(const MaterialShading& shading, ShadingModel target) {
  if (model_of(shading) == target) return shading;
  const Common c = common_of(shading);
  switch (target) {
    case ShadingModel::cook_torrance: {
      brdf::CookTorrance ct;
      ct.albedo = c.color;
      ct.f0 = glm::vec3(0.04f);
      ct.k_a = c.k_a;
      ct.perceptual_roughness = roughness_from_shininess(c.shininess);
      return ct;
    }
    case ShadingModel::kajiya_kay: {
      brdf::KajiyaKay kk;
      kk.color = c.color;
      kk.specular_color = c.specular;
      kk.k_a = c.k_a;
      kk.k_d = c.k_d;
      kk.k_s = c.k_s;
      kk.p = c.shininess;
      return kk;
    }
    case ShadingModel::blinn_phong: break;
  }
  brdf::BlinnPhong bp;
  bp.color = c.color;
  bp.specular_color = c.specular;
  bp.k_a = c.k_a;
  bp.k_d = c.k_d;
  bp.k_s = c.k_s;
  bp.shininess = c.shininess;
  return bp;
}

void set_material_uniforms(const ShaderProgram& program, const MaterialShading& shading, const LightSetup& light) {
  CHECK(model_of(program.variant()) == model_of(shading));
  if (const auto* ct = std::get_if<brdf::CookTorrance>(&shading)) {
    program.set("u_ct_f0", ct->f0);
    program.set("u_ct_ka", ct->k_a);
    if (program.variant().has(ShaderVariant::kGlazeMap)) {
      // Folded per pixel, under the glaze's coverage.
      program.set("u_ct_albedo", ct->albedo);
      program.set("u_ct_roughness", ct->perceptual_roughness);
    } else {
      const brdf::CookTorranceTerms terms = brdf::cook_torrance_terms(*ct, light.color, light.env_sky, light.env_ground);
      program.set("u_ct_diffuse", terms.diffuse);
      program.set("u_ct_specular", terms.specular);
      program.set("u_ct_env_ground", terms.env_ground);
      program.set("u_ct_env_slope", terms.env_slope);
      program.set("u_ct_alpha", terms.alpha);
    }
  } else if (const auto* kk = std::get_if<brdf::KajiyaKay>(&shading)) {
    const brdf::KajiyaKayTerms terms = brdf::kajiya_kay_terms(*kk, light.color);
    program.set("u_kk_ambient", terms.ambient);
    program.set("u_kk_diffuse", terms.diffuse);
    program.set("u_kk_specular", terms.specular);
    program.set("u_kk_half_p", terms.half_p);
  } else {
    const auto& bp = std::get<brdf::BlinnPhong>(shading);
    program.set("u_bp_ka", bp.k_a);
    program.set("u_bp_kd", bp.k_d);
    if (program.variant().has(ShaderVariant::kGlazeMap)) {
      // Folded per pixel, under the glaze's coverage.
      program.set("u_bp_color", bp.color);
      program.set("u_bp_specular_color", bp.specular_color);
      program.set("u_bp_ks", bp.k_s);
      program.set("u_bp_shininess", bp.shininess);
    } else {
      const brdf::BlinnPhongTerms terms = brdf::blinn_phong_terms(bp, light.color);
      program.set("u_bp_diffuse", terms.diffuse);
      program.set("u_bp_specular", terms.specular);
      program.set("u_bp_shininess", terms.shininess);
    }
  }
}

namespace {
constexpr float kMaxGlazeShininess = 1000.0f;
}

brdf::GlazeLayer glaze_layer_from(const brdf::CookTorrance& glaze_material, float full_thickness_m) {
  brdf::GlazeLayer g;
  g.color = glaze_material.albedo;
  g.f0 = glaze_material.f0;
  g.perceptual_roughness = glaze_material.perceptual_roughness;
  const auto bp = std::get<brdf::BlinnPhong>(convert_shading(glaze_material, ShadingModel::blinn_phong));
  g.k_s = bp.k_s;
  // A glossy glaze maps to s in the tens of thousands (r = 0.08: 4.9e4).
  // Beyond ~1000 the lobe is under a pixel at viewing distance anyway, and
  // fp32 pow(n.h, s) loses accuracy in proportion to s (llvmpipe: 4e-4 at
  // 4.9e4), so the ablation twin stops there.
  g.shininess = std::min(bp.shininess, kMaxGlazeShininess);
  g.full_thickness_m = full_thickness_m;
  return g;
}

void set_glaze_uniforms(const ShaderProgram& program, const brdf::GlazeLayer& glaze) {
  CHECK(program.variant().has(ShaderVariant::kGlazeMap));
  program.set("u_glaze_color", glaze.color);
  program.set("u_glaze_log2_transmittance", brdf::glaze_log2_transmittance(glaze));
  program.set("u_glaze_inv_full_thickness_per_m", brdf::inv_full_thickness_per_m(glaze));
  if (model_of(program.variant()) == ShadingModel::cook_torrance) {
    program.set("u_glaze_f0", glaze.f0);
    program.set("u_glaze_roughness", glaze.perceptual_roughness);
  } else {
    program.set("u_glaze_ks", glaze.k_s);
    program.set("u_glaze_shininess", glaze.shininess);
  }
}

void set_light_uniforms(const ShaderProgram& program, const LightSetup& light) {
  program.set("u_light_direction_world", light.direction_world);
  program.set("u_light_color", light.color);
  program.set("u_env_sky", light.env_sky);
  program.set("u_env_ground", light.env_ground);
}

}  // namespace heritage::render
