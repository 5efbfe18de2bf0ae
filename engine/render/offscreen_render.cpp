#include "engine/render/offscreen_render.hpp"

#include <cmath>

#include "engine/render/eye_draw.hpp"
#include "engine/render/offscreen_target.hpp"
#include "engine/render/renderer.hpp"

namespace heritage::render {

SceneDynamics dynamics_from_snapshot(const engine::Snapshot& snapshot) {
  SceneDynamics d;
  d.vase_angle_rad = snapshot.vase_angle_rad;
  d.tool_m = snapshot.tool_m;
  d.fabric.nodes_per_side = snapshot.fabric_nodes_per_side;
  d.fabric.displacement_m = snapshot.fabric_displacement_m;
  d.glaze_width = snapshot.glaze_width;
  d.glaze_height = snapshot.glaze_height;
  d.glaze_thickness_m = snapshot.glaze_thickness_m;
  return d;
}

OrbitCameraAndLight resolve_view(const RenderScene& scene, const RenderRequest& request) {
  constexpr float kDeg = 3.14159265f / 180.0f;
  OrbitCameraAndLight out;
  OrbitCamera& cam = out.camera;
  cam.target_m = scene.focus_m;
  cam.vertical_fov_rad = 35.0f * kDeg;
  const bool hoop_only = scene.has_hoop && !scene.has_vase;
  cam.azimuth_rad = request.camera_azimuth_rad.value_or(hoop_only ? 15.0f * kDeg : 20.0f * kDeg);
  cam.elevation_rad = request.camera_elevation_rad.value_or(hoop_only ? 50.0f * kDeg : 12.0f * kDeg);
  const float aspect = static_cast<float>(request.stereo ? request.width_px / 2 : request.width_px) /
                       static_cast<float>(request.height_px);
  // Frame the focus sphere in the narrower of the two fields of view.
  const float fov_for_fit = aspect < 1.0f ? 2.0f * std::atan(std::tan(0.5f * cam.vertical_fov_rad) * aspect)
                                          : cam.vertical_fov_rad;
  cam.distance_m = OrbitCamera::framing_distance_m(scene.focus_radius_m, fov_for_fit, 0.12f);
  cam.near_m = 0.05f * cam.distance_m;
  cam.far_m = 10.0f * cam.distance_m;
  // Silk: the light just off the camera's azimuth puts the fibre highlight
  // band across the patch. Porcelain: from the upper right.
  const float light_az = request.light_azimuth_rad.value_or(hoop_only ? -35.0f * kDeg : 45.0f * kDeg);
  out.light.direction_world = direction_from_angles(light_az, request.light_elevation_rad);
  // Below 1 so white porcelain's diffuse stays under clipping and the glaze's
  // highlight still stands out from it.
  out.light.color = glm::vec3(0.80f, 0.78f, 0.74f);
  // A bright studio ceiling and a dark floor for the glaze to mirror.
  out.light.env_sky = glm::vec3(1.6f, 1.65f, 1.75f);
  out.light.env_ground = glm::vec3(0.03f, 0.025f, 0.02f);
  return out;
}

common::Result<RenderedImage> render_image(const GlContext& context, const engine::Scene& scene,
                                           const SceneDynamics& dynamics, const RenderRequest& request) {
  context.make_current();
  RenderSceneOptions opts = request.scene;
  opts.shader_override = request.shader;
  const RenderScene rs = build_render_scene(scene, dynamics, opts);
  auto renderer = Renderer::create(rs);
  HERITAGE_TRY(renderer);
  const OrbitCameraAndLight view = resolve_view(rs, request);
  OffscreenTarget target(request.width_px, request.height_px, ColorFormat::rgba8, request.samples);
  if (!request.stereo) {
    target.bind();
    CameraView cam{view.camera.view(),
                   view.camera.projection(static_cast<float>(request.width_px) / static_cast<float>(request.height_px)),
                   view.camera.eye_position_m()};
    HERITAGE_TRY((*renderer)->draw(cam, view.light));
  } else {
    const Viewport whole{0, 0, request.width_px, request.height_px};
    target.bind();
    HERITAGE_TRY(draw_stereo_side_by_side(**renderer, side_by_side_eye_views(view.camera, whole, request.ipd_m),
                                          view.light, whole));
  }
  RenderedImage out;
  out.width_px = request.width_px;
  out.height_px = request.height_px;
  out.rgba = target.read_rgba8();
  (*renderer)->surface_timer().collect(true);
  out.gpu_surface_ms = (*renderer)->surface_timer().median_ms();
  out.variants = (*renderer)->shaders().compiled();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return out;
}

}  // namespace heritage::render
