// The vr_stereo condition's headset display: an OpenXR session (through
// Debian's OpenXR loader) bound to the participant window's GLX context. It
// owns the instance (XR_KHR_opengl_enable), the head-mounted system, the
// session, a LOCAL reference space (STAGE where LOCAL is missing) and one
// swapchain per eye, runs the frame loop (xrWaitFrame paces it, xrBeginFrame,
// xrLocateViews, one projection layer per xrEndFrame) and follows the
// session's state events (READY: begin, STOPPING: end, EXITING or
// LOSS_PENDING or a lost instance: lost(), after which the caller falls back
// to the desktop side-by-side preview). It is not a renderer: the caller
// draws each eye with the EyeView it is given into the framebuffer it binds.
// Every OpenXR failure becomes one line naming the call and its XrResult.
//
// Per frame, on the render thread with the window's context current:
//   if (!xr.poll_events().ok() || xr.lost()) -> fall back
//   auto f = xr.begin_frame(local_from_scene, near_m, far_m);
//   if (f->began && f->should_render) for (k : {0, 1}) {
//     xr.begin_eye(k); draw(f->eyes[k]); xr.end_eye(k, mirror rectangle); }
//   if (f->began) xr.end_frame();
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "common/log.hpp"
#include "common/result.hpp"
#include "engine/render/stereo.hpp"

struct GLFWwindow;

namespace heritage::study::app {

struct XrDisplayOptions {
  std::string application_name = "Heritage";
  // How long begin_frame may wait for the session to become READY after the
  // display opens before open() gives up [s] (a runtime without a headset
  // never sends READY).
  double ready_timeout_s = 5.0;
};

// One frame as the runtime predicts it.
struct XrFrame {
  bool began = false;          // xrBeginFrame was called: end_frame() must follow
  bool should_render = false;  // the runtime shows this frame (session visible)
  std::int64_t predicted_display_time_ns = 0;  // XrTime
  std::array<render::EyeView, 2> eyes;         // left (0) and right (1), scene frame
  std::array<glm::ivec2, 2> size_px{};         // each eye's image
};

class XrDisplay {
 public:
  // Opens the whole chain and waits (polling events) until the session is
  // running. A failure means "no usable OpenXR runtime or headset here": its
  // reason is one line, e.g. "xrCreateInstance: XR_ERROR_RUNTIME_UNAVAILABLE".
  // The window's context must be current and GLX (GLFW's default on X11).
  static common::Result<std::unique_ptr<XrDisplay>> open(GLFWwindow* window, const XrDisplayOptions& options,
                                                         common::Log& log);
  ~XrDisplay();  // ends a running session and destroys everything (context current)
  XrDisplay(const XrDisplay&) = delete;
  XrDisplay& operator=(const XrDisplay&) = delete;

  // Drains the runtime's events and follows the session state. A failure is
  // an OpenXR error; lost() then holds too.
  common::Status poll_events();
  bool running() const;  // between xrBeginSession and xrEndSession
  // The session cannot go on (EXITING, LOSS_PENDING, instance loss, or an
  // OpenXR error); lost_reason() says which, in one line.
  bool lost() const;
  const std::string& lost_reason() const;

  std::string runtime_name() const;  // "<runtime> <version>"
  std::string system_name() const;
  glm::ivec2 eye_size_px() const;    // the runtime's recommended image size per eye

  // xrWaitFrame (blocks until the runtime wants the next frame), xrBeginFrame
  // and xrLocateViews. The eye views are view = eye_from_local *
  // local_from_scene: local_from_scene places the scene in the LOCAL space
  // (the OpenGL-convention view matrix of where the head starts, e.g. the
  // task's camera). near_m / far_m bound each eye's projection.
  common::Result<XrFrame> begin_frame(const glm::mat4& local_from_scene, float near_m, float far_m);
  // Acquires and waits for eye k's swapchain image and binds a framebuffer
  // on it (with a depth buffer) and the viewport to the whole image.
  common::Status begin_eye(int k);
  // Copies eye k's image into mirror_rect_px (x, y, w, h) of the window's
  // default framebuffer when w > 0, then releases the image.
  common::Status end_eye(int k, const glm::ivec4& mirror_rect_px);
  // xrEndFrame with one projection layer of the eyes drawn this frame (none
  // when the frame was not rendered).
  common::Status end_frame();

  struct Impl;

 private:
  explicit XrDisplay(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace heritage::study::app
