#include "engine/render/stereo.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

#include "common/check.hpp"

namespace heritage::render {

glm::mat4 projection_from_fov(const FovAngles& fov, float near_m, float far_m) {
  CHECK_GT(near_m, 0.0f);
  CHECK_GT(far_m, near_m);
  return glm::frustum(near_m * std::tan(fov.angle_left_rad), near_m * std::tan(fov.angle_right_rad),
                      near_m * std::tan(fov.angle_down_rad), near_m * std::tan(fov.angle_up_rad), near_m, far_m);
}

EyeView eye_view(const glm::mat4& view, const FovAngles& fov, float near_m, float far_m) {
  EyeView e;
  e.view = view;
  e.fov = fov;
  e.projection = projection_from_fov(fov, near_m, far_m);
  e.position_m = glm::vec3(glm::inverse(view)[3]);
  return e;
}

std::array<EyeView, 2> stereo_eye_views(const glm::mat4& cyclopean_view, const StereoRig& rig) {
  CHECK_GT(rig.convergence_distance_m, 0.0f);
  const float half_h = std::tan(0.5f * rig.vertical_fov_rad);
  const float half_w = half_h * rig.aspect;  // at unit distance
  const float d = rig.convergence_distance_m;
  std::array<EyeView, 2> eyes;
  for (int k = 0; k < 2; ++k) {
    // The eye sits at x = offset in the cyclopean eye frame; moving the eye by
    // +offset moves the scene by -offset in its frame.
    const float offset = (k == 0 ? -0.5f : 0.5f) * rig.ipd_m;
    const glm::mat4 view = glm::translate(glm::mat4(1.0f), glm::vec3(-offset, 0.0f, 0.0f)) * cyclopean_view;
    // The window [-W, W] on the convergence plane, seen from the shifted eye.
    FovAngles fov;
    fov.angle_left_rad = std::atan((-half_w * d - offset) / d);
    fov.angle_right_rad = std::atan((half_w * d - offset) / d);
    fov.angle_up_rad = std::atan(half_h);
    fov.angle_down_rad = -std::atan(half_h);
    eyes[static_cast<std::size_t>(k)] = eye_view(view, fov, rig.near_m, rig.far_m);
  }
  return eyes;
}

}  // namespace heritage::render
