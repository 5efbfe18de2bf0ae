// Kajiya-Kay, Eq. (2): I = k_a + k_d sqrt(1 - (T.L)^2) + k_s (sqrt(1 - (T.H)^2))^p,
// with T the thread tangent. The specular power is taken sqrt-free as
// (1 - (T.H)^2)^(p/2), as Unity's BSDF.hlsl does. Not energy conserving.

uniform vec3 u_kk_color;           // linear RGB thread colour (diffuse and ambient)
uniform vec3 u_kk_specular_color;  // linear RGB tint of the fibre highlight
uniform float u_kk_ka;             // ambient coefficient
uniform float u_kk_kd;             // diffuse coefficient
uniform float u_kk_ks;             // specular coefficient
uniform float u_kk_half_p;         // p/2 with p floored at 1 (set on the CPU): the sqrt-free exponent

vec3 shade_kajiya_kay(vec3 n, vec3 v, vec3 l, vec3 t, float thread_shade, vec3 light_color) {
  // No early-out for light behind the surface: on llvmpipe (a SIMD software
  // rasterizer that runs both sides of a branch under a mask) it measured
  // slower, and the terminator already zeroes the lit terms there.
  float n_dot_l = dot(n, l);
  vec3 h = safe_normalize(l + v, n);  // l = -v has no half vector
  // Clamp: rounding can push a dot of unit vectors past +-1.
  float t_dot_l = clamp(dot(t, l), -1.0, 1.0);
  float t_dot_h = clamp(dot(t, h), -1.0, 1.0);
  float diffuse = sin_from_cos(t_dot_l);
  // p/2 >= 0.5 keeps pow() defined at a zero base.
  float specular = pow(max(0.0, 1.0 - t_dot_h * t_dot_h), u_kk_half_p);
  float facing = terminator(n_dot_l);
  return thread_shade * light_color *
         (u_kk_color * (u_kk_ka + facing * u_kk_kd * diffuse) + u_kk_specular_color * (facing * u_kk_ks * specular));
}
