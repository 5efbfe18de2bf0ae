// The experimenter console of `heritage session run`: a second GLFW window
// with Dear ImGui. Its controls (at the fixed places of console_layout.hpp)
// become ConsoleRequests for the app to carry out; below them, the
// participant's condition and progress, the device, the servo loop's and
// the display's timing, Safety and passivity, and the logger's drops.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/result.hpp"
#include "engine/render/gl_context.hpp"
#include "study/app/device_link.hpp"
#include "study/app/frame_timing.hpp"
#include "study/app/headset.hpp"
#include "study/app/imgui_layer.hpp"
#include "study/app/screenshots.hpp"
#include "study/app/session_controller.hpp"
#include "study/app/window_input.hpp"

namespace heritage::study::app {

// What the console's buttons asked for since the app last took them.
struct ConsoleRequests {
  bool start = false, pause = false, resume = false, end_trial = false;
  bool abort = false, withdraw = false, abort_task = false;
};

class ConsoleView {
 public:
  // Opens the window beside the participant's (x_px from the left), with
  // its own ImGui layer; the participant's context is current again after.
  static common::Result<std::unique_ptr<ConsoleView>> open(int x_px, render::GlContext& participant,
                                                           const SessionController& controller,
                                                           const DeviceLink& link, Screenshots& screenshots);
  ~ConsoleView();

  bool should_close() const { return glfwWindowShouldClose(window_.get()); }
  // One frame; the headset (if any) for its display line.
  void frame(FrameTiming& timing, const Headset* headset);

  ConsoleRequests take_requests() { return std::exchange(requests_, {}); }
  // The reason typed for abort task, abort and withdraw ("" when none).
  std::string reason() const { return reason_; }
  void clear_reason() { reason_[0] = '\0'; }
  // The line under the controls.
  void set_message(std::string message) { message_ = std::move(message); }

 private:
  ConsoleView(render::GlContext& participant, const SessionController& controller, const DeviceLink& link,
              Screenshots& screenshots)
      : participant_(participant), controller_(controller), link_(link), screenshots_(screenshots) {}
  void controls(const LiveStatus& status);
  void status_lines(const LiveStatus& status, const Headset* headset);

  render::GlContext& participant_;
  const SessionController& controller_;
  const DeviceLink& link_;
  Screenshots& screenshots_;
  WindowPtr window_;
  WindowInput input_;
  std::unique_ptr<ImGuiLayer> ui_;
  ConsoleRequests requests_;
  char reason_[256] = "";
  std::string message_;
  std::vector<float> force_plot_ = std::vector<float>(240, 0.0f);
  std::size_t force_plot_next_ = 0;
};

}  // namespace heritage::study::app
