// One Dear ImGui context bound to one GLFW window (with its own GL context),
// so the participant window and the experimenter console can each draw
// ImGui without sharing ImGui's implicit "current context": every call that
// needs it makes its own context current first. GLFW callbacks are not
// installed by the backend; WindowEvents (window_events.hpp) forwards each
// window's input to its layer. Render thread only.
#pragma once

#include <memory>

#include "common/result.hpp"

struct GLFWwindow;
struct ImGuiContext;

namespace heritage::study::app {

class ImGuiLayer {
 public:
  // The window's GL context must be current.
  static common::Result<std::unique_ptr<ImGuiLayer>> create(GLFWwindow* window);
  ~ImGuiLayer();  // makes the window's context current to free its GL objects
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  void make_current() const;  // this ImGui context (not GL)
  void begin_frame();         // makes both contexts current and starts an ImGui frame
  void end_frame();           // renders the frame's draw lists into the bound framebuffer

  bool wants_mouse() const;
  bool wants_keyboard() const;

  // Input forwarding (from the window's GLFW callbacks).
  void on_mouse_button(int button, int action, int mods);
  void on_scroll(double dx, double dy);
  void on_key(int key, int scancode, int action, int mods);
  void on_char(unsigned int c);
  void on_focus(int focused);
  void on_cursor_enter(int entered);

  GLFWwindow* window() const { return window_; }

 private:
  ImGuiLayer(GLFWwindow* window, ImGuiContext* context) : window_(window), context_(context) {}
  GLFWwindow* window_;
  ImGuiContext* context_;
  bool platform_ = false, renderer_ = false;
};

}  // namespace heritage::study::app
