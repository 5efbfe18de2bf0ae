#include "study/app/window_input.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace heritage::study::app {

namespace {

WindowInput* input_of(GLFWwindow* w) { return static_cast<WindowInput*>(glfwGetWindowUserPointer(w)); }

}  // namespace

void install_callbacks(GLFWwindow* window, WindowInput* input) {
  glfwSetWindowUserPointer(window, input);
  glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) {
    WindowInput* in = input_of(w);
    if (in->left_down) in->drag_dy += y - in->cursor_y;
    if (in->right_down) {
      in->orbit_dx += x - in->cursor_x;
      in->orbit_dy += y - in->cursor_y;
      in->orbit_total += std::fabs(x - in->cursor_x) + std::fabs(y - in->cursor_y);
    }
    in->cursor_x = x;
    in->cursor_y = y;
  });
  glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int mods) {
    WindowInput* in = input_of(w);
    if (in->layer && in->route_to_imgui) in->layer->on_mouse_button(button, action, mods);
    const bool down = action == GLFW_PRESS;
    if (button == GLFW_MOUSE_BUTTON_LEFT) in->left_down = down;
    if (button == GLFW_MOUSE_BUTTON_RIGHT) {
      if (!down && in->right_down && in->orbit_total >= 3.0) ++in->camera_checks;
      if (down) in->orbit_total = 0;
      in->right_down = down;
    }
  });
  glfwSetScrollCallback(window, [](GLFWwindow* w, double dx, double dy) {
    WindowInput* in = input_of(w);
    if (in->layer && in->route_to_imgui) in->layer->on_scroll(dx, dy);
    in->wheel += dy;
  });
  glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int scancode, int action, int mods) {
    WindowInput* in = input_of(w);
    if (action == GLFW_PRESS) in->pressed_this_frame.push_back(key);
    const bool fast = action == GLFW_RELEASE && std::find(in->pressed_this_frame.begin(), in->pressed_this_frame.end(),
                                                          key) != in->pressed_this_frame.end();
    if (fast) in->deferred_releases.push_back({key, scancode, action, mods});
    else if (in->layer) in->layer->on_key(key, scancode, action, mods);
    if (action == GLFW_PRESS && (key == GLFW_KEY_ENTER || key == GLFW_KEY_KP_ENTER || key == GLFW_KEY_SPACE))
      in->done_key = true;
  });
  glfwSetCharCallback(window, [](GLFWwindow* w, unsigned int c) {
    WindowInput* in = input_of(w);
    if (in->layer) in->layer->on_char(c);
  });
  glfwSetWindowFocusCallback(window, [](GLFWwindow* w, int focused) {
    WindowInput* in = input_of(w);
    if (in->layer) in->layer->on_focus(focused);
  });
  glfwSetCursorEnterCallback(window, [](GLFWwindow* w, int entered) {
    WindowInput* in = input_of(w);
    if (in->layer) in->layer->on_cursor_enter(entered);
  });
}

void clear_frame_input(WindowInput& in) {
  in.pressed_this_frame.clear();
  for (const auto& k : in.deferred_releases)
    if (in.layer) in.layer->on_key(k[0], k[1], k[2], k[3]);
  in.deferred_releases.clear();
  in.drag_dy = in.orbit_dx = in.orbit_dy = in.wheel = 0;
  in.camera_checks = 0;
  in.done_key = false;
}

common::Result<WindowPtr> create_console_window(int width_px, int height_px) {
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  WindowPtr w(glfwCreateWindow(width_px, height_px, "Heritage - experimenter console", nullptr, nullptr));
  if (!w) {
    const char* description = nullptr;
    glfwGetError(&description);
    return common::failure("", "", std::string("could not open the experimenter console window: ") +
                                       (description ? description : "unknown GLFW error"));
  }
  return w;
}

}  // namespace heritage::study::app
