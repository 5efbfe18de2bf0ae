// Surface fragment stage: one shading model per variant (COOK_TORRANCE,
// KAJIYA_KAY or BLINN_PHONG), optional albedo and thread maps.

in vec3 v_to_camera_world;  // [m], see surface.vert.glsl
in vec3 v_normal_world;
in vec3 v_tangent_world;
in vec2 v_uv;
#if defined(KAJIYA_KAY)
in vec3 v_thread_tangent_world;
#endif

uniform vec3 u_light_direction_world;  // unit, towards the light
#ifdef ALBEDO_MAP
uniform sampler2D u_albedo_map;        // sRGB texture, sampled linear
#endif
#ifdef GLAZE_MAP
uniform sampler2D u_glaze_map;         // r: glaze thickness [m] (engine::Snapshot::glaze_thickness_m)
#endif
#ifdef TANGENT_MAP
uniform sampler2D u_thread_map;        // rg: (cos 2t, sin 2t) of the thread angle t in uv, stored; b: thread shade
uniform vec2 u_thread_code_decode;     // code = stored rg * x + y (the storage format's scale and bias)
#endif

layout(location = 0) out vec4 o_color;

void main() {
  vec3 n = safe_normalize(v_normal_world, vec3(0.0, 0.0, 1.0));
  if (!gl_FrontFacing) n = -n;  // fabric and the vase's mouth are seen from both sides
  vec3 v = safe_normalize(v_to_camera_world, n);
  vec3 l = u_light_direction_world;
  vec3 albedo = vec3(1.0);
#ifdef ALBEDO_MAP
  albedo = texture(u_albedo_map, v_uv).rgb;
#endif
  vec2 thread_dir = vec2(1.0, 0.0);
  float thread_shade = 1.0;
#ifdef TANGENT_MAP
  vec4 thread = texture(u_thread_map, v_uv);
  thread_dir = decode_thread_tangent(thread.rg * u_thread_code_decode.x + u_thread_code_decode.y);
  thread_shade = thread.b;
#endif
  float glaze = 0.0;
#ifdef GLAZE_MAP
  // The engine's map runs u the other way round the vase than the mesh's
  // chart (body angle atan2(z, x) against the lathe's angle about the axis):
  // -u with repeat wrapping is the same texel.
  glaze = glaze_coverage(texture(u_glaze_map, vec2(-v_uv.x, v_uv.y)).r);
#endif
#if defined(COOK_TORRANCE)
  vec3 radiance = shade_cook_torrance_material(n, v, l, albedo * thread_shade, glaze);
#elif defined(KAJIYA_KAY)
  vec3 t = thread_tangent_in_frame(n, v_thread_tangent_world, thread_dir);
  vec3 radiance = shade_kajiya_kay(n, v, l, t, thread_shade);
#else
  vec3 radiance = shade_blinn_phong_material(n, v, l, albedo * thread_shade, glaze);
#endif
  o_color = encode_output(radiance);
}
