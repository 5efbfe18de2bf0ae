// Cook-Torrance, Eq. (1): f_s = D F G / (4 (n.l)(n.v)) with GGX D, the
// height-correlated Smith visibility V = G / (4 (n.l)(n.v)) and Schlick F,
// over a Lambertian body seen through the glaze (weighted by 1 - F).

uniform vec3 u_ct_albedo;        // linear RGB body colour (times the albedo map)
uniform vec3 u_ct_f0;            // reflectance at normal incidence; 0.04 for a glaze
uniform float u_ct_roughness;    // perceptual roughness r; alpha = r^2
#ifdef GLAZE_MAP
uniform vec3 u_glaze_f0;          // a full glaze layer's f0
uniform float u_glaze_roughness;  // a full glaze layer's perceptual roughness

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

// A two-tone room seen in direction r (sky above, floor below, +y up): the
// glaze's mirror image of its surroundings, which is what makes a dielectric
// read as glassy where a single light's highlight is only a few pixels.
vec3 environment(vec3 r, vec3 sky, vec3 ground) { return mix(ground, sky, saturate(0.5 + r.y)); }

// Reflected radiance for a directional light, an ambient term and the
// environment's Fresnel-weighted reflection (blurred away with roughness); n, v, l are
// unit vectors (l towards the light). light_color is the radiance a white
// Lambertian surface facing the light reflects (irradiance / pi), the scale
// Eq. (2) and Blinn-Phong use too, hence the factor pi on the BRDF.
vec3 shade_cook_torrance(vec3 n, vec3 v, vec3 l, vec3 albedo, vec3 f0, float roughness, vec3 light_color,
                         vec3 ambient, vec3 env_sky, vec3 env_ground) {
  float r = max(roughness, MIN_PERCEPTUAL_ROUGHNESS);
  // The environment's Fresnel-weighted mirror image, blurred away with roughness.
  vec3 reflection = schlick_fresnel(f0, saturate(dot(n, v))) * environment(reflect(-v, n), env_sky, env_ground) *
                    (1.0 - min(r, 1.0));
  float n_dot_l_raw = dot(n, l);  // no early-out: see brdf_kajiya_kay.glsl
  vec3 h = safe_normalize(l + v, n);  // l = -v has no half vector
  // |n.v| keeps back-facing interpolated normals from zeroing the lobe; the
  // offset keeps V finite at grazing view.
  float n_dot_v = abs(dot(n, v)) + MIN_N_DOT_V;
  // Clamp: rounding can put these a hair outside [0, 1], and below the
  // horizon they must contribute nothing.
  float n_dot_l = saturate(n_dot_l_raw);
  float n_dot_h = saturate(dot(n, h));
  float v_dot_h = saturate(dot(v, h));
  float alpha = r * r;
  float d = ggx_distribution(alpha, n_dot_h, n, h);
  float vis = smith_ggx_correlated_visibility(alpha, n_dot_v, n_dot_l);
  vec3 f = schlick_fresnel(f0, v_dot_h);
  vec3 specular = d * vis * f;
  vec3 diffuse = (vec3(1.0) - f) * albedo * (1.0 / PI);
  return (diffuse + specular) * (PI * light_color) * n_dot_l + ambient * albedo + reflection;
}

// The material's own parameters (u_ct_*), under coverage `glaze` of the glaze
// layer in a GLAZE_MAP variant, shaded: what the surface and probe passes call.
vec3 shade_cook_torrance_material(vec3 n, vec3 v, vec3 l, vec3 albedo, float glaze, vec3 light_color, vec3 ambient,
                                  vec3 env_sky, vec3 env_ground) {
  vec3 ct_albedo = u_ct_albedo * albedo;
  vec3 f0 = u_ct_f0;
  float roughness = u_ct_roughness;
#ifdef GLAZE_MAP
  glaze_cook_torrance(glaze, ct_albedo, f0, roughness);
#endif
  return shade_cook_torrance(n, v, l, ct_albedo, f0, roughness, light_color, ambient, env_sky, env_ground);
}
