// Surface vertex stage: world-space position, normal, tangent and uv.

layout(location = 0) in vec3 a_position;  // model space [m]
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_tangent;   // along +u of the uv chart
layout(location = 3) in vec2 a_uv;

uniform mat4 u_model;            // model to world
uniform mat3 u_normal_matrix;    // inverse transpose of u_model's upper 3x3
uniform mat4 u_view_projection;  // world to clip
uniform vec3 u_camera_position_world;  // [m]

// Towards the camera, unnormalized [m]: affine in the position, so the
// perspective-correct interpolation gives each fragment exactly its own
// camera - position (and the fragment stage reads no camera uniform).
out vec3 v_to_camera_world;
out vec3 v_normal_world;
out vec3 v_tangent_world;
out vec2 v_uv;
#if defined(KAJIYA_KAY)
out vec3 v_thread_tangent_world;  // thread_frame_tangent() per vertex
#endif

void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_to_camera_world = u_camera_position_world - world.xyz;
  v_normal_world = u_normal_matrix * a_normal;
  v_tangent_world = mat3(u_model) * a_tangent;
  v_uv = a_uv;
#if defined(KAJIYA_KAY)
  v_thread_tangent_world = thread_frame_tangent(safe_normalize(v_normal_world, vec3(0.0, 0.0, 1.0)), v_tangent_world);
#endif
  gl_Position = u_view_projection * world;
}
