#include "engine/render/eye_draw.hpp"

#include <epoxy/gl.h>

namespace heritage::render {
namespace {

Viewport half_of(const Viewport& v, int k) {
  const int half = v.width_px / 2;
  return {v.x_px + k * half, v.y_px, half, v.height_px};
}

}  // namespace

common::Status draw_eye(Renderer& renderer, const EyeView& eye, const LightSetup& light, const Viewport& viewport,
                        const DrawOptions& options) {
  glViewport(viewport.x_px, viewport.y_px, viewport.width_px, viewport.height_px);
  glEnable(GL_SCISSOR_TEST);
  glScissor(viewport.x_px, viewport.y_px, viewport.width_px, viewport.height_px);
  auto status = renderer.draw(CameraView{eye.view, eye.projection, eye.position_m}, light, options);
  glDisable(GL_SCISSOR_TEST);
  return status;
}

std::array<EyeView, 2> side_by_side_eye_views(const OrbitCamera& camera, const Viewport& viewport, float ipd_m) {
  StereoRig rig;
  rig.ipd_m = ipd_m;
  rig.convergence_distance_m = camera.distance_m;
  rig.vertical_fov_rad = camera.vertical_fov_rad;
  rig.aspect = static_cast<float>(viewport.width_px / 2) / static_cast<float>(viewport.height_px);
  rig.near_m = camera.near_m;
  rig.far_m = camera.far_m;
  return stereo_eye_views(camera.view(), rig);
}

common::Status draw_stereo_side_by_side(Renderer& renderer, const std::array<EyeView, 2>& eyes,
                                        const LightSetup& light, const Viewport& viewport,
                                        const DrawOptions& options) {
  glViewport(viewport.x_px, viewport.y_px, viewport.width_px, viewport.height_px);
  glEnable(GL_SCISSOR_TEST);
  glScissor(viewport.x_px, viewport.y_px, viewport.width_px, viewport.height_px);
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  common::Status first;
  for (int k = 0; k < 2; ++k) {
    auto status = draw_eye(renderer, eyes[static_cast<std::size_t>(k)], light, half_of(viewport, k), options);
    if (first.ok() && !status.ok()) first = status;
  }
  glViewport(viewport.x_px, viewport.y_px, viewport.width_px, viewport.height_px);
  return first;
}

}  // namespace heritage::render
