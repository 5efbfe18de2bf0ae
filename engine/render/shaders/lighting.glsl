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

#ifdef GLAZE_MAP
// The glaze layer shared by both models that take it (brdf::GlazeLayer).
uniform vec3 u_glaze_color;                    // linear RGB of a full layer
uniform float u_glaze_opacity;                 // fraction of the body colour a full layer hides
uniform float u_glaze_inv_full_thickness_per_m;  // 1 / thickness of a full layer [1/m]
#endif

float saturate(float x) { return clamp(x, 0.0, 1.0); }

// 0 below the horizon, 1 from n.l = TERMINATOR_WIDTH up, linear between.
float terminator(float n_dot_l_raw) { return saturate(n_dot_l_raw / TERMINATOR_WIDTH); }

// sin from cos. Rounding can leave |c| slightly above 1, and sqrt of the then
// negative 1 - c^2 is NaN; a max() after the sqrt would not stop that.
float sin_from_cos(float c) { return sqrt(max(0.0, 1.0 - c * c)); }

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
// sin t) and (c.y, |c| - c.x) = 2|c| sin t (cos t, sin t); the branch takes
// the one away from zero (|result| >= sqrt(2)|c|), and the sign does not
// matter for a line. The result is NOT unit length: thread_tangent()
// normalizes once at the end. Returns (0, 0) where the filtered code cancels
// (crossing threads).
vec2 decode_thread_tangent(vec2 code) {
  float len_sq = dot(code, code);
  if (len_sq < MIN_LENGTH_SQ) return vec2(0.0);
  float len = sqrt(len_sq);
  return code.x >= 0.0 ? vec2(len + code.x, code.y) : vec2(code.y, len - code.x);
}

// The (tangent, bitangent) frame the thread map's directions live in: the
// mesh tangent made orthogonal to n, else any vector orthogonal to n (a
// zero-length tangent would make every T.x term 0 and the fibre invisible).
// Not normalized: tg is orthogonal to unit n, so bt = n x tg has tg's length
// and thread_tangent_in_frame's one normalize serves both. The surface pass
// evaluates it per vertex (the frame is interpolated), the probe per pixel.
void thread_frame(vec3 n, vec3 geometric_tangent, out vec3 tg, out vec3 bt) {
  tg = geometric_tangent - n * dot(n, geometric_tangent);
  if (dot(tg, tg) <= MIN_LENGTH_SQ) tg = any_orthogonal(n);
  bt = cross(n, tg);
}

// The thread tangent in world space: the map's direction in the frame, else
// (a zero direction: crossing threads) the frame's tangent.
vec3 thread_tangent_in_frame(vec3 tg, vec3 bt, vec2 tangent_space_dir) {
  vec3 t = tangent_space_dir.x * tg + tangent_space_dir.y * bt;
  float t_len_sq = dot(t, t);
  float tg_len_sq = dot(tg, tg);
  // |t|^2 = |dir|^2 |tg|^2 for an orthogonal frame.
  return t_len_sq > MIN_LENGTH_SQ * tg_len_sq ? t * inversesqrt(t_len_sq) : tg * inversesqrt(tg_len_sq);
}

vec3 thread_tangent(vec3 n, vec3 geometric_tangent, vec2 tangent_space_dir) {
  vec3 tg, bt;
  thread_frame(n, geometric_tangent, tg, bt);
  return thread_tangent_in_frame(tg, bt, tangent_space_dir);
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
