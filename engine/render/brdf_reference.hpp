// The three shading models of engine/render/shaders/ as pure C++ functions on
// GLM float types: Cook-Torrance (Eq. 1), Kajiya-Kay (Eq. 2) and the
// Blinn-Phong baseline. Each function mirrors its GLSL namesake term by term,
// guards included, so tests can use these as the reference for GPU readback.
// They are not an offline renderer and carry no state.
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace heritage::render::brdf {

inline constexpr float kPi = 3.14159265358979f;
inline constexpr float kMinPerceptualRoughness = 0.045f;  // lighting.glsl MIN_PERCEPTUAL_ROUGHNESS
inline constexpr float kMinNDotV = 1e-5f;                 // lighting.glsl MIN_N_DOT_V
inline constexpr float kMinLengthSq = 1e-12f;             // lighting.glsl MIN_LENGTH_SQ
inline constexpr float kTerminatorWidth = 0.1f;           // lighting.glsl TERMINATOR_WIDTH
inline constexpr float kMinPowBase = 1e-30f;              // lighting.glsl MIN_POW_BASE
inline constexpr float kThreadDirFallback = 1e-6f;        // lighting.glsl THREAD_DIR_FALLBACK

struct CookTorrance {
  glm::vec3 albedo{0.8f};       // linear RGB body colour
  glm::vec3 f0{0.04f};          // reflectance at normal incidence (glaze: 0.04)
  float perceptual_roughness = 0.2f;  // r; alpha = r^2
  // Ambient fill as a share of the light colour, on the body colour: the
  // rule Kajiya-Kay's and Blinn-Phong's k_a follow, so the ablation compares
  // BRDFs under the same light and the same ambient.
  float k_a = 0.09f;
};

struct KajiyaKay {
  glm::vec3 color{0.6f, 0.1f, 0.1f};  // linear RGB thread colour
  glm::vec3 specular_color{1.0f};     // linear RGB highlight tint
  float k_a = 0.05f;
  float k_d = 0.6f;
  float k_s = 0.4f;
  float p = 60.0f;  // specular exponent
};

struct BlinnPhong {
  glm::vec3 color{0.6f, 0.1f, 0.1f};
  glm::vec3 specular_color{1.0f};
  float k_a = 0.05f;
  float k_d = 0.6f;
  float k_s = 0.4f;
  float shininess = 60.0f;
};

// The wet glaze layer over a body, blended in by its coverage g in [0, 1]
// (thickness over the full layer's thickness, saturated). The colour follows
// Beer-Lambert: a layer g full layers thick lets (1 - opacity)^g of the body
// colour through and shows its own colour in the rest, so a pigmented glaze
// reads clearly well before the target thickness (half a layer of opacity
// 0.9 already hides 68 % of the body), while thin strokes still let the
// blue-and-white pattern show through. Its top surface brings its own
// Fresnel f0 and roughness (Cook-Torrance) or highlight (the Blinn-Phong
// twin), blended by g (the share of the texel the film covers). Mirrored in
// the shaders' GLAZE_MAP blocks.
struct GlazeLayer {
  glm::vec3 color{0.05f, 0.09f, 0.45f};  // linear RGB of a full layer
  float opacity = 0.9f;                  // fraction of the body colour a full layer hides (in [0, 1])
  glm::vec3 f0{0.05f};                   // Cook-Torrance: a full layer's normal-incidence reflectance
  float perceptual_roughness = 0.08f;    // Cook-Torrance: a full layer's roughness
  float k_s = 0.2f;                      // Blinn-Phong twin: a full layer's highlight strength
  float shininess = 600.0f;              // Blinn-Phong twin: a full layer's exponent
  float full_thickness_m = 1e-4f;        // [m] thickness at which the coverage reaches 1
};

inline float saturate(float x) { return std::clamp(x, 0.0f, 1.0f); }

// sin from cos, guarded: rounding can leave |c| a hair above 1, where the
// unguarded sqrt is NaN. (The shaders take Eq. 2 sqrt-free instead; this
// serves the textbook form kajiya_kay_intensity and the CPU-side makers.)
inline float sin_from_cos(float c) { return std::sqrt(std::max(0.0f, 1.0f - c * c)); }

inline glm::vec3 safe_normalize(const glm::vec3& v, const glm::vec3& fallback) {
  const float len_sq = glm::dot(v, v);
  return len_sq > kMinLengthSq ? v * (1.0f / std::sqrt(len_sq)) : fallback;
}

inline glm::vec3 any_orthogonal(const glm::vec3& n) {
  const float s = n.z >= 0.0f ? 1.0f : -1.0f;
  const float a = -1.0f / (s + n.z);
  const float b = n.x * n.y * a;
  return {1.0f + s * n.x * n.x * a, s * b, -s * n.x};
}

inline float pow5(float x) {
  const float x2 = x * x;
  return x2 * x2 * x;
}

inline float terminator(float n_dot_l_raw) { return saturate(n_dot_l_raw / kTerminatorWidth); }

// Not unit length (shade_kajiya_kay divides by it); a cancelled code gives
// about (kThreadDirFallback, 0), the frame's tangent. See lighting.glsl.
inline glm::vec2 decode_thread_tangent(const glm::vec2& code) {
  const float len = std::sqrt(glm::dot(code, code));
  return code.x >= 0.0f ? glm::vec2(len + code.x + kThreadDirFallback, code.y) : glm::vec2(code.y, len - code.x);
}

// The inverse of decode_thread_tangent for a thread at angle theta [rad] in uv.
inline glm::vec2 encode_thread_tangent(float theta_rad) {
  return {std::cos(2.0f * theta_rad), std::sin(2.0f * theta_rad)};
}

// The thread frame's tangent (its bitangent is n x it); not normalized.
inline glm::vec3 thread_frame_tangent(const glm::vec3& n, const glm::vec3& geometric_tangent) {
  const glm::vec3 tg = geometric_tangent - n * glm::dot(n, geometric_tangent);
  return glm::dot(tg, tg) <= kMinLengthSq ? any_orthogonal(n) : tg;
}

// Not unit length (shade_kajiya_kay divides by |t|^2); see lighting.glsl.
inline glm::vec3 thread_tangent_in_frame(const glm::vec3& n, const glm::vec3& tg, const glm::vec2& tangent_space_dir) {
  return tangent_space_dir.x * tg + tangent_space_dir.y * glm::cross(n, tg);
}

inline glm::vec3 thread_tangent(const glm::vec3& n, const glm::vec3& geometric_tangent,
                                const glm::vec2& tangent_space_dir) {
  return thread_tangent_in_frame(n, thread_frame_tangent(n, geometric_tangent), tangent_space_dir);
}

inline float srgb_encode_channel(float c) {
  c = saturate(c);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

inline glm::vec3 srgb_encode(const glm::vec3& linear) {
  return {srgb_encode_channel(linear.r), srgb_encode_channel(linear.g), srgb_encode_channel(linear.b)};
}

inline float srgb_decode_channel(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// --- The glaze layer ------------------------------------------------------

// Coverage in [0, 1] from a thickness [m]; inv_full_thickness_per_m is the
// reciprocal of GlazeLayer::full_thickness_m, computed once on the CPU.
inline float glaze_coverage(float thickness_m, float inv_full_thickness_per_m) {
  return saturate(thickness_m * inv_full_thickness_per_m);
}

inline float inv_full_thickness_per_m(const GlazeLayer& g) { return 1.0f / std::max(g.full_thickness_m, 1e-12f); }

// log2 of the fraction of the body colour a full layer lets through,
// computed once on the CPU (the shaders' u_glaze_log2_transmittance); the
// floor keeps an opacity of 1 finite.
inline float glaze_log2_transmittance(const GlazeLayer& g) {
  return std::log2(std::max(1.0f - g.opacity, 1e-6f));
}

// The fraction of the body colour coverage g hides: 1 - (1 - opacity)^g.
inline float glaze_hiding(float coverage, float log2_transmittance) {
  return 1.0f - std::exp2(coverage * log2_transmittance);
}

// The body colour seen through coverage g of the layer.
inline glm::vec3 glazed_albedo(const glm::vec3& albedo, const GlazeLayer& glaze, float coverage) {
  return glm::mix(albedo, glaze.color, glaze_hiding(coverage, glaze_log2_transmittance(glaze)));
}

// --- Cook-Torrance, Eq. (1) -------------------------------------------------

inline float ggx_distribution(float alpha, float n_dot_h, const glm::vec3& n, const glm::vec3& h) {
  const glm::vec3 n_cross_h = glm::cross(n, h);
  const float sin2 = n_dot_h > 0.0f ? glm::dot(n_cross_h, n_cross_h) : 1.0f;
  const float a = n_dot_h * alpha;
  const float k = alpha / (sin2 + a * a);
  return k * k * (1.0f / kPi);
}

// The textbook form alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2), for integrals
// over n.h alone (equal to ggx_distribution for unit n and h).
inline double ggx_distribution_cos(double alpha, double n_dot_h) {
  const double a2 = alpha * alpha;
  const double d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
  return a2 / (3.14159265358979323846 * d * d);
}

inline float smith_ggx_correlated_visibility(float alpha, float n_dot_v, float n_dot_l) {
  const float a2 = alpha * alpha;
  const float ggx_v = n_dot_l * std::sqrt(n_dot_v * n_dot_v * (1.0f - a2) + a2);
  const float ggx_l = n_dot_v * std::sqrt(n_dot_l * n_dot_l * (1.0f - a2) + a2);
  return 0.5f / (ggx_v + ggx_l);
}

// Smith's separable masking G1 for GGX (the furnace test's G1(v)).
inline double smith_ggx_g1(double alpha, double n_dot_v) {
  const double a2 = alpha * alpha;
  return 2.0 * n_dot_v / (n_dot_v + std::sqrt(a2 + (1.0 - a2) * n_dot_v * n_dot_v));
}

inline glm::vec3 schlick_fresnel(const glm::vec3& f0, float v_dot_h) {
  return f0 + (glm::vec3(1.0f) - f0) * pow5(1.0f - v_dot_h);
}

// Eq. (1)'s constants for one material under one light, folded once on the
// CPU (the shader's u_ct_* uniforms; a GLAZE_MAP variant folds them per pixel
// with the same function): what a pixel needs and no more. The environment's
// two colours carry the mirror's weight 1 - min(r, 1), with which roughness
// blurs the reflection away (see shade_cook_torrance).
struct CookTorranceTerms {
  glm::vec3 diffuse;     // light colour x albedo: the Lambertian lobe (times (1 - F) n.l) and ambient (times k_a)
  float k_a;
  glm::vec3 specular;    // light colour: the GGX lobe's scale (times pi D V F n.l)
  glm::vec3 f0;
  glm::vec3 env_ground;  // the environment below the horizon, times the mirror's weight
  glm::vec3 env_slope;   // (sky - ground), times the same weight
  float alpha;           // GGX alpha = r^2, r floored at kMinPerceptualRoughness
};

inline CookTorranceTerms cook_torrance_terms(const glm::vec3& albedo, const glm::vec3& f0, float perceptual_roughness,
                                             float k_a, const glm::vec3& light_color, const glm::vec3& env_sky,
                                             const glm::vec3& env_ground) {
  const float r = std::max(perceptual_roughness, kMinPerceptualRoughness);
  const float mirror = 1.0f - std::min(r, 1.0f);
  return {light_color * albedo, k_a, light_color, f0, env_ground * mirror, (env_sky - env_ground) * mirror, r * r};
}

inline CookTorranceTerms cook_torrance_terms(const CookTorrance& m, const glm::vec3& light_color,
                                             const glm::vec3& env_sky, const glm::vec3& env_ground) {
  return cook_torrance_terms(m.albedo, m.f0, m.perceptual_roughness, m.k_a, light_color, env_sky, env_ground);
}

// albedo_scale multiplies the body colour folded into k (the albedo map);
// n, v, l are unit vectors, l towards the light.
inline glm::vec3 shade_cook_torrance(const glm::vec3& n, const glm::vec3& v, const glm::vec3& l,
                                     const CookTorranceTerms& k, const glm::vec3& albedo_scale) {
  const float n_dot_l_raw = glm::dot(n, l);
  const glm::vec3 h = safe_normalize(l + v, n);
  const float n_dot_v_raw = glm::dot(n, v);
  const float n_dot_v = std::abs(n_dot_v_raw) + kMinNDotV;
  const float n_dot_l = saturate(n_dot_l_raw);
  const float n_dot_h = saturate(glm::dot(n, h));
  const float v_dot_h = saturate(glm::dot(v, h));
  const float d = ggx_distribution(k.alpha, n_dot_h, n, h);
  const float vis = smith_ggx_correlated_visibility(k.alpha, n_dot_v, n_dot_l);
  const glm::vec3 f = schlick_fresnel(k.f0, v_dot_h);
  const glm::vec3 reflection = schlick_fresnel(k.f0, saturate(n_dot_v_raw)) *
                               (k.env_ground + k.env_slope * saturate(0.5f + glm::reflect(-v, n).y));
  return k.diffuse * albedo_scale * ((glm::vec3(1.0f) - f) * n_dot_l + k.k_a) +
         k.specular * (kPi * d * vis * n_dot_l) * f + reflection;
}

// light_color: the radiance a white Lambertian surface facing the light
// reflects; albedo: the body colour (the material's times any map).
inline glm::vec3 shade_cook_torrance(const glm::vec3& n, const glm::vec3& v, const glm::vec3& l,
                                     const CookTorrance& m, const glm::vec3& albedo,
                                     const glm::vec3& light_color, const glm::vec3& env_sky = glm::vec3(0.0f),
                                     const glm::vec3& env_ground = glm::vec3(0.0f)) {
  CookTorrance body = m;
  body.albedo = albedo;
  return shade_cook_torrance(n, v, l, cook_torrance_terms(body, light_color, env_sky, env_ground), glm::vec3(1.0f));
}

// The Cook-Torrance parameters under coverage g of the glaze (the albedo goes
// through glazed_albedo separately, as the shader does).
inline CookTorrance glazed(const CookTorrance& body, const GlazeLayer& glaze, float coverage) {
  CookTorrance m = body;
  m.f0 = glm::mix(body.f0, glaze.f0, coverage);
  m.perceptual_roughness = glm::mix(body.perceptual_roughness, glaze.perceptual_roughness, coverage);
  return m;
}

// An upper bound on shade_cook_torrance over all unit n, v, l: D <= 1/(pi alpha^2),
// V n.l <= 0.5/alpha (the sqrt is >= alpha), F <= 1, plus diffuse, ambient
// and the environment's mirror image (light_max: the light's radiance scale).
inline float cook_torrance_bound(const CookTorrance& m, float albedo_max, float light_max,
                                 float environment_max = 0.0f) {
  const float r = std::max(m.perceptual_roughness, kMinPerceptualRoughness);
  const float alpha = r * r;
  const float spec = (1.0f / (kPi * alpha * alpha)) * (0.5f / alpha);
  return (albedo_max * (1.0f + m.k_a) + kPi * spec) * light_max + environment_max;
}

// --- Kajiya-Kay, Eq. (2) ----------------------------------------------------

// Eq. (2)'s constants for one material under one light, folded once on the
// CPU (the shader's u_kk_* uniforms): the light colour times the thread
// colour times k_a and k_d, times the highlight tint times k_s, and the
// sqrt-free specular exponent p/2 (p floored at 1).
struct KajiyaKayTerms {
  glm::vec3 ambient;
  glm::vec3 diffuse;
  glm::vec3 specular;
  float half_p;
};

inline KajiyaKayTerms kajiya_kay_terms(const KajiyaKay& m, const glm::vec3& light_color) {
  return {light_color * m.color * m.k_a, light_color * m.color * m.k_d, light_color * m.specular_color * m.k_s,
          0.5f * std::max(m.p, 1.0f)};
}

// t: the thread tangent at any length (unit, or as thread_tangent gives it);
// (T.L)^2 and (T.H)^2 are taken sqrt-free, x^(p/2) as exp2 (see the GLSL).
inline glm::vec3 shade_kajiya_kay(const glm::vec3& n, const glm::vec3& v, const glm::vec3& l, const glm::vec3& t,
                                  const KajiyaKayTerms& k, float thread_shade) {
  const float n_dot_l = glm::dot(n, l);
  const glm::vec3 h = l + v;
  const float h_len_sq = std::max(glm::dot(h, h), kMinLengthSq);
  const float inv_t_h_len_sq = 1.0f / (std::max(glm::dot(t, t), kMinLengthSq) * h_len_sq);
  const float t_dot_l = glm::dot(t, l);
  const float t_dot_h = glm::dot(t, h);
  const float sin2_t_l = std::max(0.0f, 1.0f - t_dot_l * t_dot_l * (h_len_sq * inv_t_h_len_sq));
  const float sin2_t_h = std::max(kMinPowBase, 1.0f - t_dot_h * t_dot_h * inv_t_h_len_sq);
  const float diffuse = std::sqrt(sin2_t_l);
  const float specular = std::exp2(k.half_p * std::log2(sin2_t_h));
  const float facing = terminator(n_dot_l);
  return thread_shade * (k.ambient + facing * (k.diffuse * diffuse + k.specular * specular));
}

inline glm::vec3 shade_kajiya_kay(const glm::vec3& n, const glm::vec3& v, const glm::vec3& l, const glm::vec3& t,
                                  const KajiyaKay& m, float thread_shade, const glm::vec3& light_color) {
  return shade_kajiya_kay(n, v, l, t, kajiya_kay_terms(m, light_color), thread_shade);
}

// The intensity of Eq. (2) alone, for unit T, L, H: no guards beyond the sqrt.
inline float kajiya_kay_intensity(float k_a, float k_d, float k_s, float p, float t_dot_l, float t_dot_h) {
  return k_a + k_d * sin_from_cos(t_dot_l) + k_s * std::pow(sin_from_cos(t_dot_h), p);
}

// --- Blinn-Phong (ablation baseline) ----------------------------------------

// The constants folded once on the CPU (the shader's u_bp_* uniforms; a
// GLAZE_MAP variant folds them per pixel with the same function).
struct BlinnPhongTerms {
  glm::vec3 diffuse;   // light colour x colour: ambient (times k_a) and diffuse (times k_d n.l)
  float k_a;
  float k_d;
  glm::vec3 specular;  // light colour x highlight colour x k_s
  float shininess;     // s floored at 1, so a zero base of pow() stays defined
};

inline BlinnPhongTerms blinn_phong_terms(const BlinnPhong& m, const glm::vec3& light_color) {
  return {light_color * m.color, m.k_a, m.k_d, light_color * m.specular_color * m.k_s, std::max(m.shininess, 1.0f)};
}

// albedo_scale multiplies the colour folded into k (the albedo map).
inline glm::vec3 shade_blinn_phong(const glm::vec3& n, const glm::vec3& v, const glm::vec3& l,
                                   const BlinnPhongTerms& k, const glm::vec3& albedo_scale) {
  const float n_dot_l_raw = glm::dot(n, l);
  const glm::vec3 h = safe_normalize(l + v, n);
  const float n_dot_l = saturate(n_dot_l_raw);
  const float n_dot_h = saturate(glm::dot(n, h));
  const float specular = std::pow(n_dot_h, k.shininess) * terminator(n_dot_l_raw);
  return k.diffuse * albedo_scale * (k.k_a + k.k_d * n_dot_l) + k.specular * specular;
}

inline glm::vec3 shade_blinn_phong(const glm::vec3& n, const glm::vec3& v, const glm::vec3& l, const BlinnPhong& m,
                                   const glm::vec3& albedo, const glm::vec3& light_color) {
  return shade_blinn_phong(n, v, l, blinn_phong_terms(m, light_color), albedo);
}

// The Blinn-Phong parameters under coverage g of the glaze for a texel of
// albedo `albedo`: the diffuse colour is the glazed body colour (and the
// albedo to pass to shade_blinn_phong becomes 1), the highlight blends.
inline BlinnPhong glazed(const BlinnPhong& body, const glm::vec3& albedo, const GlazeLayer& glaze, float coverage) {
  BlinnPhong m = body;
  m.color = glazed_albedo(body.color * albedo, glaze, coverage);
  m.k_s = glm::mix(body.k_s, glaze.k_s, coverage);
  m.shininess = glm::mix(body.shininess, glaze.shininess, coverage);
  return m;
}

}  // namespace heritage::render::brdf
