// The live visual arm's mouse mapping (also used, to move the hand, on the
// simulated Touch). It is documented here because it is part of the method:
//
//   Embroidery: the needle tip follows the cursor on the fabric plane (the
//     point of the hoop's plane under the cursor). Its height above the
//     fabric starts at kHoverHeight_m; each wheel notch moves it by
//     MouseMapping::kWheelStep_m (0.25 mm; towards you/up raises it), and a
//     left-drag moves it by kDragStep_m per pixel (drag down pushes it in)
//     while the tip stays where the drag began on the plane.
//   Glazing: the brush tip follows the cursor on the vertical plane through
//     the turntable's axis that faces the camera; its distance towards the
//     camera is set the same way (wheel notches of 0.25 mm, left-drag
//     0.05 mm per pixel; wheel up brings the brush towards you). Held on the
//     vase's outline at offset 0 the brush touches the surface.
//   Both: a right-drag orbits the camera (0.005 rad per pixel), which counts
//     as one camera check when the button is released; Enter or Space
//     presses the "done" button (engine::button_done).
//
// The positions this produces go through engine::haptics::MouseMapping (the
// mouse's resolution) in MouseDevice, like the simulated participants'.
// Pure math: no GL, no GLFW.
#pragma once

#include <optional>

#include <glm/glm.hpp>

#include "engine/render/orbit_camera.hpp"
#include "engine/scene/scene.hpp"

namespace heritage::study::app {

class MouseControl {
 public:
  static constexpr double kHoverHeight_m = 3e-3;      // [m] needle tip above the fabric at the start
  static constexpr double kDragStep_m = 0.05e-3;      // [m] per pixel of left-drag
  static constexpr double kMinOffset_m = -15e-3;      // [m] clamp of the depth/distance offset
  static constexpr double kMaxOffset_m = 40e-3;
  static constexpr float kOrbit_rad_per_px = 0.005f;

  // camera: the task's initial view; viewport: the participant view's size
  // in pixels (one eye's half in the stereo preview).
  MouseControl(const engine::Scene& scene, const render::OrbitCamera& camera, int viewport_width_px,
               int viewport_height_px);

  void set_viewport(int width_px, int height_px);
  // Cursor in viewport pixels (origin top left).
  void cursor(double x_px, double y_px);
  void wheel(double notches);            // + towards the viewer / up
  void left_drag(double dy_px);          // + (down the screen) pushes in
  void right_drag(double dx_px, double dy_px);  // orbits the camera
  void set_offset_m(double offset_m);

  glm::dvec3 hand_m() const { return hand_m_; }
  double offset_m() const { return offset_m_; }
  const render::OrbitCamera& camera() const { return camera_; }
  float aspect() const { return static_cast<float>(width_px_) / static_cast<float>(height_px_); }

  // Where a scene point appears in the viewport [px, origin top left]; for
  // tests that drive the window, and for the on-screen target markers.
  glm::dvec2 viewport_px_of(const glm::dvec3& point_m) const;
  // The working plane: its origin, its normal (towards the camera for
  // glazing, +y for embroidery) and its screen-right axis.
  glm::dvec3 plane_origin_m() const { return plane_origin_m_; }
  glm::dvec3 plane_normal() const;
  glm::dvec3 plane_right() const;

 private:
  std::optional<glm::dvec3> plane_hit(double x_px, double y_px) const;
  void update_hand();

  bool glazing_ = false;
  glm::dvec3 plane_origin_m_{0.0};
  render::OrbitCamera camera_;
  int width_px_ = 1, height_px_ = 1;
  double cursor_x_px_ = 0, cursor_y_px_ = 0;
  bool have_cursor_ = false;
  glm::dvec3 plane_point_m_{0.0};
  double offset_m_ = 0;
  glm::dvec3 hand_m_{0.0};
};

}  // namespace heritage::study::app
