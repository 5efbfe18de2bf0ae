#include "engine/render/gl_context.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdlib>
#include <cstring>
#include <string_view>
#include <vector>

namespace heritage::render {

const char* to_string(ContextBackend backend) {
  switch (backend) {
    case ContextBackend::egl_device: return "egl_device";
    case ContextBackend::egl_surfaceless: return "egl_surfaceless";
    case ContextBackend::glfw_hidden: return "glfw_hidden";
    case ContextBackend::glfw_window: return "glfw_window";
  }
  return "unknown";
}

namespace {
void release_egl(GlContext::Impl& impl);
}  // namespace

struct GlContext::Impl {
  ContextBackend backend = ContextBackend::egl_surfaceless;
  // EGL state (backend egl_*).
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  // GLFW state (backend glfw_*); this owner called glfwInit and terminates it.
  GLFWwindow* window = nullptr;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    release_egl(*this);
    if (window != nullptr) {
      glfwDestroyWindow(window);
      glfwTerminate();
    }
  }
};

namespace {

void release_egl(GlContext::Impl& impl) {
  if (impl.context != EGL_NO_CONTEXT) {
    eglMakeCurrent(impl.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(impl.display, impl.context);
    impl.context = EGL_NO_CONTEXT;
  }
  if (impl.display != EGL_NO_DISPLAY) {
    // No eglTerminate: an EGL display is one per platform and process, shared
    // with every other context on it, so one owner must not tear it down.
    eglReleaseThread();
    impl.display = EGL_NO_DISPLAY;
  }
}

bool has_extension(const char* list, std::string_view name) {
  if (list == nullptr) return false;
  std::string_view all(list);
  std::size_t pos = 0;
  while (pos < all.size()) {
    std::size_t end = all.find(' ', pos);
    if (end == std::string_view::npos) end = all.size();
    if (all.substr(pos, end - pos) == name) return true;
    pos = end + 1;
  }
  return false;
}

std::string egl_error_text(const char* what) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s failed (EGL error 0x%04x)", what, static_cast<unsigned>(eglGetError()));
  return buf;
}

// Makes a 4.5 core context current on display, with no surface. Returns the
// empty string on success, else why not.
std::string make_egl_context(GlContext::Impl& impl, EGLDisplay display) {
  impl.display = display;
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) {
    impl.display = EGL_NO_DISPLAY;
    return egl_error_text("eglInitialize");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) return egl_error_text("eglBindAPI(EGL_OPENGL_API)");
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(display, config_attribs, &config, 1, &count) || count == 0) {
    // Surfaceless contexts need no config when EGL_KHR_no_config_context exists.
    if (!has_extension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_no_config_context"))
      return "no EGL config with OpenGL support";
    config = EGL_NO_CONFIG_KHR;
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_NONE};
  impl.context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
  if (impl.context == EGL_NO_CONTEXT) return egl_error_text("eglCreateContext(4.5 core)");
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl.context))
    return egl_error_text("eglMakeCurrent(surfaceless)");
  return {};
}

std::string try_egl(GlContext::Impl& impl, ContextBackend backend) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (backend == ContextBackend::egl_device) {
    if (!has_extension(client, "EGL_EXT_platform_device") || !has_extension(client, "EGL_EXT_device_enumeration"))
      return "EGL_EXT_platform_device not offered";
    EGLDeviceEXT devices[8];
    EGLint n = 0;
    if (!eglQueryDevicesEXT(8, devices, &n) || n == 0) return "no EGL devices";
    std::string why;
    for (EGLint i = 0; i < n; ++i) {
      // Mesa lists its software rasterizer as a device too; prefer real GPUs
      // here and leave software to the surfaceless platform.
      const char* exts = eglQueryDeviceStringEXT(devices[i], EGL_EXTENSIONS);
      if (has_extension(exts, "EGL_MESA_device_software")) continue;
      EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
      if (display == EGL_NO_DISPLAY) continue;
      why = make_egl_context(impl, display);
      if (why.empty()) return {};
      release_egl(impl);
    }
    return why.empty() ? "no hardware EGL device" : why;
  }
  if (!has_extension(client, "EGL_MESA_platform_surfaceless")) return "EGL_MESA_platform_surfaceless not offered";
  EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) return egl_error_text("eglGetPlatformDisplay(surfaceless)");
  return make_egl_context(impl, display);
}

std::string try_glfw(GlContext::Impl& impl, const WindowOptions& options) {
  if (!glfwInit()) {
    const char* description = nullptr;
    glfwGetError(&description);
    return std::string("glfwInit failed: ") + (description ? description : "no display?");
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_FALSE);  // the shaders encode sRGB themselves
  impl.window = glfwCreateWindow(options.width_px, options.height_px, options.title.c_str(), nullptr, nullptr);
  if (impl.window == nullptr) {
    const char* description = nullptr;
    glfwGetError(&description);
    glfwTerminate();
    return std::string("glfwCreateWindow(4.5 core) failed: ") + (description ? description : "unknown");
  }
  glfwMakeContextCurrent(impl.window);
  glfwSwapInterval(options.vsync ? 1 : 0);
  impl.backend = options.visible ? ContextBackend::glfw_window : ContextBackend::glfw_hidden;
  return {};
}

bool version_ok() { return epoxy_gl_version() >= 45; }

}  // namespace

GlContext::GlContext(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GlContext::GlContext(GlContext&&) noexcept = default;
GlContext& GlContext::operator=(GlContext&&) noexcept = default;
GlContext::~GlContext() = default;

common::Result<GlContext> GlContext::create_offscreen(common::Log& log) {
  const char* env = std::getenv("HERITAGE_GL_BACKEND");
  const std::string_view only = env ? env : "";
  const bool allow_egl = only.empty() || only == "egl";
  const bool allow_glfw = only.empty() || only == "glfw";
  std::string tried;
  auto note = [&](const char* name, const std::string& why) {
    if (!tried.empty()) tried += "; ";
    tried += std::string(name) + ": " + why;
  };
  if (allow_egl) {
    for (ContextBackend b : {ContextBackend::egl_device, ContextBackend::egl_surfaceless}) {
      auto impl = std::make_unique<Impl>();
      impl->backend = b;
      std::string why = try_egl(*impl, b);
      if (why.empty() && !version_ok()) why = "context is not OpenGL 4.5";
      if (why.empty()) {
        GlContext ctx(std::move(impl));
        log.info("render: offscreen context " + std::string(to_string(b)) + " on " + ctx.renderer());
        return ctx;
      }
      note(to_string(b), why);
    }
  }
  if (allow_glfw) {
    auto impl = std::make_unique<Impl>();
    WindowOptions hidden;
    hidden.visible = false;
    hidden.width_px = 64;
    hidden.height_px = 64;
    hidden.vsync = false;
    std::string why = try_glfw(*impl, hidden);
    if (why.empty() && !version_ok()) why = "context is not OpenGL 4.5";
    if (why.empty()) {
      GlContext ctx(std::move(impl));
      log.info("render: offscreen context glfw_hidden on " + ctx.renderer());
      return ctx;
    }
    note("glfw_hidden", why);
  }
  if (tried.empty()) return common::bad_input("HERITAGE_GL_BACKEND", "", "must be egl or glfw");
  return common::failure("", "", "no OpenGL 4.5 core context: " + tried);
}

common::Result<GlContext> GlContext::create_window(const WindowOptions& options, common::Log& log) {
  auto impl = std::make_unique<Impl>();
  std::string why = try_glfw(*impl, options);
  if (why.empty() && !version_ok()) why = "context is not OpenGL 4.5";
  if (!why.empty()) return common::failure("", "", "no OpenGL 4.5 core window: " + why);
  GlContext ctx(std::move(impl));
  log.info("render: window context on " + ctx.renderer());
  return ctx;
}

ContextBackend GlContext::backend() const { return impl_->backend; }

std::string GlContext::renderer() const {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "";
}

std::string GlContext::version() const {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return s ? s : "";
}

bool GlContext::is_software() const {
  const std::string r = renderer();
  return r.find("llvmpipe") != std::string::npos || r.find("softpipe") != std::string::npos ||
         r.find("swrast") != std::string::npos;
}

GLFWwindow* GlContext::window() const { return impl_->window; }

void GlContext::make_current() const {
  if (impl_->window != nullptr) {
    glfwMakeContextCurrent(impl_->window);
  } else {
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context);
  }
}

void GlContext::swap_buffers() const {
  if (impl_->window != nullptr) glfwSwapBuffers(impl_->window);
}

bool GlContext::should_close() const {
  return impl_->window != nullptr && glfwWindowShouldClose(impl_->window);
}

}  // namespace heritage::render
