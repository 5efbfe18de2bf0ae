// Cook-Torrance, Eq. (1): f_s = D F G / (4 (n.l)(n.v)) with GGX D, the
// height-correlated Smith visibility V = G / (4 (n.l)(n.v)) and Schlick F,
// over a Lambertian body seen through the glaze (weighted by 1 - F).
// Mirrored term by term in brdf_reference.hpp.

#ifdef GLAZE_MAP
// Under a glaze the parameters vary per pixel, so the terms are folded per
// pixel from the raw material and lighting.glsl's light and environment.
uniform vec3 u_ct_albedo;        // linear RGB body colour (times the albedo map)
uniform vec3 u_ct_f0;            // reflectance at normal incidence; 0.04 for a glaze
uniform float u_ct_roughness;    // perceptual roughness r; alpha = r^2
uniform float u_ct_ka;           // ambient share of the light colour
uniform vec3 u_glaze_f0;          // a full glaze layer's f0
uniform float u_glaze_roughness;  // a full glaze layer's perceptual roughness
#else
// Everything that depends only on the material, the light and the
// environment is folded on the CPU (brdf::cook_torrance_terms), so a pixel
// reads only what it needs and computes nothing twice. (llvmpipe, the CI's
// rasterizer, fetches each uniform component a fragment reads with a
// bounds-checked gather, 8 scalar loads per 8 pixels: on the silk patch each
// component cost about 1 % of the frame.)
uniform vec3 u_ct_diffuse;     // light colour x albedo
uniform float u_ct_ka;         // ambient share of the light colour
uniform vec3 u_ct_specular;    // light colour
uniform vec3 u_ct_f0;          // reflectance at normal incidence
uniform vec3 u_ct_env_ground;  // environment below the horizon x the mirror weight 1 - min(r, 1)
uniform vec3 u_ct_env_slope;   // (sky - ground) x the same weight
uniform float u_ct_alpha;      // r^2, r floored at MIN_PERCEPTUAL_ROUGHNESS
#endif

// Eq. (1)'s per-material and per-light constants (brdf::CookTorranceTerms).
struct CookTorranceTerms {
  vec3 diffuse;     // light colour x albedo: the Lambertian lobe (times (1 - F) n.l) and ambient (times k_a)
  float k_a;
  vec3 specular;    // light colour: the GGX lobe's scale (times pi D V F n.l)
  vec3 f0;
  vec3 env_ground;  // the environment below the horizon, times the mirror's weight
  vec3 env_slope;   // (sky - ground), times the same weight
  float alpha;      // GGX alpha = r^2
};

// brdf::cook_torrance_terms: the roughness floor, alpha, and the mirror
// weight with which roughness blurs the environment's reflection away.
CookTorranceTerms cook_torrance_terms(vec3 albedo, vec3 f0, float roughness, float k_a, vec3 light_color,
                                      vec3 env_sky, vec3 env_ground) {
  float r = max(roughness, MIN_PERCEPTUAL_ROUGHNESS);
  float mirror = 1.0 - min(r, 1.0);
  return CookTorranceTerms(light_color * albedo, k_a, light_color, f0, env_ground * mirror,
                           (env_sky - env_ground) * mirror, r * r);
}

#ifdef GLAZE_MAP
// The body under coverage g of the glaze (brdf::glazed, brdf::glazed_albedo).
void glaze_cook_torrance(float coverage, inout vec3 albedo, inout vec3 f0, inout float roughness) {
  albedo = mix(albedo, u_glaze_color, glaze_hiding(coverage));
  f0 = mix(f0, u_glaze_f0, coverage);
  roughness = mix(roughness, u_glaze_roughness, coverage);
}
#endif

float ggx_distribution(float alpha, float n_dot_h, vec3 n, vec3 h) {
  // 1 - (n.h)^2 as |n x h|^2: the subtraction cancels near the highlight in
  // fp32. That identity holds for the unclamped n.h only: where n.h was
  // clamped up to 0 (h below the horizon) sin^2 must be 1, else D blows up.
  vec3 n_cross_h = cross(n, h);
  float sin2 = n_dot_h > 0.0 ? dot(n_cross_h, n_cross_h) : 1.0;
  float a = n_dot_h * alpha;
  float k = alpha / (sin2 + a * a);
  return k * k * (1.0 / PI);
}

float smith_ggx_correlated_visibility(float alpha, float n_dot_v, float n_dot_l) {
  float a2 = alpha * alpha;
  float ggx_v = n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2);
  float ggx_l = n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2);
  return 0.5 / (ggx_v + ggx_l);
}

vec3 schlick_fresnel(vec3 f0, float v_dot_h) {
  return f0 + (vec3(1.0) - f0) * pow5(1.0 - v_dot_h);
}

// Reflected radiance for a directional light, an ambient fill and the
// environment's Fresnel-weighted mirror image (a two-tone room, sky above
// and floor below, +y up: what makes a dielectric read as glassy where a
// single light's highlight is only a few pixels). n, v, l are unit vectors
// (l towards the light); albedo_scale multiplies the body colour folded into
// k (the albedo map). The light colour is the radiance a white Lambertian
// surface facing the light reflects (irradiance / pi), the scale Eq. (2) and
// Blinn-Phong use too, hence the factor pi on the specular BRDF.
vec3 shade_cook_torrance(vec3 n, vec3 v, vec3 l, CookTorranceTerms k, vec3 albedo_scale) {
  float n_dot_l_raw = dot(n, l);  // no early-out: see brdf_kajiya_kay.glsl
  vec3 h = safe_normalize(l + v, n);  // l = -v has no half vector
  float n_dot_v_raw = dot(n, v);
  // |n.v| keeps back-facing interpolated normals from zeroing the lobe; the
  // offset keeps V finite at grazing view.
  float n_dot_v = abs(n_dot_v_raw) + MIN_N_DOT_V;
  // Clamp: rounding can put these a hair outside [0, 1], and below the
  // horizon they must contribute nothing.
  float n_dot_l = saturate(n_dot_l_raw);
  float n_dot_h = saturate(dot(n, h));
  float v_dot_h = saturate(dot(v, h));
  float d = ggx_distribution(k.alpha, n_dot_h, n, h);
  float vis = smith_ggx_correlated_visibility(k.alpha, n_dot_v, n_dot_l);
  vec3 f = schlick_fresnel(k.f0, v_dot_h);
  vec3 reflection = schlick_fresnel(k.f0, saturate(n_dot_v_raw)) *
                    (k.env_ground + k.env_slope * saturate(0.5 + reflect(-v, n).y));
  return k.diffuse * albedo_scale * ((vec3(1.0) - f) * n_dot_l + k.k_a) + k.specular * (PI * d * vis * n_dot_l) * f +
         reflection;
}

// The material's own terms, under coverage `glaze` of the glaze layer in a
// GLAZE_MAP variant, shaded: what the surface and probe passes call. albedo:
// the albedo map's colour (times the thread shade).
vec3 shade_cook_torrance_material(vec3 n, vec3 v, vec3 l, vec3 albedo, float glaze) {
#ifdef GLAZE_MAP
  vec3 body = u_ct_albedo * albedo;
  vec3 f0 = u_ct_f0;
  float roughness = u_ct_roughness;
  glaze_cook_torrance(glaze, body, f0, roughness);
  return shade_cook_torrance(
      n, v, l, cook_torrance_terms(body, f0, roughness, u_ct_ka, u_light_color, u_env_sky, u_env_ground), vec3(1.0));
#else
  CookTorranceTerms k = CookTorranceTerms(u_ct_diffuse, u_ct_ka, u_ct_specular, u_ct_f0, u_ct_env_ground,
                                          u_ct_env_slope, u_ct_alpha);
  return shade_cook_torrance(n, v, l, k, albedo);
#endif
}
