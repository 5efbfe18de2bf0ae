// Blinn-Phong, the ablation baseline: I = k_a + k_d (n.l) + k_s (n.h)^s.
// It sees only the normal, so its highlight cannot follow the threads.
// Mirrored term by term in brdf_reference.hpp.

uniform float u_bp_ka;  // ambient coefficient
uniform float u_bp_kd;  // diffuse coefficient
#ifdef GLAZE_MAP
// Under a glaze the highlight varies per pixel, so the terms are folded per
// pixel from the raw material and lighting.glsl's light colour.
uniform vec3 u_bp_color;           // linear RGB diffuse and ambient colour (times the albedo map)
uniform vec3 u_bp_specular_color;  // linear RGB highlight colour
uniform float u_bp_ks;             // specular coefficient
uniform float u_bp_shininess;      // exponent s (> 0)
uniform float u_glaze_ks;         // a full glaze layer's highlight strength
uniform float u_glaze_shininess;  // a full glaze layer's exponent
#else
// Folded on the CPU (brdf::blinn_phong_terms), as the other two models are,
// so the baseline pays for no more uniforms than it needs.
uniform vec3 u_bp_diffuse;     // light colour x colour
uniform vec3 u_bp_specular;    // light colour x highlight colour x k_s
uniform float u_bp_shininess;  // exponent s, floored at 1
#endif

// The per-material and per-light constants (brdf::BlinnPhongTerms).
struct BlinnPhongTerms {
  vec3 diffuse;     // light colour x colour: ambient (times k_a) and diffuse (times k_d n.l)
  float k_a;
  float k_d;
  vec3 specular;    // light colour x highlight colour x k_s
  float shininess;  // s >= 1, so a zero base of pow() stays defined
};

BlinnPhongTerms blinn_phong_terms(vec3 color, vec3 specular_color, float k_a, float k_d, float k_s, float shininess,
                                  vec3 light_color) {
  return BlinnPhongTerms(light_color * color, k_a, k_d, light_color * specular_color * k_s, max(shininess, 1.0));
}

#ifdef GLAZE_MAP
// The body under coverage g of the glaze (brdf::glazed for Blinn-Phong).
void glaze_blinn_phong(float coverage, inout vec3 diffuse_color, inout float ks, inout float shininess) {
  diffuse_color = mix(diffuse_color, u_glaze_color, glaze_hiding(coverage));
  ks = mix(ks, u_glaze_ks, coverage);
  shininess = mix(shininess, u_glaze_shininess, coverage);
}
#endif

// albedo_scale multiplies the colour folded into k (the albedo map).
vec3 shade_blinn_phong(vec3 n, vec3 v, vec3 l, BlinnPhongTerms k, vec3 albedo_scale) {
  float n_dot_l_raw = dot(n, l);  // no early-out: see shade_kajiya_kay
  vec3 h = safe_normalize(l + v, n);  // l = -v has no half vector
  // Clamp: rounding can put n.l a hair above 1, and pow() of a negative base
  // is undefined.
  float n_dot_l = saturate(n_dot_l_raw);
  float n_dot_h = saturate(dot(n, h));
  float specular = pow(n_dot_h, k.shininess) * terminator(n_dot_l_raw);
  return k.diffuse * albedo_scale * (k.k_a + k.k_d * n_dot_l) + k.specular * specular;
}

// The material's own terms, under coverage `glaze` of the glaze layer in a
// GLAZE_MAP variant, shaded: what the surface and probe passes call. albedo:
// the albedo map's colour (times the thread shade).
vec3 shade_blinn_phong_material(vec3 n, vec3 v, vec3 l, vec3 albedo, float glaze) {
#ifdef GLAZE_MAP
  vec3 diffuse_color = u_bp_color * albedo;
  float ks = u_bp_ks;
  float shininess = u_bp_shininess;
  glaze_blinn_phong(glaze, diffuse_color, ks, shininess);
  return shade_blinn_phong(
      n, v, l, blinn_phong_terms(diffuse_color, u_bp_specular_color, u_bp_ka, u_bp_kd, ks, shininess, u_light_color),
      vec3(1.0));
#else
  BlinnPhongTerms k = BlinnPhongTerms(u_bp_diffuse, u_bp_ka, u_bp_kd, u_bp_specular, u_bp_shininess);
  return shade_blinn_phong(n, v, l, k, albedo);
#endif
}
