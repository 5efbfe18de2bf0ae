// Shared constants, numeric guards and the sRGB output of every surface
// shader. Mirrored term by term in engine/render/brdf_reference.hpp.

const float PI = 3.14159265358979;
// Filament's fp32 floor on perceptual roughness: below it alpha^2 = r^4
// underflows in D and the highlight becomes a single NaN-prone texel.
const float MIN_PERCEPTUAL_ROUGHNESS = 0.045;
// Added to |n.v|: at grazing view the visibility term divides by n.v.
const float MIN_N_DOT_V = 1e-5;
// A vector shorter than this (squared) has no usable direction.
const float MIN_LENGTH_SQ = 1e-12;
// Width in n.l of the soft terminator on the Kajiya-Kay terms and the
// Blinn-Phong highlight: Eq. (2) has no n.l factor of its own and would light
// the front of the fabric from behind, and a hard n.l > 0 cut-off would be a
// discontinuity at the horizon.
const float TERMINATOR_WIDTH = 0.1;
// Floor on the base of exp2(p log2(x)): log2(0) is -inf (undefined in GLSL),
// and x^p of the floor is 0 in fp32 for any p >= 0.5 (1e-30^0.5 = 1e-15).
const float MIN_POW_BASE = 1e-30;
// Added to the decoded thread direction: where the filtered code cancels
// (crossing threads) the direction becomes the frame's tangent, not zero.
const float THREAD_DIR_FALLBACK = 1e-6;

// The scene's light colour and environment (set_light_uniforms); the
// direction lives in each stage.
uniform vec3 u_light_color;  // linear RGB radiance scale
uniform vec3 u_env_sky;      // linear RGB, the environment above the horizon
uniform vec3 u_env_ground;   // linear RGB, below it

#ifdef GLAZE_MAP
// The glaze layer shared by both models that take it (brdf::GlazeLayer).
uniform vec3 u_glaze_color;                    // linear RGB of a full layer
uniform float u_glaze_log2_transmittance;       // log2 of the body colour's share a full layer lets through
uniform float u_glaze_inv_full_thickness_per_m;  // 1 / thickness of a full layer [1/m]
#endif

float saturate(float x) { return clamp(x, 0.0, 1.0); }

// 0 below the horizon, 1 from n.l = TERMINATOR_WIDTH up, linear between.
float terminator(float n_dot_l_raw) { return saturate(n_dot_l_raw / TERMINATOR_WIDTH); }

// normalize() of a zero vector is NaN: fall back to a known direction.
vec3 safe_normalize(vec3 v, vec3 fallback) {
  float len_sq = dot(v, v);
  return len_sq > MIN_LENGTH_SQ ? v * inversesqrt(len_sq) : fallback;
}

// A unit vector orthogonal to unit n (Duff et al. 2017, branch on the sign of
// n.z only), the tangent of last resort.
vec3 any_orthogonal(vec3 n) {
  float s = n.z >= 0.0 ? 1.0 : -1.0;
  float a = -1.0 / (s + n.z);
  float b = n.x * n.y * a;
  return vec3(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
}

#ifdef GLAZE_MAP
// Coverage in [0, 1] from a thickness [m]: saturate also keeps a negative or
// overshooting texel (filtering, a mid-write snapshot) from extrapolating.
float glaze_coverage(float thickness_m) { return saturate(thickness_m * u_glaze_inv_full_thickness_per_m); }

// The share of the body colour coverage g hides, Beer-Lambert: a layer g
// full layers thick lets (1 - opacity)^g through (brdf::glaze_hiding).
float glaze_hiding(float coverage) { return 1.0 - exp2(coverage * u_glaze_log2_transmittance); }
#endif

// x^5 by multiplication: pow(0, 5) is undefined in GLSL.
float pow5(float x) {
  float x2 = x * x;
  return x2 * x2 * x;
}

// Thread direction from the tangent map's doubled-angle code (cos 2t, sin 2t)
// (times any length the filtering left): a thread is a line, not an arrow,
// so t and -t must filter to the same value. The half angle without
// atan/cos/sin and without normalizing: (|c| + c.x, c.y) = 2|c| cos t (cos t,
// sin t) and (c.y, |c| - c.x) = 2|c| sin t (cos t, sin t); the select takes
// the one away from zero (|result| >= sqrt(2)|c|), and the sign does not
// matter for a line. The result is NOT unit length, nor is the tangent
// thread_tangent() makes of it: shade_kajiya_kay divides by its length.
// Branch-free: where the filtered code cancels (crossing threads, |c| below
// ~1e-6) the THREAD_DIR_FALLBACK offset leaves the frame's tangent, (1, 0);
// elsewhere it moves the direction by under 1e-6 rad.
vec2 decode_thread_tangent(vec2 code) {
  float len = sqrt(dot(code, code));
  return code.x >= 0.0 ? vec2(len + code.x + THREAD_DIR_FALLBACK, code.y) : vec2(code.y, len - code.x);
}

// The tangent of the frame the thread map's directions live in: the mesh
// tangent made orthogonal to n, else any vector orthogonal to n (a
// zero-length tangent would make every T.x term 0 and the fibre invisible).
// Not normalized. The surface pass evaluates it per vertex (the fragment
// interpolates it), the probe per pixel.
vec3 thread_frame_tangent(vec3 n, vec3 geometric_tangent) {
  vec3 tg = geometric_tangent - n * dot(n, geometric_tangent);
  return dot(tg, tg) <= MIN_LENGTH_SQ ? any_orthogonal(n) : tg;
}

// The thread tangent in world space from the frame (tg, n x tg) and the map's
// direction, NOT unit length: shade_kajiya_kay divides by |t|^2 once. n x tg
// has tg's length for unit n (tg is orthogonal to n), so the direction's
// angle is kept. Taken with the shaded (possibly back-face flipped) n, the
// frame flips with it.
vec3 thread_tangent_in_frame(vec3 n, vec3 tg, vec2 tangent_space_dir) {
  return tangent_space_dir.x * tg + tangent_space_dir.y * cross(n, tg);
}

vec3 thread_tangent(vec3 n, vec3 geometric_tangent, vec2 tangent_space_dir) {
  return thread_tangent_in_frame(n, thread_frame_tangent(n, geometric_tangent), tangent_space_dir);
}

float srgb_encode_channel(float c) {
  c = saturate(c);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

vec3 srgb_encode(vec3 linear) {
  return vec3(srgb_encode_channel(linear.r), srgb_encode_channel(linear.g), srgb_encode_channel(linear.b));
}

// Linear radiance to what the framebuffer stores: float framebuffers keep it
// linear and unclamped (the tests check bounds on it), 8-bit ones get sRGB.
vec4 encode_output(vec3 radiance) {
#ifdef LINEAR_OUTPUT
  return vec4(radiance, 1.0);
#else
  return vec4(srgb_encode(radiance), 1.0);
#endif
}
