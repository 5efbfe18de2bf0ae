// The GLFW input of one session window (the participant's or the
// console's): what its callbacks collected since the last frame, for the
// view that reads it, with ImGui fed alongside. And the console's own window.
#pragma once

#include <epoxy/gl.h>  // before GLFW, which would include GL/gl.h
#include <GLFW/glfw3.h>

#include <array>
#include <memory>
#include <vector>

#include "common/result.hpp"
#include "study/app/imgui_layer.hpp"

namespace heritage::study::app {

struct WindowInput {
  ImGuiLayer* layer = nullptr;
  bool route_to_imgui = true;  // false while the participant view owns the mouse (a trial)
  double cursor_x = 0, cursor_y = 0;
  bool left_down = false, right_down = false;
  double drag_dy = 0;           // left-drag, pixels since the last frame
  double orbit_dx = 0, orbit_dy = 0;
  double orbit_total = 0;       // pixels moved in the current right-drag
  int camera_checks = 0;        // right-drags released since the last frame
  double wheel = 0;             // notches since the last frame
  bool done_key = false;        // Enter or Space pressed
  // ImGui 1.86 samples key state once per frame, so a key pressed and
  // released within one frame would go unseen: such a release is held back
  // and delivered after the frame (clear_frame_input).
  std::vector<int> pressed_this_frame;
  std::vector<std::array<int, 4>> deferred_releases;  // key, scancode, action, mods
};

// Points the window's callbacks at `input` (which must outlive the window).
void install_callbacks(GLFWwindow* window, WindowInput* input);

// After a frame: delivers the held-back key releases, clears the per-frame counts.
void clear_frame_input(WindowInput& input);

// The console's own window (the participant window is a render::GlContext).
struct WindowDeleter {
  void operator()(GLFWwindow* w) const {
    if (w) glfwDestroyWindow(w);
  }
};
using WindowPtr = std::unique_ptr<GLFWwindow, WindowDeleter>;

common::Result<WindowPtr> create_console_window(int width_px, int height_px);

}  // namespace heritage::study::app
