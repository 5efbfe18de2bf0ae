// A camera orbiting a target in the scene frame (+y up): azimuth about +y
// (0 on the +z side, positive towards +x), elevation above the horizontal,
// and a distance. It yields the cyclopean view the stereo rig offsets, and
// the direction a light at the same kind of angles shines from.
#pragma once

#include <glm/glm.hpp>

namespace heritage::render {

// Unit vector from the origin towards (azimuth, elevation), both [rad].
glm::vec3 direction_from_angles(float azimuth_rad, float elevation_rad);

struct OrbitCamera {
  glm::vec3 target_m{0.0f};
  float distance_m = 0.3f;
  float azimuth_rad = 0.0f;
  float elevation_rad = 0.3f;
  float vertical_fov_rad = 0.6f;
  float near_m = 0.01f;
  float far_m = 5.0f;

  glm::vec3 eye_position_m() const;
  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;

  // The distance at which a sphere of radius_m around the target fills the
  // vertical field of view with a margin (fraction of the view kept free).
  static float framing_distance_m(float radius_m, float vertical_fov_rad, float margin = 0.1f);
};

}  // namespace heritage::render
