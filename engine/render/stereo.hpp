// Stereo eye views for the VR arm: each eye's pose and its field of view as
// four (generally asymmetric) half-angles, in the convention of OpenXR's
// XrFovf, so a later OpenXR session can hand its per-eye poses and FOVs to
// the same EyeView. For the desktop preview, stereo_eye_views() derives both
// eyes from one cyclopean view, the IPD and a convergence distance with
// off-axis (asymmetric) frusta: the eyes stay parallel and the zero-parallax
// plane sits at the convergence distance, avoiding toe-in's vertical parallax.
#pragma once

#include <glm/glm.hpp>

#include <array>

namespace heritage::render {

// Half-angles of a frustum [rad], as OpenXR's XrFovf: left and down are
// negative for a frustum that contains the view axis.
struct FovAngles {
  float angle_left_rad = -0.5f;
  float angle_right_rad = 0.5f;
  float angle_up_rad = 0.5f;
  float angle_down_rad = -0.5f;
};

// An OpenGL clip-space projection (z to [-1, 1]) for an asymmetric frustum.
glm::mat4 projection_from_fov(const FovAngles& fov, float near_m, float far_m);

struct EyeView {
  glm::vec3 position_m{0.0f};  // scene frame
  glm::mat4 view{1.0f};        // scene to eye
  glm::mat4 projection{1.0f};
  FovAngles fov;
};

// An eye from a pose given as its view matrix (what an OpenXR runtime's
// pose becomes) and its FOV.
EyeView eye_view(const glm::mat4& view, const FovAngles& fov, float near_m, float far_m);

struct StereoRig {
  float ipd_m = 0.063f;                  // interpupillary distance [m]
  float convergence_distance_m = 0.4f;   // zero-parallax plane [m]
  float vertical_fov_rad = 0.6f;         // of each eye
  float aspect = 1.0f;                   // width / height of each eye's image
  float near_m = 0.01f;
  float far_m = 5.0f;
};

// Left (index 0) and right eye from the cyclopean view matrix.
std::array<EyeView, 2> stereo_eye_views(const glm::mat4& cyclopean_view, const StereoRig& rig);

}  // namespace heritage::render
