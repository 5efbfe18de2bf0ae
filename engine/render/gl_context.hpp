// An OpenGL 4.5 core context and what it draws to by default: either a GLFW
// window (interactive, visible or hidden) or a surfaceless EGL context for
// offscreen rendering with no display at all. Functions are loaded by
// libepoxy. Exactly one owner per context; GL objects made under it must be
// destroyed before it. This is not the render loop (see FrameTimeLog) and it
// draws nothing itself.
#pragma once

#include <memory>
#include <string>

#include "common/log.hpp"
#include "common/result.hpp"

struct GLFWwindow;

namespace heritage::render {

enum class ContextBackend {
  egl_device,       // EGL_EXT_platform_device: a GPU with no display server
  egl_surfaceless,  // EGL_MESA_platform_surfaceless: Mesa (llvmpipe or a GPU)
  glfw_hidden,      // an invisible GLFW window (needs X11/Wayland, e.g. Xvfb)
  glfw_window,      // a visible GLFW window for interactive use
};

const char* to_string(ContextBackend backend);

struct WindowOptions {
  int width_px = 1280;
  int height_px = 720;
  std::string title = "Heritage";
  bool visible = true;
  bool vsync = true;
};

class GlContext {
 public:
  // An offscreen context: EGL (device, then surfaceless), then a hidden GLFW
  // window. Fails with a failure() naming every backend tried and why. The
  // environment variable HERITAGE_GL_BACKEND=egl|glfw restricts the choice.
  static common::Result<GlContext> create_offscreen(common::Log& log);
  // A GLFW window with a 4.5 core context (visible unless options say not).
  static common::Result<GlContext> create_window(const WindowOptions& options, common::Log& log);

  GlContext(GlContext&&) noexcept;
  GlContext& operator=(GlContext&&) noexcept;
  ~GlContext();

  ContextBackend backend() const;
  std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version() const;   // GL_VERSION
  // True when GL_RENDERER names a CPU rasterizer (llvmpipe, softpipe, swrast):
  // timings then measure the CPU, and benchmarks say so.
  bool is_software() const;

  GLFWwindow* window() const;  // null for EGL contexts
  void make_current() const;
  void swap_buffers() const;   // no-op for EGL (no default surface)
  bool should_close() const;   // window closed by the user; false for EGL

  struct Impl;

 private:
  explicit GlContext(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace heritage::render
