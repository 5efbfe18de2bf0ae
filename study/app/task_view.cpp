#include "study/app/task_view.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace heritage::study::app {

render::OrbitCameraAndLight task_view(const render::RenderScene& scene, const engine::Model& model, int width_px,
                                      int height_px, bool stereo) {
  render::RenderRequest request;
  request.width_px = width_px;
  request.height_px = height_px;
  request.stereo = stereo;
  render::OrbitCameraAndLight view = render::resolve_view(scene, request);
  const auto* stencil = model.stencil();
  if (!stencil || stencil->empty() || !model.scene().hoop) return view;
  glm::dvec3 centre{0.0};
  for (const auto& t : *stencil) centre += t.position_m;
  centre /= static_cast<double>(stencil->size());
  double radius = 0.0;
  for (const auto& t : *stencil) radius = std::max(radius, glm::length(t.position_m - centre));
  // The stencil with room around it to approach from, and never closer than a 15 mm radius.
  const float framed_m = static_cast<float>(std::max(0.015, 2.5 * radius));
  const float aspect = static_cast<float>(stereo ? width_px / 2 : width_px) / static_cast<float>(height_px);
  const float fov = aspect < 1.0f ? 2.0f * std::atan(std::tan(0.5f * view.camera.vertical_fov_rad) * aspect)
                                  : view.camera.vertical_fov_rad;
  view.camera.target_m = glm::vec3(centre);
  view.camera.distance_m = render::OrbitCamera::framing_distance_m(framed_m, fov, 0.12f);
  view.camera.near_m = 0.05f * view.camera.distance_m;
  view.camera.far_m = 20.0f * view.camera.distance_m;
  return view;
}

}  // namespace heritage::study::app
