// Kajiya-Kay, Eq. (2): I = k_a + k_d sqrt(1 - (T.L)^2) + k_s (sqrt(1 - (T.H)^2))^p,
// with T the thread tangent. The specular power is taken sqrt-free as
// (1 - (T.H)^2)^(p/2), as Unity's BSDF.hlsl does. Not energy conserving.

// Everything that depends only on the material and the light is folded on
// the CPU (brdf::kajiya_kay_terms), so a pixel pays only for what varies.
uniform vec3 u_kk_ambient;   // light colour x thread colour x k_a (linear RGB)
uniform vec3 u_kk_diffuse;   // light colour x thread colour x k_d
uniform vec3 u_kk_specular;  // light colour x highlight tint x k_s
uniform float u_kk_half_p;   // p/2 with p floored at 1: the sqrt-free exponent

// t: the thread tangent at any length (thread_tangent_in_frame does not
// normalize it). Neither t nor the half vector is normalized: only (T.L)^2
// and (T.H)^2 enter Eq. (2), so 1/|t|^2 and 1/|l + v|^2 cost one division
// between them.
vec3 shade_kajiya_kay(vec3 n, vec3 v, vec3 l, vec3 t, float thread_shade) {
  // No early-out for light behind the surface: on llvmpipe (a SIMD software
  // rasterizer that runs both sides of a branch under a mask) it measured
  // slower, and the terminator already zeroes the lit terms there.
  float n_dot_l = dot(n, l);
  vec3 h = l + v;
  // The floors keep the division finite: l = -v has no half vector (T.H is
  // then 0, the value for any h across the thread, h = n say), and a zero
  // tangent (a degenerate interpolated frame) gives T.L = T.H = 0.
  float h_len_sq = max(dot(h, h), MIN_LENGTH_SQ);
  float inv_t_h_len_sq = 1.0 / (max(dot(t, t), MIN_LENGTH_SQ) * h_len_sq);
  float t_dot_l = dot(t, l);
  float t_dot_h = dot(t, h);
  // 1 - (T.L)^2 and 1 - (T.H)^2 of the unit vectors. Rounding can put the
  // squares a hair above 1, where sqrt of the then negative difference is
  // NaN: the max() guards that (clamping the dots first gives the same 0).
  float sin2_t_l = max(0.0, 1.0 - t_dot_l * t_dot_l * (h_len_sq * inv_t_h_len_sq));
  float sin2_t_h = max(MIN_POW_BASE, 1.0 - t_dot_h * t_dot_h * inv_t_h_len_sq);
  float diffuse = sqrt(sin2_t_l);
  // pow(x, p/2) as exp2(p/2 log2 x): what pow() compiles to, without its
  // extra zero test (llvmpipe); the MIN_POW_BASE floor keeps log2 finite.
  float specular = exp2(u_kk_half_p * log2(sin2_t_h));
  float facing = terminator(n_dot_l);
  return thread_shade * (u_kk_ambient + facing * (u_kk_diffuse * diffuse + u_kk_specular * specular));
}
