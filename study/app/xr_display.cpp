// XrDisplay (see xr_display.hpp), a little over 500 lines on purpose: the
// OpenXR chain it opens (instance, system, GLX binding, session, space,
// swapchains) is one set of handles that the opening, the state events and
// the frame loop all use; one file keeps them and their XrResult checks
// together rather than behind a private header.
#include "study/app/xr_display.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <thread>
#include <type_traits>
#include <vector>

#include "common/check.hpp"
#include "engine/render/gl_handle.hpp"

// OpenXR and GLX first (epoxy's glx.h stands in for GL/glx.h), then GLFW's native access.
#include "study/app/openxr_api.hpp"
#define GLFW_EXPOSE_NATIVE_X11
#define GLFW_EXPOSE_NATIVE_GLX
#include <GLFW/glfw3.h>
#include <GLFW/glfw3native.h>

namespace heritage::study::app {

namespace {

using common::Result;
using common::Status;

struct InstanceDeleter {
  void operator()(XrInstance h) const { xrDestroyInstance(h); }
};
struct SessionDeleter {
  void operator()(XrSession h) const { xrDestroySession(h); }
};
struct SpaceDeleter {
  void operator()(XrSpace h) const { xrDestroySpace(h); }
};
struct SwapchainDeleter {
  void operator()(XrSwapchain h) const { xrDestroySwapchain(h); }
};
// XrInstance etc. are pointers to incomplete structs on 64-bit platforms.
using InstancePtr = std::unique_ptr<std::remove_pointer_t<XrInstance>, InstanceDeleter>;
using SessionPtr = std::unique_ptr<std::remove_pointer_t<XrSession>, SessionDeleter>;
using SpacePtr = std::unique_ptr<std::remove_pointer_t<XrSpace>, SpaceDeleter>;
using SwapchainPtr = std::unique_ptr<std::remove_pointer_t<XrSwapchain>, SwapchainDeleter>;

render::FovAngles fov_of(const XrFovf& f) {
  return render::FovAngles{f.angleLeft, f.angleRight, f.angleUp, f.angleDown};
}

// The view matrix of an eye at `pose` (in the LOCAL space) on a scene placed by local_from_scene.
glm::mat4 eye_view_matrix(const XrPosef& pose, const glm::mat4& local_from_scene) {
  const glm::quat q(pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z);
  const glm::mat4 local_from_eye =
      glm::translate(glm::mat4(1.0f), glm::vec3(pose.position.x, pose.position.y, pose.position.z)) *
      glm::mat4_cast(q);
  return glm::inverse(local_from_eye) * local_from_scene;
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

struct XrDisplay::Impl {
  common::Log* log = nullptr;
  InstancePtr instance;
  XrSystemId system = XR_NULL_SYSTEM_ID;
  SessionPtr session;
  SpacePtr space;
  std::string space_name;
  XrEnvironmentBlendMode blend_mode = XR_ENVIRONMENT_BLEND_MODE_OPAQUE;
  XrSessionState state = XR_SESSION_STATE_UNKNOWN;
  bool running = false;
  bool lost = false;
  std::string lost_reason;
  std::string runtime, system_name;

  struct Eye {
    SwapchainPtr swapchain;
    std::vector<GLuint> images;
    glm::ivec2 size_px{0};
    render::GlFramebuffer framebuffer;
    render::GlRenderbuffer depth;
    bool acquired = false;
    bool drawn = false;
  };
  std::array<Eye, 2> eyes;
  std::array<XrView, 2> views{};
  XrTime display_time = 0;
  bool frame_began = false;
  bool frame_rendered = false;

  // One line for an XrResult failure (xrResultToString once there is an instance).
  std::string describe(const char* call, XrResult r) const {
    std::string name;
    if (instance) {
      char buffer[XR_MAX_RESULT_STRING_SIZE] = {};
      if (XR_SUCCEEDED(xrResultToString(instance.get(), r, buffer))) name = buffer;
    }
    if (name.empty()) name = xr_result_name(r);
    return std::string(call) + ": " + name;
  }
  // Failures are errors and make the session lost; XR_SESSION_LOSS_PENDING
  // (a success code) makes it lost too.
  Status check(const char* call, XrResult r) {
    if (r == XR_SESSION_LOSS_PENDING) mark_lost(std::string(call) + ": XR_SESSION_LOSS_PENDING");
    if (XR_SUCCEEDED(r)) return {};
    const std::string line = describe(call, r);
    mark_lost(line);
    return common::failure("", "", "OpenXR " + line);
  }
  void mark_lost(const std::string& why) {
    if (!lost) lost_reason = why;
    lost = true;
  }

  Status create_instance(const XrDisplayOptions& options);
  Status create_session(GLFWwindow* window);
  Status create_space();
  Status create_swapchains();
  Status on_state(XrSessionState s);
};

Status XrDisplay::Impl::create_instance(const XrDisplayOptions& options) {
  const char* extensions[] = {XR_KHR_OPENGL_ENABLE_EXTENSION_NAME};
  auto info = xr_struct<XrInstanceCreateInfo>(XR_TYPE_INSTANCE_CREATE_INFO);
  std::strncpy(info.applicationInfo.applicationName, options.application_name.c_str(),
               XR_MAX_APPLICATION_NAME_SIZE - 1);
  std::strncpy(info.applicationInfo.engineName, "heritage", XR_MAX_ENGINE_NAME_SIZE - 1);
  info.applicationInfo.applicationVersion = 1;
  info.applicationInfo.apiVersion = XR_MAKE_VERSION(1, 0, 0);
  info.enabledExtensionCount = 1;
  info.enabledExtensionNames = extensions;
  XrInstance handle = XR_NULL_HANDLE;
  const XrResult r = xrCreateInstance(&info, &handle);
  if (XR_FAILED(r)) return common::failure("", "", "no OpenXR runtime with " XR_KHR_OPENGL_ENABLE_EXTENSION_NAME " (" +
                                                       describe("xrCreateInstance", r) + ")");
  instance.reset(handle);
  auto props = xr_struct<XrInstanceProperties>(XR_TYPE_INSTANCE_PROPERTIES);
  HERITAGE_TRY(check("xrGetInstanceProperties", xrGetInstanceProperties(instance.get(), &props)));
  runtime = std::string(props.runtimeName) + " " + std::to_string(XR_VERSION_MAJOR(props.runtimeVersion)) + "." +
            std::to_string(XR_VERSION_MINOR(props.runtimeVersion)) + "." +
            std::to_string(XR_VERSION_PATCH(props.runtimeVersion));

  auto sys = xr_struct<XrSystemGetInfo>(XR_TYPE_SYSTEM_GET_INFO);
  sys.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
  if (XrResult s = xrGetSystem(instance.get(), &sys, &system); XR_FAILED(s))
    return common::failure("", "", "no head-mounted display (" + describe("xrGetSystem", s) + ") on " + runtime);
  auto sp = xr_struct<XrSystemProperties>(XR_TYPE_SYSTEM_PROPERTIES);
  HERITAGE_TRY(check("xrGetSystemProperties", xrGetSystemProperties(instance.get(), system, &sp)));
  system_name = sp.systemName;

  std::uint32_t n = 0;
  HERITAGE_TRY(check("xrEnumerateEnvironmentBlendModes",
                     xrEnumerateEnvironmentBlendModes(instance.get(), system, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO,
                                                      0, &n, nullptr)));
  std::vector<XrEnvironmentBlendMode> modes(n);
  HERITAGE_TRY(check("xrEnumerateEnvironmentBlendModes",
                     xrEnumerateEnvironmentBlendModes(instance.get(), system, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO,
                                                      n, &n, modes.data())));
  if (modes.empty()) return common::failure("", "", "OpenXR: the runtime offers no environment blend mode");
  blend_mode = std::find(modes.begin(), modes.end(), XR_ENVIRONMENT_BLEND_MODE_OPAQUE) != modes.end()
                   ? XR_ENVIRONMENT_BLEND_MODE_OPAQUE
                   : modes.front();
  return {};
}

Status XrDisplay::Impl::create_session(GLFWwindow* window) {
  // The spec requires asking for the GL requirements before xrCreateSession.
  PFN_xrGetOpenGLGraphicsRequirementsKHR requirements_fn = nullptr;
  HERITAGE_TRY(check("xrGetInstanceProcAddr(xrGetOpenGLGraphicsRequirementsKHR)",
                     xrGetInstanceProcAddr(instance.get(), "xrGetOpenGLGraphicsRequirementsKHR",
                                           reinterpret_cast<PFN_xrVoidFunction*>(&requirements_fn))));
  auto req = xr_struct<XrGraphicsRequirementsOpenGLKHR>(XR_TYPE_GRAPHICS_REQUIREMENTS_OPENGL_KHR);
  HERITAGE_TRY(check("xrGetOpenGLGraphicsRequirementsKHR", requirements_fn(instance.get(), system, &req)));
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  const XrVersion have = XR_MAKE_VERSION(major, minor, 0);
  if (have < req.minApiVersionSupported)
    return common::failure("", "", "OpenXR: the runtime needs OpenGL " +
                                       std::to_string(XR_VERSION_MAJOR(req.minApiVersionSupported)) + "." +
                                       std::to_string(XR_VERSION_MINOR(req.minApiVersionSupported)) +
                                       ", the window has " + std::to_string(major) + "." + std::to_string(minor));

  auto binding = xr_struct<XrGraphicsBindingOpenGLXlibKHR>(XR_TYPE_GRAPHICS_BINDING_OPENGL_XLIB_KHR);
  binding.xDisplay = glfwGetX11Display();
  binding.glxContext = glfwGetGLXContext(window);
  binding.glxDrawable = glfwGetGLXWindow(window);
  if (!binding.xDisplay || !binding.glxContext)
    return common::failure("", "", "OpenXR: the participant window has no GLX context on X11 (the GL binding needs one)");
  int fbconfig_id = 0;
  glXQueryContext(binding.xDisplay, binding.glxContext, GLX_FBCONFIG_ID, &fbconfig_id);
  const int attributes[] = {GLX_FBCONFIG_ID, fbconfig_id, 0};
  int count = 0;
  GLXFBConfig* configs = glXChooseFBConfig(binding.xDisplay, DefaultScreen(binding.xDisplay), attributes, &count);
  if (configs && count > 0) {
    binding.glxFBConfig = configs[0];
    if (XVisualInfo* vi = glXGetVisualFromFBConfig(binding.xDisplay, configs[0])) {
      binding.visualid = static_cast<std::uint32_t>(vi->visualid);
      XFree(vi);
    }
  }
  if (configs) XFree(configs);
  if (!binding.glxFBConfig)
    return common::failure("", "", "OpenXR: no GLX framebuffer configuration for the participant window's context");

  auto info = xr_struct<XrSessionCreateInfo>(XR_TYPE_SESSION_CREATE_INFO);
  info.next = &binding;
  info.systemId = system;
  XrSession handle = XR_NULL_HANDLE;
  HERITAGE_TRY(check("xrCreateSession", xrCreateSession(instance.get(), &info, &handle)));
  session.reset(handle);
  return {};
}

Status XrDisplay::Impl::create_space() {
  std::uint32_t n = 0;
  HERITAGE_TRY(check("xrEnumerateReferenceSpaces", xrEnumerateReferenceSpaces(session.get(), 0, &n, nullptr)));
  std::vector<XrReferenceSpaceType> types(n);
  HERITAGE_TRY(check("xrEnumerateReferenceSpaces", xrEnumerateReferenceSpaces(session.get(), n, &n, types.data())));
  auto has = [&](XrReferenceSpaceType t) { return std::find(types.begin(), types.end(), t) != types.end(); };
  auto info = xr_struct<XrReferenceSpaceCreateInfo>(XR_TYPE_REFERENCE_SPACE_CREATE_INFO);
  info.poseInReferenceSpace.orientation.w = 1.0f;
  if (has(XR_REFERENCE_SPACE_TYPE_LOCAL)) {
    info.referenceSpaceType = XR_REFERENCE_SPACE_TYPE_LOCAL;
    space_name = "LOCAL";
  } else if (has(XR_REFERENCE_SPACE_TYPE_STAGE)) {
    info.referenceSpaceType = XR_REFERENCE_SPACE_TYPE_STAGE;
    space_name = "STAGE";
  } else {
    return common::failure("", "", "OpenXR: the runtime offers neither a LOCAL nor a STAGE reference space");
  }
  XrSpace handle = XR_NULL_HANDLE;
  HERITAGE_TRY(check("xrCreateReferenceSpace", xrCreateReferenceSpace(session.get(), &info, &handle)));
  space.reset(handle);
  return {};
}

Status XrDisplay::Impl::create_swapchains() {
  std::uint32_t n = 0;
  HERITAGE_TRY(check("xrEnumerateViewConfigurationViews",
                     xrEnumerateViewConfigurationViews(instance.get(), system, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO,
                                                       0, &n, nullptr)));
  if (n != 2)
    return common::failure("", "", "OpenXR: the stereo view configuration has " + std::to_string(n) + " views, not 2");
  std::vector<XrViewConfigurationView> config(n, xr_struct<XrViewConfigurationView>(XR_TYPE_VIEW_CONFIGURATION_VIEW));
  HERITAGE_TRY(check("xrEnumerateViewConfigurationViews",
                     xrEnumerateViewConfigurationViews(instance.get(), system, XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO,
                                                       n, &n, config.data())));
  HERITAGE_TRY(check("xrEnumerateSwapchainFormats", xrEnumerateSwapchainFormats(session.get(), 0, &n, nullptr)));
  std::vector<std::int64_t> formats(n);
  HERITAGE_TRY(check("xrEnumerateSwapchainFormats", xrEnumerateSwapchainFormats(session.get(), n, &n, formats.data())));
  // The shaders write sRGB-encoded values (GL_FRAMEBUFFER_SRGB stays off), so
  // an sRGB image holds them as they are and the compositor decodes them.
  std::int64_t format = 0;
  for (std::int64_t want : {std::int64_t{GL_SRGB8_ALPHA8}, std::int64_t{GL_RGBA8}})
    if (format == 0 && std::find(formats.begin(), formats.end(), want) != formats.end()) format = want;
  if (format == 0) return common::failure("", "", "OpenXR: the runtime offers neither GL_SRGB8_ALPHA8 nor GL_RGBA8 images");
  for (std::size_t k = 0; k < 2; ++k) {
    Eye& e = eyes[k];
    e.size_px = {static_cast<int>(config[k].recommendedImageRectWidth),
                 static_cast<int>(config[k].recommendedImageRectHeight)};
    if (e.size_px.x <= 0 || e.size_px.y <= 0)
      return common::failure("", "", "OpenXR: the runtime recommends an empty eye image");
    auto info = xr_struct<XrSwapchainCreateInfo>(XR_TYPE_SWAPCHAIN_CREATE_INFO);
    info.usageFlags = XR_SWAPCHAIN_USAGE_COLOR_ATTACHMENT_BIT | XR_SWAPCHAIN_USAGE_TRANSFER_SRC_BIT;
    info.format = format;
    info.sampleCount = 1;
    info.width = static_cast<std::uint32_t>(e.size_px.x);
    info.height = static_cast<std::uint32_t>(e.size_px.y);
    info.faceCount = 1;
    info.arraySize = 1;
    info.mipCount = 1;
    XrSwapchain handle = XR_NULL_HANDLE;
    HERITAGE_TRY(check("xrCreateSwapchain", xrCreateSwapchain(session.get(), &info, &handle)));
    e.swapchain.reset(handle);
    std::uint32_t count = 0;
    HERITAGE_TRY(check("xrEnumerateSwapchainImages", xrEnumerateSwapchainImages(handle, 0, &count, nullptr)));
    std::vector<XrSwapchainImageOpenGLKHR> images(count, xr_struct<XrSwapchainImageOpenGLKHR>(XR_TYPE_SWAPCHAIN_IMAGE_OPENGL_KHR));
    HERITAGE_TRY(check("xrEnumerateSwapchainImages",
                       xrEnumerateSwapchainImages(handle, count, &count,
                                                  reinterpret_cast<XrSwapchainImageBaseHeader*>(images.data()))));
    for (const auto& img : images) e.images.push_back(img.image);
    e.framebuffer = render::GlFramebuffer::create();
    e.depth = render::GlRenderbuffer::create();
    glNamedRenderbufferStorage(e.depth.get(), GL_DEPTH_COMPONENT24, e.size_px.x, e.size_px.y);
    glNamedFramebufferRenderbuffer(e.framebuffer.get(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, e.depth.get());
  }
  return {};
}

Status XrDisplay::Impl::on_state(XrSessionState s) {
  state = s;
  switch (s) {
    case XR_SESSION_STATE_READY: {
      auto info = xr_struct<XrSessionBeginInfo>(XR_TYPE_SESSION_BEGIN_INFO);
      info.primaryViewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
      HERITAGE_TRY(check("xrBeginSession", xrBeginSession(session.get(), &info)));
      running = true;
      return {};
    }
    case XR_SESSION_STATE_STOPPING:
      running = false;
      return check("xrEndSession", xrEndSession(session.get()));
    case XR_SESSION_STATE_EXITING:
    case XR_SESSION_STATE_LOSS_PENDING:
      mark_lost("the runtime ended the headset session (" + xr_session_state_name(s) + ")");
      return {};
    default:
      return {};
  }
}

XrDisplay::XrDisplay(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Result<std::unique_ptr<XrDisplay>> XrDisplay::open(GLFWwindow* window, const XrDisplayOptions& options,
                                                   common::Log& log) {
  auto impl = std::make_unique<Impl>();
  impl->log = &log;
  HERITAGE_TRY(impl->create_instance(options));
  HERITAGE_TRY(impl->create_session(window));
  HERITAGE_TRY(impl->create_space());
  HERITAGE_TRY(impl->create_swapchains());
  std::unique_ptr<XrDisplay> display(new XrDisplay(std::move(impl)));
  const std::int64_t deadline_ns = steady_ns() + static_cast<std::int64_t>(options.ready_timeout_s * 1e9);
  while (!display->running()) {
    HERITAGE_TRY(display->poll_events());
    if (display->lost()) return common::failure("", "", "OpenXR: " + display->lost_reason());
    if (display->running()) break;
    if (steady_ns() > deadline_ns)
      return common::failure("", "", "OpenXR: the session did not become READY within " +
                                         std::to_string(options.ready_timeout_s) + " s (state " +
                                         xr_session_state_name(display->impl_->state) + "); is the headset connected?");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return display;
}

XrDisplay::~XrDisplay() {
  if (!impl_) return;
  Impl& m = *impl_;
  for (auto& e : m.eyes)
    if (e.acquired) {
      auto ri = xr_struct<XrSwapchainImageReleaseInfo>(XR_TYPE_SWAPCHAIN_IMAGE_RELEASE_INFO);
      xrReleaseSwapchainImage(e.swapchain.get(), &ri);
      e.acquired = false;
    }
  if (m.session && m.running && !m.lost) {
    // Ask the runtime to stop and follow it to STOPPING, briefly.
    if (XR_SUCCEEDED(xrRequestExitSession(m.session.get()))) {
      const std::int64_t deadline_ns = steady_ns() + 500'000'000;
      while (m.running && !m.lost && steady_ns() < deadline_ns) {
        if (!poll_events().ok()) break;
        if (m.running) std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    }
  }
  for (auto& e : m.eyes) {
    e.framebuffer.reset();
    e.depth.reset();
    e.swapchain.reset();
  }
  m.space.reset();
  m.session.reset();
  m.instance.reset();
}

Status XrDisplay::poll_events() {
  Impl& m = *impl_;
  for (int guard = 0; guard < 64; ++guard) {
    auto event = xr_struct<XrEventDataBuffer>(XR_TYPE_EVENT_DATA_BUFFER);
    const XrResult r = xrPollEvent(m.instance.get(), &event);
    if (r == XR_EVENT_UNAVAILABLE) return {};
    HERITAGE_TRY(m.check("xrPollEvent", r));
    switch (event.type) {
      case XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED: {
        const auto& changed = reinterpret_cast<const XrEventDataSessionStateChanged&>(event);
        HERITAGE_TRY(m.on_state(changed.state));
        break;
      }
      case XR_TYPE_EVENT_DATA_INSTANCE_LOSS_PENDING:
        m.mark_lost("the OpenXR runtime is going away (instance loss pending)");
        break;
      default:
        break;
    }
  }
  return {};
}

bool XrDisplay::running() const { return impl_->running; }
bool XrDisplay::lost() const { return impl_->lost; }
const std::string& XrDisplay::lost_reason() const { return impl_->lost_reason; }
std::string XrDisplay::runtime_name() const { return impl_->runtime; }
std::string XrDisplay::system_name() const { return impl_->system_name; }
glm::ivec2 XrDisplay::eye_size_px() const { return impl_->eyes[0].size_px; }

Result<XrFrame> XrDisplay::begin_frame(const glm::mat4& local_from_scene, float near_m, float far_m) {
  Impl& m = *impl_;
  XrFrame frame;
  if (m.lost || !m.running) return frame;
  auto wait = xr_struct<XrFrameWaitInfo>(XR_TYPE_FRAME_WAIT_INFO);
  auto fs = xr_struct<XrFrameState>(XR_TYPE_FRAME_STATE);
  HERITAGE_TRY(m.check("xrWaitFrame", xrWaitFrame(m.session.get(), &wait, &fs)));
  auto begin = xr_struct<XrFrameBeginInfo>(XR_TYPE_FRAME_BEGIN_INFO);
  HERITAGE_TRY(m.check("xrBeginFrame", xrBeginFrame(m.session.get(), &begin)));
  m.frame_began = true;
  m.frame_rendered = false;
  m.display_time = fs.predictedDisplayTime;
  for (auto& e : m.eyes) e.drawn = false;
  frame.began = true;
  frame.predicted_display_time_ns = fs.predictedDisplayTime;
  if (!fs.shouldRender) return frame;

  auto locate = xr_struct<XrViewLocateInfo>(XR_TYPE_VIEW_LOCATE_INFO);
  locate.viewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
  locate.displayTime = fs.predictedDisplayTime;
  locate.space = m.space.get();
  auto vs = xr_struct<XrViewState>(XR_TYPE_VIEW_STATE);
  std::uint32_t n = 0;
  m.views = {xr_struct<XrView>(XR_TYPE_VIEW), xr_struct<XrView>(XR_TYPE_VIEW)};
  HERITAGE_TRY(m.check("xrLocateViews", xrLocateViews(m.session.get(), &locate, &vs, 2, &n, m.views.data())));
  const XrViewStateFlags needed = XR_VIEW_STATE_ORIENTATION_VALID_BIT | XR_VIEW_STATE_POSITION_VALID_BIT;
  if (n != 2 || (vs.viewStateFlags & needed) != needed) return frame;  // no head pose: submit no layer
  frame.should_render = true;
  m.frame_rendered = true;
  for (std::size_t k = 0; k < 2; ++k) {
    frame.eyes[k] = render::eye_view(eye_view_matrix(m.views[k].pose, local_from_scene), fov_of(m.views[k].fov),
                                     near_m, far_m);
    frame.size_px[k] = m.eyes[k].size_px;
  }
  return frame;
}

Status XrDisplay::begin_eye(int k) {
  Impl& m = *impl_;
  CHECK(m.frame_rendered);
  Impl::Eye& e = m.eyes.at(static_cast<std::size_t>(k));
  auto ai = xr_struct<XrSwapchainImageAcquireInfo>(XR_TYPE_SWAPCHAIN_IMAGE_ACQUIRE_INFO);
  std::uint32_t index = 0;
  HERITAGE_TRY(m.check("xrAcquireSwapchainImage", xrAcquireSwapchainImage(e.swapchain.get(), &ai, &index)));
  e.acquired = true;
  auto wi = xr_struct<XrSwapchainImageWaitInfo>(XR_TYPE_SWAPCHAIN_IMAGE_WAIT_INFO);
  wi.timeout = 1'000'000'000;  // 1 s
  const XrResult waited = xrWaitSwapchainImage(e.swapchain.get(), &wi);
  if (waited == XR_TIMEOUT_EXPIRED) return m.check("xrWaitSwapchainImage", XR_ERROR_RUNTIME_FAILURE);
  HERITAGE_TRY(m.check("xrWaitSwapchainImage", waited));
  if (index >= e.images.size()) return m.check("xrAcquireSwapchainImage", XR_ERROR_RUNTIME_FAILURE);
  glNamedFramebufferTexture(e.framebuffer.get(), GL_COLOR_ATTACHMENT0, e.images[index], 0);
  if (glCheckNamedFramebufferStatus(e.framebuffer.get(), GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    return common::failure("", "", "OpenXR: eye " + std::to_string(k) + "'s swapchain image is not a complete framebuffer");
  glBindFramebuffer(GL_FRAMEBUFFER, e.framebuffer.get());
  glViewport(0, 0, e.size_px.x, e.size_px.y);
  return {};
}

Status XrDisplay::end_eye(int k, const glm::ivec4& mirror_rect_px) {
  Impl& m = *impl_;
  Impl::Eye& e = m.eyes.at(static_cast<std::size_t>(k));
  CHECK(e.acquired);
  if (mirror_rect_px.z > 0 && mirror_rect_px.w > 0) {
    // Fit the eye's image into the rectangle, keeping its aspect.
    const float scale = std::min(static_cast<float>(mirror_rect_px.z) / static_cast<float>(e.size_px.x),
                                 static_cast<float>(mirror_rect_px.w) / static_cast<float>(e.size_px.y));
    const int w = static_cast<int>(static_cast<float>(e.size_px.x) * scale);
    const int h = static_cast<int>(static_cast<float>(e.size_px.y) * scale);
    const int x = mirror_rect_px.x + (mirror_rect_px.z - w) / 2;
    const int y = mirror_rect_px.y + (mirror_rect_px.w - h) / 2;
    glBlitNamedFramebuffer(e.framebuffer.get(), 0, 0, 0, e.size_px.x, e.size_px.y, x, y, x + w, y + h,
                           GL_COLOR_BUFFER_BIT, GL_LINEAR);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  auto ri = xr_struct<XrSwapchainImageReleaseInfo>(XR_TYPE_SWAPCHAIN_IMAGE_RELEASE_INFO);
  e.acquired = false;
  HERITAGE_TRY(m.check("xrReleaseSwapchainImage", xrReleaseSwapchainImage(e.swapchain.get(), &ri)));
  e.drawn = true;
  return {};
}

Status XrDisplay::end_frame() {
  Impl& m = *impl_;
  CHECK(m.frame_began);
  m.frame_began = false;
  std::array<XrCompositionLayerProjectionView, 2> views{};
  auto layer = xr_struct<XrCompositionLayerProjection>(XR_TYPE_COMPOSITION_LAYER_PROJECTION);
  const XrCompositionLayerBaseHeader* layers[] = {reinterpret_cast<const XrCompositionLayerBaseHeader*>(&layer)};
  const bool both = m.frame_rendered && m.eyes[0].drawn && m.eyes[1].drawn;
  if (both) {
    for (std::size_t k = 0; k < 2; ++k) {
      views[k] = xr_struct<XrCompositionLayerProjectionView>(XR_TYPE_COMPOSITION_LAYER_PROJECTION_VIEW);
      views[k].pose = m.views[k].pose;
      views[k].fov = m.views[k].fov;
      views[k].subImage.swapchain = m.eyes[k].swapchain.get();
      views[k].subImage.imageRect.offset = {0, 0};
      views[k].subImage.imageRect.extent = {m.eyes[k].size_px.x, m.eyes[k].size_px.y};
      views[k].subImage.imageArrayIndex = 0;
    }
    layer.space = m.space.get();
    layer.viewCount = 2;
    layer.views = views.data();
  }
  auto info = xr_struct<XrFrameEndInfo>(XR_TYPE_FRAME_END_INFO);
  info.displayTime = m.display_time;
  info.environmentBlendMode = m.blend_mode;
  info.layerCount = both ? 1 : 0;
  info.layers = both ? layers : nullptr;
  return m.check("xrEndFrame", xrEndFrame(m.session.get(), &info));
}

}  // namespace heritage::study::app
