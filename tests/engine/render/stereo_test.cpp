// Stereo eye views: asymmetric off-axis frusta from the IPD and a
// convergence distance, zero parallax on the convergence plane, crossed
// parallax in front of it, and OpenXR-style FOV angles that reproduce the
// symmetric perspective when they are symmetric.
#include <glm/gtc/matrix_transform.hpp>

#include "engine/render/orbit_camera.hpp"
#include "engine/render/stereo.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::render {
namespace {

class StereoTest : public heritage::testing::HeritageTest {};

glm::vec3 ndc(const EyeView& e, const glm::vec3& p) {
  const glm::vec4 c = e.projection * e.view * glm::vec4(p, 1.0f);
  return glm::vec3(c) / c.w;
}

TEST_F(StereoTest, SymmetricFovEqualsPerspective) {
  const float half = 0.4f;
  FovAngles fov{-std::atan(half * 1.5f), std::atan(half * 1.5f), std::atan(half), -std::atan(half)};
  const glm::mat4 a = projection_from_fov(fov, 0.1f, 10.0f);
  const glm::mat4 b = glm::perspective(2.0f * std::atan(half), 1.5f, 0.1f, 10.0f);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(a[i][j], b[i][j], 1e-5f) << i << "," << j;
}

TEST_F(StereoTest, EyesAreAnIpdApartWithMirroredAsymmetricFrusta) {
  OrbitCamera cam;
  cam.target_m = glm::vec3(0.0f, 0.05f, 0.0f);
  cam.distance_m = 0.4f;
  cam.azimuth_rad = 0.6f;
  cam.elevation_rad = 0.3f;
  StereoRig rig;
  rig.ipd_m = 0.064f;
  rig.convergence_distance_m = cam.distance_m;
  rig.aspect = 0.9f;
  const auto eyes = stereo_eye_views(cam.view(), rig);
  EXPECT_NEAR(glm::distance(eyes[0].position_m, eyes[1].position_m), rig.ipd_m, 1e-6f);
  EXPECT_NEAR(glm::distance(0.5f * (eyes[0].position_m + eyes[1].position_m), cam.eye_position_m()), 0.0f, 1e-6f);
  // Each frustum is asymmetric, and the two are mirror images.
  EXPECT_GT(std::abs(eyes[0].fov.angle_left_rad + eyes[0].fov.angle_right_rad), 0.05f);
  EXPECT_NEAR(eyes[0].fov.angle_left_rad, -eyes[1].fov.angle_right_rad, 1e-6f);
  EXPECT_NEAR(eyes[0].fov.angle_right_rad, -eyes[1].fov.angle_left_rad, 1e-6f);
  // The left eye, shifted left, looks a little to the right of its own axis.
  EXPECT_GT(eyes[0].fov.angle_right_rad, -eyes[0].fov.angle_left_rad);
  // The eyes look parallel: same forward direction, no toe-in.
  const glm::vec3 f0 = -glm::vec3(glm::inverse(eyes[0].view)[2]);
  const glm::vec3 f1 = -glm::vec3(glm::inverse(eyes[1].view)[2]);
  EXPECT_NEAR(glm::dot(f0, f1), 1.0f, 1e-6f);
}

TEST_F(StereoTest, ParallaxIsZeroAtConvergenceCrossedInFrontUncrossedBehind) {
  OrbitCamera cam;
  cam.distance_m = 0.5f;
  cam.elevation_rad = 0.0f;
  StereoRig rig;
  rig.convergence_distance_m = 0.5f;
  const auto eyes = stereo_eye_views(cam.view(), rig);
  const glm::vec3 eye = cam.eye_position_m();
  const glm::vec3 forward = glm::normalize(cam.target_m - eye);
  auto parallax = [&](float depth_m, float lateral_m) {
    const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0, 1, 0)));
    const glm::vec3 p = eye + depth_m * forward + lateral_m * right;
    return ndc(eyes[1], p).x - ndc(eyes[0], p).x;  // right minus left
  };
  for (float lateral : {0.0f, 0.05f, -0.08f}) {
    EXPECT_NEAR(parallax(0.5f, lateral), 0.0f, 1e-5f) << lateral;
    EXPECT_LT(parallax(0.3f, lateral), -0.01f) << lateral;  // crossed: in front of the screen
    EXPECT_GT(parallax(1.5f, lateral), 0.01f) << lateral;   // uncrossed: behind
  }
  // No vertical parallax anywhere (parallel eyes).
  const glm::vec3 p = eye + 0.8f * forward + glm::vec3(0.03f, 0.07f, 0.0f);
  EXPECT_NEAR(ndc(eyes[0], p).y, ndc(eyes[1], p).y, 1e-6f);
}

}  // namespace
}  // namespace heritage::render
