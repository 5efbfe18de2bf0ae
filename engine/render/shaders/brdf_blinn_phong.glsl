// Blinn-Phong, the ablation baseline: I = k_a + k_d (n.l) + k_s (n.h)^s.
// It sees only the normal, so its highlight cannot follow the threads.

uniform vec3 u_bp_color;           // linear RGB diffuse and ambient colour (times the albedo map)
uniform vec3 u_bp_specular_color;  // linear RGB highlight colour
uniform float u_bp_ka;             // ambient coefficient
uniform float u_bp_kd;             // diffuse coefficient
uniform float u_bp_ks;             // specular coefficient
uniform float u_bp_shininess;      // exponent s (> 0)

#ifdef GLAZE_MAP
uniform float u_glaze_ks;         // a full glaze layer's highlight strength
uniform float u_glaze_shininess;  // a full glaze layer's exponent

// The body under coverage g of the glaze (brdf::glazed for Blinn-Phong).
void glaze_blinn_phong(float coverage, inout vec3 diffuse_color, inout float ks, inout float shininess) {
  diffuse_color = mix(diffuse_color, u_glaze_color, glaze_hiding(coverage));
  ks = mix(ks, u_glaze_ks, coverage);
  shininess = mix(shininess, u_glaze_shininess, coverage);
}
#endif

// diffuse_color: u_bp_color times the albedo (and glazed); ks, shininess:
// u_bp_ks and u_bp_shininess (or their glazed blend).
vec3 shade_blinn_phong(vec3 n, vec3 v, vec3 l, vec3 diffuse_color, float ks, float shininess, vec3 light_color) {
  float n_dot_l_raw = dot(n, l);  // no early-out: see shade_kajiya_kay
  vec3 h = safe_normalize(l + v, n);  // l = -v has no half vector
  // Clamp: rounding can put n.l a hair above 1, and pow() of a negative base
  // is undefined (s >= 1 keeps a zero base defined).
  float n_dot_l = saturate(n_dot_l_raw);
  float n_dot_h = saturate(dot(n, h));
  float specular = pow(n_dot_h, max(shininess, 1.0)) * terminator(n_dot_l_raw);
  return light_color * (diffuse_color * (u_bp_ka + u_bp_kd * n_dot_l) + u_bp_specular_color * (ks * specular));
}

// The material's own parameters (u_bp_*), under coverage `glaze` of the glaze
// layer in a GLAZE_MAP variant, shaded: what the surface and probe passes call.
vec3 shade_blinn_phong_material(vec3 n, vec3 v, vec3 l, vec3 albedo, float glaze, vec3 light_color) {
  vec3 diffuse_color = u_bp_color * albedo;
  float ks = u_bp_ks;
  float shininess = u_bp_shininess;
#ifdef GLAZE_MAP
  glaze_blinn_phong(glaze, diffuse_color, ks, shininess);
#endif
  return shade_blinn_phong(n, v, l, diffuse_color, ks, shininess, light_color);
}
