// Drawing a Renderer's scene for stereo: one eye into a rectangle of the bound
// framebuffer (what a headset swapchain image or one half of a window gets),
// and the desktop side-by-side preview (left eye in the left half) that both
// `heritage render --stereo` and the session app's preview window draw.
#pragma once

#include <array>

#include "common/result.hpp"
#include "engine/render/orbit_camera.hpp"
#include "engine/render/renderer.hpp"
#include "engine/render/stereo.hpp"

namespace heritage::render {

// A rectangle of the bound framebuffer [px], x and y from its bottom left.
struct Viewport {
  int x_px = 0;
  int y_px = 0;
  int width_px = 0;
  int height_px = 0;
};

// Draws one eye into `viewport` of whatever framebuffer is bound (a window's
// default framebuffer, an offscreen target, an OpenXR swapchain image): sets
// the GL viewport and scissor to it so the clear of options.clear stays
// inside, draws, and leaves the scissor test off. The viewport stays set.
common::Status draw_eye(Renderer& renderer, const EyeView& eye, const LightSetup& light, const Viewport& viewport,
                        const DrawOptions& options = {});

// The desktop preview's eyes for a cyclopean orbit camera: parallel eyes
// `ipd_m` apart, converging (zero parallax) at the camera's target distance,
// each with the camera's vertical field of view and half of `viewport`.
std::array<EyeView, 2> side_by_side_eye_views(const OrbitCamera& camera, const Viewport& viewport,
                                              float ipd_m = StereoRig{}.ipd_m);

// Clears `viewport` to black, then draws eyes[0] into its left half and
// eyes[1] into its right half (draw_eye), and sets the GL viewport back to
// the whole of `viewport`. Both eyes are drawn even if the first fails; the
// first error is returned.
common::Status draw_stereo_side_by_side(Renderer& renderer, const std::array<EyeView, 2>& eyes,
                                        const LightSetup& light, const Viewport& viewport,
                                        const DrawOptions& options = {});

}  // namespace heritage::render
