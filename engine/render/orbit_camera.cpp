#include "engine/render/orbit_camera.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace heritage::render {

glm::vec3 direction_from_angles(float azimuth_rad, float elevation_rad) {
  const float c = std::cos(elevation_rad);
  return {c * std::sin(azimuth_rad), std::sin(elevation_rad), c * std::cos(azimuth_rad)};
}

glm::vec3 OrbitCamera::eye_position_m() const {
  return target_m + distance_m * direction_from_angles(azimuth_rad, elevation_rad);
}

glm::mat4 OrbitCamera::view() const {
  const glm::vec3 eye = eye_position_m();
  // Straight down, +y cannot be "up": use the azimuth's forward instead.
  glm::vec3 up(0.0f, 1.0f, 0.0f);
  if (std::abs(std::cos(elevation_rad)) < 1e-4f) up = -direction_from_angles(azimuth_rad, 0.0f);
  return glm::lookAt(eye, target_m, up);
}

glm::mat4 OrbitCamera::projection(float aspect) const {
  return glm::perspective(vertical_fov_rad, aspect, near_m, far_m);
}

float OrbitCamera::framing_distance_m(float radius_m, float vertical_fov_rad, float margin) {
  return radius_m / std::sin(0.5f * vertical_fov_rad * (1.0f - margin));
}

}  // namespace heritage::render
