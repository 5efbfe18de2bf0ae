// Probe fragment stage: evaluates the variant's shading model on vectors read
// per pixel from float textures, so a test can sweep n.l, n.v, n.h, T.L and
// T.H densely and compare each pixel with brdf_reference.hpp.

uniform sampler2D u_probe_n;     // xyz: normal
uniform sampler2D u_probe_v;     // xyz: towards the viewer
uniform sampler2D u_probe_l;     // xyz: towards the light
uniform sampler2D u_probe_t;     // xyz: geometric tangent
uniform sampler2D u_probe_code;  // xy: thread-map code (cos 2t, sin 2t); z: thread shade; w: glaze thickness [m]

layout(location = 0) out vec4 o_color;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  vec3 n = texelFetch(u_probe_n, p, 0).xyz;
  vec3 v = texelFetch(u_probe_v, p, 0).xyz;
  vec3 l = texelFetch(u_probe_l, p, 0).xyz;
  vec3 tg = texelFetch(u_probe_t, p, 0).xyz;
  vec4 code = texelFetch(u_probe_code, p, 0);
  float glaze = 0.0;
#ifdef GLAZE_MAP
  glaze = glaze_coverage(code.w);
#endif
#if defined(COOK_TORRANCE)
  vec3 radiance = shade_cook_torrance_material(n, v, l, vec3(code.z), glaze);
#elif defined(KAJIYA_KAY)
  vec3 t = thread_tangent(n, tg, decode_thread_tangent(code.xy));
  vec3 radiance = shade_kajiya_kay(n, v, l, t, code.z);
#else
  vec3 radiance = shade_blinn_phong_material(n, v, l, vec3(code.z), glaze);
#endif
  o_color = encode_output(radiance);
}
