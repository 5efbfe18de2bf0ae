// A fake OpenXR runtime for the session app's tests: a shared library the
// real OpenXR loader loads through a runtime manifest (XR_RUNTIME_JSON). It
// implements just what study/app/xr_display uses: the loader negotiation,
// an instance with XR_KHR_opengl_enable, one head-mounted system with the
// primary stereo view configuration (fake_openxr_views.hpp), a session on the
// app's current GLX context, LOCAL/VIEW reference spaces, swapchains whose
// images are real GL textures made in the app's context, xrWaitFrame paced
// at 90 Hz, xrLocateViews, and the session state events. It checks the call
// order a runtime may rely on and writes what the app did (frames, layers,
// submitted poses and FOVs, how many colours each eye's image held) as JSON
// to $HERITAGE_FAKE_XR_REPORT. With $HERITAGE_FAKE_XR_LOSS_AFTER_FRAMES=N
// it sends LOSS_PENDING after the N-th frame that carried a projection layer.
//
// One file of about 800 lines on purpose: it is one shared library whose
// entry points the loader resolves by name through the table at its end
// (xrGetInstanceProcAddr), and the runtime's objects (Instance, Session,
// Swapchain, Space) with their call-order checks are used by nearly every
// entry point; split, they would need a private header shared by all parts.
#include "study/app/openxr_api.hpp"

#include <time.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <memory>
#include <string>
#include <unordered_set>
#include <vector>

#include "tests/app/fake_openxr/fake_openxr_views.hpp"

// The loader <-> runtime negotiation ABI (the OpenXR loader specification;
// Debian's 1.0.20 SDK does not install its header).
extern "C" {
enum FakeXrLoaderInterfaceStructs : std::uint32_t {
  kLoaderInterfaceStructUninitialized = 0,
  kLoaderInterfaceStructLoaderInfo = 1,
  kLoaderInterfaceStructApiLayerRequest = 2,
  kLoaderInterfaceStructRuntimeRequest = 3,
};
struct FakeXrNegotiateLoaderInfo {
  FakeXrLoaderInterfaceStructs structType;
  std::uint32_t structVersion;
  std::size_t structSize;
  std::uint32_t minInterfaceVersion;
  std::uint32_t maxInterfaceVersion;
  XrVersion minApiVersion;
  XrVersion maxApiVersion;
};
struct FakeXrNegotiateRuntimeRequest {
  FakeXrLoaderInterfaceStructs structType;
  std::uint32_t structVersion;
  std::size_t structSize;
  std::uint32_t runtimeInterfaceVersion;
  XrVersion runtimeApiVersion;
  PFN_xrGetInstanceProcAddr getInstanceProcAddr;
};
__attribute__((visibility("default"))) XrResult xrNegotiateLoaderRuntimeInterface(
    const FakeXrNegotiateLoaderInfo* loaderInfo, FakeXrNegotiateRuntimeRequest* runtimeRequest);
}

namespace {

namespace fx = heritage::testing::fake_xr;
using heritage::study::app::xr_struct;
using nlohmann::json;

constexpr std::uint32_t kLoaderRuntimeInterfaceVersion = 1;
constexpr XrSystemId kSystemId = 0x4854;  // any nonzero value

std::int64_t now_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

json pose_json(const XrPosef& p) {
  return {{"position_m", {p.position.x, p.position.y, p.position.z}},
          {"orientation_xyzw", {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w}}};
}
json fov_json(const XrFovf& f) { return {f.angleLeft, f.angleRight, f.angleUp, f.angleDown}; }

bool same_pose(const XrPosef& a, const XrPosef& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
bool same_fov(const XrFovf& a, const XrFovf& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct Instance;

struct Swapchain {
  static constexpr std::uint64_t kMagic = 0x4845524954534331;
  std::uint64_t magic = kMagic;
  ~Swapchain() { magic = 0; }
  Instance* instance = nullptr;
  std::int64_t format = 0;
  int width = 0, height = 0;
  std::vector<GLuint> textures;
  std::deque<std::uint32_t> acquired;  // in acquire order
  bool waited = false;
  std::uint32_t next = 0;
  std::int64_t last_released = -1;
};

struct Session {
  static constexpr std::uint64_t kMagic = 0x4845524954535331;
  std::uint64_t magic = kMagic;
  ~Session() { magic = 0; }
  Instance* instance = nullptr;
  XrSessionState state = XR_SESSION_STATE_UNKNOWN;
  bool running = false;
  bool frame_waited = false, frame_begun = false;
  bool loss_pending = false;
  std::int64_t slot_ns = 0;  // the current frame's start
  XrTime last_predicted = 0;
  std::array<XrView, 2> located{};
  XrTime located_time = -1;
  std::vector<Swapchain*> swapchains;
};

struct Space {
  static constexpr std::uint64_t kMagic = 0x4845524954535031;
  std::uint64_t magic = kMagic;
  ~Space() { magic = 0; }
  Instance* instance = nullptr;
  XrReferenceSpaceType type = XR_REFERENCE_SPACE_TYPE_LOCAL;
};

struct QueuedEvent {
  Session* session;
  XrSessionState state;
};

struct Instance {
  static constexpr std::uint64_t kMagic = 0x4845524954494e31;
  std::uint64_t magic = kMagic;
  ~Instance() { magic = 0; }
  std::string report_path;
  long loss_after_frames = -1;
  std::deque<QueuedEvent> events;
  bool requirements_called = false;
  std::vector<std::unique_ptr<Session>> sessions;
  std::vector<std::unique_ptr<Space>> spaces;
  std::vector<std::unique_ptr<Swapchain>> swapchains;
  json report = json::object();
  std::vector<std::string> errors;
  std::vector<std::string> states;

  void misuse(const std::string& what) {
    if (errors.size() < 50) errors.push_back(what);
  }
  void queue(Session* s, XrSessionState state) {
    events.push_back({s, state});
    s->state = state;
  }
  void count(const char* key, long by = 1) { report[key] = report.value(key, 0L) + by; }
  void write_report() {
    if (report_path.empty()) return;
    report["errors"] = errors;
    report["states"] = states;
    std::ofstream out(report_path);
    out << report.dump(2) << '\n';
  }
};

// Handles are pointers to these objects; a magic number tells a live one of
// ours from anything else (the runtime keeps no global registry).
template <typename T>
T* from_handle(const void* h) {
  auto* p = static_cast<T*>(const_cast<void*>(h));
  return p && p->magic == T::kMagic ? p : nullptr;
}
Instance* instance_of(XrInstance h) { return from_handle<Instance>(h); }
Session* session_of(XrSession h) { return from_handle<Session>(h); }
Swapchain* swapchain_of(XrSwapchain h) { return from_handle<Swapchain>(h); }
Space* space_of(XrSpace h) { return from_handle<Space>(h); }

template <typename T>
XrResult two_call(std::uint32_t capacity, std::uint32_t* count, T* out, const std::vector<T>& values) {
  if (!count) return XR_ERROR_VALIDATION_FAILURE;
  *count = static_cast<std::uint32_t>(values.size());
  if (capacity == 0) return XR_SUCCESS;
  if (capacity < values.size()) return XR_ERROR_SIZE_INSUFFICIENT;
  std::copy(values.begin(), values.end(), out);
  return XR_SUCCESS;
}

// --- instance --------------------------------------------------------------

XRAPI_ATTR XrResult XRAPI_CALL EnumerateInstanceExtensionProperties(const char* layer, std::uint32_t capacity,
                                                                     std::uint32_t* count,
                                                                     XrExtensionProperties* props) {
  if (layer) return XR_ERROR_API_LAYER_NOT_PRESENT;
  auto gl = xr_struct<XrExtensionProperties>(XR_TYPE_EXTENSION_PROPERTIES);
  std::strncpy(gl.extensionName, XR_KHR_OPENGL_ENABLE_EXTENSION_NAME, XR_MAX_EXTENSION_NAME_SIZE - 1);
  gl.extensionVersion = XR_KHR_opengl_enable_SPEC_VERSION;
  if (capacity > 0 && props && props[0].type != XR_TYPE_EXTENSION_PROPERTIES) return XR_ERROR_VALIDATION_FAILURE;
  return two_call(capacity, count, props, std::vector<XrExtensionProperties>{gl});
}

XRAPI_ATTR XrResult XRAPI_CALL CreateInstance(const XrInstanceCreateInfo* info, XrInstance* out) {
  if (!info || !out || info->type != XR_TYPE_INSTANCE_CREATE_INFO) return XR_ERROR_VALIDATION_FAILURE;
  bool gl = false;
  for (std::uint32_t i = 0; i < info->enabledExtensionCount; ++i) {
    if (std::strcmp(info->enabledExtensionNames[i], XR_KHR_OPENGL_ENABLE_EXTENSION_NAME) == 0) gl = true;
    else return XR_ERROR_EXTENSION_NOT_PRESENT;
  }
  auto* inst = new Instance;
  if (const char* p = std::getenv(fx::kReportEnv)) inst->report_path = p;
  if (const char* n = std::getenv(fx::kLossAfterFramesEnv)) inst->loss_after_frames = std::strtol(n, nullptr, 10);
  inst->report["runtime"] = fx::kRuntimeName;
  inst->report["application"] = info->applicationInfo.applicationName;
  inst->report["opengl_enable"] = gl;
  inst->count("instances_created");
  *out = reinterpret_cast<XrInstance>(inst);
  inst->write_report();
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL DestroyInstance(XrInstance h) {
  Instance* inst = instance_of(h);
  if (!inst) return XR_ERROR_HANDLE_INVALID;
  if (!inst->sessions.empty()) inst->misuse("xrDestroyInstance with a session left");
  inst->count("instances_destroyed");
  inst->write_report();
  delete inst;
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL GetInstanceProperties(XrInstance h, XrInstanceProperties* props) {
  if (!instance_of(h)) return XR_ERROR_HANDLE_INVALID;
  if (!props || props->type != XR_TYPE_INSTANCE_PROPERTIES) return XR_ERROR_VALIDATION_FAILURE;
  props->runtimeVersion = XR_MAKE_VERSION(0, 1, 0);
  std::strncpy(props->runtimeName, fx::kRuntimeName, XR_MAX_RUNTIME_NAME_SIZE - 1);
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL ResultToString(XrInstance h, XrResult r, char buffer[XR_MAX_RESULT_STRING_SIZE]) {
  if (!instance_of(h)) return XR_ERROR_HANDLE_INVALID;
  std::snprintf(buffer, XR_MAX_RESULT_STRING_SIZE, "%s", heritage::study::app::xr_result_name(r).c_str());
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL StructureTypeToString(XrInstance h, XrStructureType t,
                                                      char buffer[XR_MAX_STRUCTURE_NAME_SIZE]) {
  if (!instance_of(h)) return XR_ERROR_HANDLE_INVALID;
  std::snprintf(buffer, XR_MAX_STRUCTURE_NAME_SIZE, "XrStructureType %d", static_cast<int>(t));
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL GetSystem(XrInstance h, const XrSystemGetInfo* info, XrSystemId* out) {
  if (!instance_of(h)) return XR_ERROR_HANDLE_INVALID;
  if (!info || !out || info->type != XR_TYPE_SYSTEM_GET_INFO) return XR_ERROR_VALIDATION_FAILURE;
  if (info->formFactor != XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY) return XR_ERROR_FORM_FACTOR_UNSUPPORTED;
  if (std::getenv(fx::kNoHeadsetEnv)) return XR_ERROR_FORM_FACTOR_UNAVAILABLE;
  *out = kSystemId;
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL GetSystemProperties(XrInstance h, XrSystemId id, XrSystemProperties* props) {
  if (!instance_of(h)) return XR_ERROR_HANDLE_INVALID;
  if (id != kSystemId) return XR_ERROR_SYSTEM_INVALID;
  if (!props || props->type != XR_TYPE_SYSTEM_PROPERTIES) return XR_ERROR_VALIDATION_FAILURE;
  props->systemId = kSystemId;
  props->vendorId = 0;
  std::strncpy(props->systemName, fx::kSystemName, XR_MAX_SYSTEM_NAME_SIZE - 1);
  props->graphicsProperties.maxSwapchainImageWidth = 4096;
  props->graphicsProperties.maxSwapchainImageHeight = 4096;
  props->graphicsProperties.maxLayerCount = 16;
  props->trackingProperties.orientationTracking = XR_TRUE;
  props->trackingProperties.positionTracking = XR_TRUE;
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL EnumerateViewConfigurations(XrInstance h, XrSystemId id, std::uint32_t capacity,
                                                            std::uint32_t* count, XrViewConfigurationType* out) {
  if (!instance_of(h)) return XR_ERROR_HANDLE_INVALID;
  if (id != kSystemId) return XR_ERROR_SYSTEM_INVALID;
  return two_call(capacity, count, out, std::vector<XrViewConfigurationType>{XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO});
}

XRAPI_ATTR XrResult XRAPI_CALL EnumerateViewConfigurationViews(XrInstance h, XrSystemId id,
                                                                XrViewConfigurationType type, std::uint32_t capacity,
                                                                std::uint32_t* count, XrViewConfigurationView* out) {
  if (!instance_of(h)) return XR_ERROR_HANDLE_INVALID;
  if (id != kSystemId) return XR_ERROR_SYSTEM_INVALID;
  if (type != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO) return XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED;
  auto v = xr_struct<XrViewConfigurationView>(XR_TYPE_VIEW_CONFIGURATION_VIEW);
  v.recommendedImageRectWidth = fx::kEyeWidth_px;
  v.recommendedImageRectHeight = fx::kEyeHeight_px;
  v.maxImageRectWidth = v.maxImageRectHeight = 4096;
  v.recommendedSwapchainSampleCount = v.maxSwapchainSampleCount = 1;
  for (std::uint32_t i = 0; i < capacity && out; ++i)
    if (out[i].type != XR_TYPE_VIEW_CONFIGURATION_VIEW) return XR_ERROR_VALIDATION_FAILURE;
  return two_call(capacity, count, out, std::vector<XrViewConfigurationView>{v, v});
}

XRAPI_ATTR XrResult XRAPI_CALL EnumerateEnvironmentBlendModes(XrInstance h, XrSystemId id,
                                                               XrViewConfigurationType type, std::uint32_t capacity,
                                                               std::uint32_t* count, XrEnvironmentBlendMode* out) {
  if (!instance_of(h)) return XR_ERROR_HANDLE_INVALID;
  if (id != kSystemId) return XR_ERROR_SYSTEM_INVALID;
  if (type != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO) return XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED;
  return two_call(capacity, count, out, std::vector<XrEnvironmentBlendMode>{XR_ENVIRONMENT_BLEND_MODE_OPAQUE});
}

XRAPI_ATTR XrResult XRAPI_CALL GetOpenGLGraphicsRequirementsKHR(XrInstance h, XrSystemId id,
                                                                 XrGraphicsRequirementsOpenGLKHR* req) {
  if (!instance_of(h)) return XR_ERROR_HANDLE_INVALID;
  if (id != kSystemId) return XR_ERROR_SYSTEM_INVALID;
  if (!req || req->type != XR_TYPE_GRAPHICS_REQUIREMENTS_OPENGL_KHR) return XR_ERROR_VALIDATION_FAILURE;
  req->minApiVersionSupported = XR_MAKE_VERSION(4, 3, 0);
  req->maxApiVersionSupported = XR_MAKE_VERSION(4, 6, 0);
  instance_of(h)->requirements_called = true;
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL PollEvent(XrInstance h, XrEventDataBuffer* event) {
  Instance* inst = instance_of(h);
  if (!inst) return XR_ERROR_HANDLE_INVALID;
  if (!event) return XR_ERROR_VALIDATION_FAILURE;
  if (inst->events.empty()) return XR_EVENT_UNAVAILABLE;
  const QueuedEvent e = inst->events.front();
  inst->events.pop_front();
  auto* changed = reinterpret_cast<XrEventDataSessionStateChanged*>(event);
  *changed = xr_struct<XrEventDataSessionStateChanged>(XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED);
  changed->session = reinterpret_cast<XrSession>(e.session);
  changed->state = e.state;
  changed->time = now_ns();
  inst->states.push_back(heritage::study::app::xr_session_state_name(e.state));
  return XR_SUCCESS;
}

// --- session ---------------------------------------------------------------

XRAPI_ATTR XrResult XRAPI_CALL CreateSession(XrInstance h, const XrSessionCreateInfo* info, XrSession* out) {
  Instance* inst = instance_of(h);
  if (!inst) return XR_ERROR_HANDLE_INVALID;
  if (!info || !out || info->type != XR_TYPE_SESSION_CREATE_INFO) return XR_ERROR_VALIDATION_FAILURE;
  if (info->systemId != kSystemId) return XR_ERROR_SYSTEM_INVALID;
  if (!inst->requirements_called) return XR_ERROR_GRAPHICS_REQUIREMENTS_CALL_MISSING;
  const auto* binding = static_cast<const XrGraphicsBindingOpenGLXlibKHR*>(info->next);
  if (!binding || binding->type != XR_TYPE_GRAPHICS_BINDING_OPENGL_XLIB_KHR) return XR_ERROR_GRAPHICS_DEVICE_INVALID;
  if (!binding->xDisplay || !binding->glxContext || !binding->glxDrawable || !binding->glxFBConfig ||
      binding->visualid == 0)
    return XR_ERROR_GRAPHICS_DEVICE_INVALID;
  // The images are made in the app's context: it must be the one bound.
  const bool current = glXGetCurrentContext() == binding->glxContext;
  inst->report["binding_context_is_current"] = current;
  if (!current) return XR_ERROR_GRAPHICS_DEVICE_INVALID;
  auto s = std::make_unique<Session>();
  s->instance = inst;
  Session* raw = s.get();
  inst->sessions.push_back(std::move(s));
  inst->count("sessions_created");
  inst->queue(raw, XR_SESSION_STATE_IDLE);
  inst->queue(raw, XR_SESSION_STATE_READY);
  *out = reinterpret_cast<XrSession>(raw);
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL DestroySession(XrSession h) {
  Session* s = session_of(h);
  if (!s) return XR_ERROR_HANDLE_INVALID;
  Instance* inst = s->instance;
  if (!s->swapchains.empty()) inst->misuse("xrDestroySession with swapchains left");
  std::erase_if(inst->events, [&](const QueuedEvent& e) { return e.session == s; });
  inst->report["session_destroyed_while_running"] = s->running;
  std::erase_if(inst->sessions, [&](const auto& p) { return p.get() == s; });
  inst->count("sessions_destroyed");
  inst->write_report();
  return XR_SUCCESS;
}

XrResult session_result(const Session& s) { return s.loss_pending ? XR_SESSION_LOSS_PENDING : XR_SUCCESS; }

XRAPI_ATTR XrResult XRAPI_CALL BeginSession(XrSession h, const XrSessionBeginInfo* info) {
  Session* s = session_of(h);
  if (!s) return XR_ERROR_HANDLE_INVALID;
  if (!info || info->type != XR_TYPE_SESSION_BEGIN_INFO) return XR_ERROR_VALIDATION_FAILURE;
  if (info->primaryViewConfigurationType != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO)
    return XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED;
  if (s->running) return XR_ERROR_SESSION_RUNNING;
  if (s->state != XR_SESSION_STATE_READY) return XR_ERROR_SESSION_NOT_READY;
  s->running = true;
  s->instance->count("sessions_begun");
  s->instance->queue(s, XR_SESSION_STATE_SYNCHRONIZED);
  s->instance->queue(s, XR_SESSION_STATE_VISIBLE);
  s->instance->queue(s, XR_SESSION_STATE_FOCUSED);
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL RequestExitSession(XrSession h) {
  Session* s = session_of(h);
  if (!s) return XR_ERROR_HANDLE_INVALID;
  if (!s->running) return XR_ERROR_SESSION_NOT_RUNNING;
  s->instance->count("exit_requests");
  s->instance->queue(s, XR_SESSION_STATE_VISIBLE);
  s->instance->queue(s, XR_SESSION_STATE_SYNCHRONIZED);
  s->instance->queue(s, XR_SESSION_STATE_STOPPING);
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL EndSession(XrSession h) {
  Session* s = session_of(h);
  if (!s) return XR_ERROR_HANDLE_INVALID;
  if (!s->running) return XR_ERROR_SESSION_NOT_RUNNING;
  if (s->state != XR_SESSION_STATE_STOPPING) return XR_ERROR_SESSION_NOT_STOPPING;
  s->running = false;
  s->instance->count("sessions_ended");
  s->instance->queue(s, XR_SESSION_STATE_IDLE);
  s->instance->queue(s, XR_SESSION_STATE_EXITING);
  return XR_SUCCESS;
}

// --- spaces ----------------------------------------------------------------

XRAPI_ATTR XrResult XRAPI_CALL EnumerateReferenceSpaces(XrSession h, std::uint32_t capacity, std::uint32_t* count,
                                                         XrReferenceSpaceType* out) {
  if (!session_of(h)) return XR_ERROR_HANDLE_INVALID;
  return two_call(capacity, count, out,
                  std::vector<XrReferenceSpaceType>{XR_REFERENCE_SPACE_TYPE_VIEW, XR_REFERENCE_SPACE_TYPE_LOCAL});
}

XRAPI_ATTR XrResult XRAPI_CALL CreateReferenceSpace(XrSession h, const XrReferenceSpaceCreateInfo* info,
                                                     XrSpace* out) {
  Session* s = session_of(h);
  if (!s) return XR_ERROR_HANDLE_INVALID;
  if (!info || !out || info->type != XR_TYPE_REFERENCE_SPACE_CREATE_INFO) return XR_ERROR_VALIDATION_FAILURE;
  if (info->referenceSpaceType != XR_REFERENCE_SPACE_TYPE_LOCAL &&
      info->referenceSpaceType != XR_REFERENCE_SPACE_TYPE_VIEW)
    return XR_ERROR_REFERENCE_SPACE_UNSUPPORTED;
  const XrQuaternionf& q = info->poseInReferenceSpace.orientation;
  if (std::fabs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1.0f) > 1e-3f) return XR_ERROR_POSE_INVALID;
  const XrVector3f& p = info->poseInReferenceSpace.position;
  if (q.x != 0.0f || q.y != 0.0f || q.z != 0.0f || p.x != 0.0f || p.y != 0.0f || p.z != 0.0f)
    s->instance->misuse("the fake runtime models reference spaces with an identity pose only");
  auto space = std::make_unique<Space>();
  space->instance = s->instance;
  space->type = info->referenceSpaceType;
  s->instance->report["reference_space"] = info->referenceSpaceType == XR_REFERENCE_SPACE_TYPE_LOCAL ? "LOCAL" : "VIEW";
  *out = reinterpret_cast<XrSpace>(space.get());
  s->instance->spaces.push_back(std::move(space));
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL DestroySpace(XrSpace h) {
  Space* sp = space_of(h);
  if (!sp) return XR_ERROR_HANDLE_INVALID;
  std::erase_if(sp->instance->spaces, [&](const auto& p) { return p.get() == sp; });
  return XR_SUCCESS;
}

// --- swapchains --------------------------------------------------------------

XRAPI_ATTR XrResult XRAPI_CALL EnumerateSwapchainFormats(XrSession h, std::uint32_t capacity, std::uint32_t* count,
                                                          std::int64_t* out) {
  if (!session_of(h)) return XR_ERROR_HANDLE_INVALID;
  return two_call(capacity, count, out, std::vector<std::int64_t>{GL_RGBA8, GL_SRGB8_ALPHA8});
}

XRAPI_ATTR XrResult XRAPI_CALL CreateSwapchain(XrSession h, const XrSwapchainCreateInfo* info, XrSwapchain* out) {
  Session* s = session_of(h);
  if (!s) return XR_ERROR_HANDLE_INVALID;
  if (!info || !out || info->type != XR_TYPE_SWAPCHAIN_CREATE_INFO) return XR_ERROR_VALIDATION_FAILURE;
  if (info->format != GL_RGBA8 && info->format != GL_SRGB8_ALPHA8) return XR_ERROR_SWAPCHAIN_FORMAT_UNSUPPORTED;
  if (info->width == 0 || info->height == 0 || info->width > 4096 || info->height > 4096 || info->arraySize != 1 ||
      info->faceCount != 1 || info->mipCount != 1 || info->sampleCount != 1)
    return XR_ERROR_VALIDATION_FAILURE;
  if (!(info->usageFlags & XR_SWAPCHAIN_USAGE_COLOR_ATTACHMENT_BIT)) s->instance->misuse("swapchain without colour attachment usage");
  auto sc = std::make_unique<Swapchain>();
  sc->instance = s->instance;
  sc->format = info->format;
  sc->width = static_cast<int>(info->width);
  sc->height = static_cast<int>(info->height);
  sc->textures.resize(3);
  glCreateTextures(GL_TEXTURE_2D, 3, sc->textures.data());
  for (GLuint t : sc->textures) glTextureStorage2D(t, 1, static_cast<GLenum>(info->format), sc->width, sc->height);
  if (glGetError() != GL_NO_ERROR) {
    glDeleteTextures(3, sc->textures.data());
    return XR_ERROR_RUNTIME_FAILURE;
  }
  s->instance->report["swapchain_format"] = info->format == GL_SRGB8_ALPHA8 ? "GL_SRGB8_ALPHA8" : "GL_RGBA8";
  s->instance->count("swapchains_created");
  s->swapchains.push_back(sc.get());
  *out = reinterpret_cast<XrSwapchain>(sc.get());
  s->instance->swapchains.push_back(std::move(sc));
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL DestroySwapchain(XrSwapchain h) {
  Swapchain* sc = swapchain_of(h);
  if (!sc) return XR_ERROR_HANDLE_INVALID;
  Instance* inst = sc->instance;
  if (glXGetCurrentContext() == nullptr) inst->misuse("xrDestroySwapchain without a current GL context");
  else glDeleteTextures(static_cast<GLsizei>(sc->textures.size()), sc->textures.data());
  for (auto& s : inst->sessions) std::erase(s->swapchains, sc);
  std::erase_if(inst->swapchains, [&](const auto& p) { return p.get() == sc; });
  inst->count("swapchains_destroyed");
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL EnumerateSwapchainImages(XrSwapchain h, std::uint32_t capacity, std::uint32_t* count,
                                                         XrSwapchainImageBaseHeader* out) {
  Swapchain* sc = swapchain_of(h);
  if (!sc) return XR_ERROR_HANDLE_INVALID;
  if (!count) return XR_ERROR_VALIDATION_FAILURE;
  *count = static_cast<std::uint32_t>(sc->textures.size());
  if (capacity == 0) return XR_SUCCESS;
  if (capacity < sc->textures.size()) return XR_ERROR_SIZE_INSUFFICIENT;
  auto* images = reinterpret_cast<XrSwapchainImageOpenGLKHR*>(out);
  for (std::size_t i = 0; i < sc->textures.size(); ++i) {
    if (images[i].type != XR_TYPE_SWAPCHAIN_IMAGE_OPENGL_KHR) return XR_ERROR_VALIDATION_FAILURE;
    images[i].image = sc->textures[i];
  }
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL AcquireSwapchainImage(XrSwapchain h, const XrSwapchainImageAcquireInfo* info,
                                                      std::uint32_t* index) {
  Swapchain* sc = swapchain_of(h);
  if (!sc) return XR_ERROR_HANDLE_INVALID;
  if (info && info->type != XR_TYPE_SWAPCHAIN_IMAGE_ACQUIRE_INFO) return XR_ERROR_VALIDATION_FAILURE;
  if (!index) return XR_ERROR_VALIDATION_FAILURE;
  if (sc->acquired.size() >= sc->textures.size()) return XR_ERROR_CALL_ORDER_INVALID;
  *index = sc->next;
  sc->acquired.push_back(sc->next);
  sc->next = (sc->next + 1) % static_cast<std::uint32_t>(sc->textures.size());
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL WaitSwapchainImage(XrSwapchain h, const XrSwapchainImageWaitInfo* info) {
  Swapchain* sc = swapchain_of(h);
  if (!sc) return XR_ERROR_HANDLE_INVALID;
  if (!info || info->type != XR_TYPE_SWAPCHAIN_IMAGE_WAIT_INFO) return XR_ERROR_VALIDATION_FAILURE;
  if (sc->acquired.empty() || sc->waited) return XR_ERROR_CALL_ORDER_INVALID;
  sc->waited = true;
  return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL ReleaseSwapchainImage(XrSwapchain h, const XrSwapchainImageReleaseInfo* info) {
  Swapchain* sc = swapchain_of(h);
  if (!sc) return XR_ERROR_HANDLE_INVALID;
  if (info && info->type != XR_TYPE_SWAPCHAIN_IMAGE_RELEASE_INFO) return XR_ERROR_VALIDATION_FAILURE;
  if (sc->acquired.empty() || !sc->waited) return XR_ERROR_CALL_ORDER_INVALID;
  sc->last_released = sc->acquired.front();
  sc->acquired.pop_front();
  sc->waited = false;
  return XR_SUCCESS;
}

// --- frames ------------------------------------------------------------------

XRAPI_ATTR XrResult XRAPI_CALL WaitFrame(XrSession h, const XrFrameWaitInfo* info, XrFrameState* state) {
  Session* s = session_of(h);
  if (!s) return XR_ERROR_HANDLE_INVALID;
  if ((info && info->type != XR_TYPE_FRAME_WAIT_INFO) || !state || state->type != XR_TYPE_FRAME_STATE)
    return XR_ERROR_VALIDATION_FAILURE;
  if (!s->running) return XR_ERROR_SESSION_NOT_RUNNING;
  if (s->frame_waited) s->instance->misuse("xrWaitFrame twice without xrBeginFrame");
  const auto period_ns = static_cast<std::int64_t>(fx::kFramePeriod_s * 1e9);
  const std::int64_t now = now_ns();
  s->slot_ns = s->slot_ns == 0 ? now : s->slot_ns + period_ns;
  if (s->slot_ns < now - period_ns) s->slot_ns = now;  // the app fell behind: no catching up
  if (s->slot_ns > now) {
    const timespec until{static_cast<time_t>(s->slot_ns / 1000000000LL), static_cast<long>(s->slot_ns % 1000000000LL)};
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr);
    s->instance->count("wait_frame_slept_us", (s->slot_ns - now) / 1000);
  }
  s->frame_waited = true;
  state->predictedDisplayTime = s->slot_ns + period_ns;
  state->predictedDisplayPeriod = period_ns;
  state->shouldRender = (s->state == XR_SESSION_STATE_VISIBLE || s->state == XR_SESSION_STATE_FOCUSED) ? XR_TRUE : XR_FALSE;
  s->last_predicted = state->predictedDisplayTime;
  s->instance->count("frames_waited");
  return session_result(*s);
}

XRAPI_ATTR XrResult XRAPI_CALL BeginFrame(XrSession h, const XrFrameBeginInfo* info) {
  Session* s = session_of(h);
  if (!s) return XR_ERROR_HANDLE_INVALID;
  if (info && info->type != XR_TYPE_FRAME_BEGIN_INFO) return XR_ERROR_VALIDATION_FAILURE;
  if (!s->running) return XR_ERROR_SESSION_NOT_RUNNING;
  if (!s->frame_waited) return XR_ERROR_CALL_ORDER_INVALID;
  s->frame_waited = false;
  const bool discarded = s->frame_begun;  // the previous frame was never ended
  s->frame_begun = true;
  s->instance->count("frames_begun");
  if (discarded) return XR_FRAME_DISCARDED;
  return session_result(*s);
}

XRAPI_ATTR XrResult XRAPI_CALL LocateViews(XrSession h, const XrViewLocateInfo* info, XrViewState* view_state,
                                           std::uint32_t capacity, std::uint32_t* count, XrView* views) {
  Session* s = session_of(h);
  if (!s) return XR_ERROR_HANDLE_INVALID;
  if (!info || info->type != XR_TYPE_VIEW_LOCATE_INFO || !view_state || view_state->type != XR_TYPE_VIEW_STATE || !count)
    return XR_ERROR_VALIDATION_FAILURE;
  if (info->viewConfigurationType != XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO)
    return XR_ERROR_VIEW_CONFIGURATION_TYPE_UNSUPPORTED;
  Space* sp = space_of(info->space);
  if (!sp) return XR_ERROR_HANDLE_INVALID;
  if (info->displayTime <= 0) return XR_ERROR_TIME_INVALID;
  *count = 2;
  if (capacity == 0) return XR_SUCCESS;
  if (capacity < 2 || !views) return XR_ERROR_SIZE_INSUFFICIENT;
  const auto poses = fx::eye_poses(static_cast<double>(info->displayTime) * 1e-9);
  for (std::size_t k = 0; k < 2; ++k) {
    if (views[k].type != XR_TYPE_VIEW) return XR_ERROR_VALIDATION_FAILURE;
    views[k].pose = poses[k];
    if (sp->type == XR_REFERENCE_SPACE_TYPE_VIEW) {
      views[k].pose = XrPosef{{0, 0, 0, 1}, {(k == 0 ? -0.5f : 0.5f) * fx::kIpd_m, 0, 0}};
    }
    views[k].fov = fx::kFov[k];
    s->located[k] = views[k];
  }
  s->located_time = info->displayTime;
  view_state->viewStateFlags = XR_VIEW_STATE_ORIENTATION_VALID_BIT | XR_VIEW_STATE_POSITION_VALID_BIT |
                               XR_VIEW_STATE_ORIENTATION_TRACKED_BIT | XR_VIEW_STATE_POSITION_TRACKED_BIT;
  s->instance->count("views_located");
  return session_result(*s);
}

// What one submitted eye image holds: distinct colours and its pixels, for the report.
struct ImageStats {
  std::size_t distinct_colours = 0;
  std::vector<std::uint32_t> pixels;
};

ImageStats read_image(const Swapchain& sc, const XrRect2Di& rect) {
  ImageStats st;
  if (sc.last_released < 0) return st;
  const GLuint tex = sc.textures[static_cast<std::size_t>(sc.last_released)];
  st.pixels.resize(static_cast<std::size_t>(rect.extent.width) * static_cast<std::size_t>(rect.extent.height));
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTextureSubImage(tex, 0, rect.offset.x, rect.offset.y, 0, rect.extent.width, rect.extent.height, 1, GL_RGBA,
                       GL_UNSIGNED_BYTE, static_cast<GLsizei>(st.pixels.size() * 4), st.pixels.data());
  std::unordered_set<std::uint32_t> colours(st.pixels.begin(), st.pixels.end());
  st.distinct_colours = colours.size();
  return st;
}

XRAPI_ATTR XrResult XRAPI_CALL EndFrame(XrSession h, const XrFrameEndInfo* info) {
  Session* s = session_of(h);
  if (!s) return XR_ERROR_HANDLE_INVALID;
  Instance* inst = s->instance;
  if (!info || info->type != XR_TYPE_FRAME_END_INFO) return XR_ERROR_VALIDATION_FAILURE;
  if (!s->running) return XR_ERROR_SESSION_NOT_RUNNING;
  if (!s->frame_begun) return XR_ERROR_CALL_ORDER_INVALID;
  if (info->displayTime != s->last_predicted) return XR_ERROR_TIME_INVALID;
  if (info->environmentBlendMode != XR_ENVIRONMENT_BLEND_MODE_OPAQUE) return XR_ERROR_ENVIRONMENT_BLEND_MODE_UNSUPPORTED;
  if (info->layerCount > 0 && !info->layers) return XR_ERROR_VALIDATION_FAILURE;
  s->frame_begun = false;
  inst->count("frames_ended");
  const std::int64_t end_frame_start_ns = now_ns();
  for (std::uint32_t i = 0; i < info->layerCount; ++i) {
    const XrCompositionLayerBaseHeader* base = info->layers[i];
    if (!base || base->type != XR_TYPE_COMPOSITION_LAYER_PROJECTION) return XR_ERROR_LAYER_INVALID;
    const auto* layer = reinterpret_cast<const XrCompositionLayerProjection*>(base);
    if (!space_of(layer->space)) return XR_ERROR_HANDLE_INVALID;
    if (layer->viewCount != 2 || !layer->views) return XR_ERROR_VALIDATION_FAILURE;
    json views = json::array();
    bool matched = s->located_time == info->displayTime;
    std::array<ImageStats, 2> images;
    for (std::uint32_t k = 0; k < 2; ++k) {
      const XrCompositionLayerProjectionView& v = layer->views[k];
      if (v.type != XR_TYPE_COMPOSITION_LAYER_PROJECTION_VIEW) return XR_ERROR_VALIDATION_FAILURE;
      Swapchain* sc = swapchain_of(v.subImage.swapchain);
      if (!sc) return XR_ERROR_HANDLE_INVALID;
      if (!sc->acquired.empty()) return XR_ERROR_CALL_ORDER_INVALID;  // still acquired
      if (sc->last_released < 0) return XR_ERROR_LAYER_INVALID;        // never rendered
      const XrRect2Di& r = v.subImage.imageRect;
      if (r.offset.x < 0 || r.offset.y < 0 || r.extent.width <= 0 || r.extent.height <= 0 ||
          r.offset.x + r.extent.width > sc->width || r.offset.y + r.extent.height > sc->height)
        return XR_ERROR_SWAPCHAIN_RECT_INVALID;
      matched = matched && same_pose(v.pose, s->located[k].pose) && same_fov(v.fov, s->located[k].fov);
      images[k] = read_image(*sc, r);
      views.push_back({{"pose", pose_json(v.pose)},
                       {"fov_rad", fov_json(v.fov)},
                       {"located_pose", pose_json(s->located[k].pose)},
                       {"located_fov_rad", fov_json(s->located[k].fov)},
                       {"image_rect", {r.offset.x, r.offset.y, r.extent.width, r.extent.height}},
                       {"distinct_colours", images[k].distinct_colours}});
    }
    std::size_t differ = 0;
    for (std::size_t p = 0; p < std::min(images[0].pixels.size(), images[1].pixels.size()); ++p)
      differ += images[0].pixels[p] != images[1].pixels[p];
    inst->count("projection_layers");
    if (matched) inst->count("layers_matching_located_views");
    const auto fewest = static_cast<long>(std::min(images[0].distinct_colours, images[1].distinct_colours));
    inst->report["fewest_distinct_colours"] = std::min(inst->report.value("fewest_distinct_colours", fewest), fewest);
    inst->report["last_layer"] = {{"view_count", layer->viewCount},
                                  {"views", views},
                                  {"pixels_differing_between_eyes", differ},
                                  {"display_time_ns", info->displayTime}};
  }
  inst->count("end_frame_us", (now_ns() - end_frame_start_ns) / 1000);
  if (inst->loss_after_frames >= 0 && !s->loss_pending &&
      inst->report.value("projection_layers", 0L) >= inst->loss_after_frames) {
    s->loss_pending = true;
    inst->queue(s, XR_SESSION_STATE_LOSS_PENDING);
  }
  return session_result(*s);
}

// --- dispatch ----------------------------------------------------------------

XRAPI_ATTR XrResult XRAPI_CALL GetInstanceProcAddr(XrInstance instance, const char* name, PFN_xrVoidFunction* out);

struct Entry {
  const char* name;
  PFN_xrVoidFunction fn;
};
#define FAKE_XR_ENTRY(api, impl) Entry{#api, reinterpret_cast<PFN_xrVoidFunction>(&impl)}
const Entry kEntries[] = {
    FAKE_XR_ENTRY(xrGetInstanceProcAddr, GetInstanceProcAddr),
    FAKE_XR_ENTRY(xrEnumerateInstanceExtensionProperties, EnumerateInstanceExtensionProperties),
    FAKE_XR_ENTRY(xrCreateInstance, CreateInstance),
    FAKE_XR_ENTRY(xrDestroyInstance, DestroyInstance),
    FAKE_XR_ENTRY(xrGetInstanceProperties, GetInstanceProperties),
    FAKE_XR_ENTRY(xrResultToString, ResultToString),
    FAKE_XR_ENTRY(xrStructureTypeToString, StructureTypeToString),
    FAKE_XR_ENTRY(xrGetSystem, GetSystem),
    FAKE_XR_ENTRY(xrGetSystemProperties, GetSystemProperties),
    FAKE_XR_ENTRY(xrEnumerateViewConfigurations, EnumerateViewConfigurations),
    FAKE_XR_ENTRY(xrEnumerateViewConfigurationViews, EnumerateViewConfigurationViews),
    FAKE_XR_ENTRY(xrEnumerateEnvironmentBlendModes, EnumerateEnvironmentBlendModes),
    FAKE_XR_ENTRY(xrGetOpenGLGraphicsRequirementsKHR, GetOpenGLGraphicsRequirementsKHR),
    FAKE_XR_ENTRY(xrPollEvent, PollEvent),
    FAKE_XR_ENTRY(xrCreateSession, CreateSession),
    FAKE_XR_ENTRY(xrDestroySession, DestroySession),
    FAKE_XR_ENTRY(xrBeginSession, BeginSession),
    FAKE_XR_ENTRY(xrEndSession, EndSession),
    FAKE_XR_ENTRY(xrRequestExitSession, RequestExitSession),
    FAKE_XR_ENTRY(xrEnumerateReferenceSpaces, EnumerateReferenceSpaces),
    FAKE_XR_ENTRY(xrCreateReferenceSpace, CreateReferenceSpace),
    FAKE_XR_ENTRY(xrDestroySpace, DestroySpace),
    FAKE_XR_ENTRY(xrEnumerateSwapchainFormats, EnumerateSwapchainFormats),
    FAKE_XR_ENTRY(xrCreateSwapchain, CreateSwapchain),
    FAKE_XR_ENTRY(xrDestroySwapchain, DestroySwapchain),
    FAKE_XR_ENTRY(xrEnumerateSwapchainImages, EnumerateSwapchainImages),
    FAKE_XR_ENTRY(xrAcquireSwapchainImage, AcquireSwapchainImage),
    FAKE_XR_ENTRY(xrWaitSwapchainImage, WaitSwapchainImage),
    FAKE_XR_ENTRY(xrReleaseSwapchainImage, ReleaseSwapchainImage),
    FAKE_XR_ENTRY(xrWaitFrame, WaitFrame),
    FAKE_XR_ENTRY(xrBeginFrame, BeginFrame),
    FAKE_XR_ENTRY(xrEndFrame, EndFrame),
    FAKE_XR_ENTRY(xrLocateViews, LocateViews),
};
#undef FAKE_XR_ENTRY

XRAPI_ATTR XrResult XRAPI_CALL GetInstanceProcAddr(XrInstance instance, const char* name, PFN_xrVoidFunction* out) {
  if (!name || !out) return XR_ERROR_VALIDATION_FAILURE;
  *out = nullptr;
  const bool global = std::strcmp(name, "xrEnumerateInstanceExtensionProperties") == 0 ||
                      std::strcmp(name, "xrEnumerateApiLayerProperties") == 0 ||
                      std::strcmp(name, "xrCreateInstance") == 0 || std::strcmp(name, "xrGetInstanceProcAddr") == 0;
  if (instance == XR_NULL_HANDLE && !global) return XR_ERROR_HANDLE_INVALID;
  if (instance != XR_NULL_HANDLE && !instance_of(instance)) return XR_ERROR_HANDLE_INVALID;
  for (const Entry& e : kEntries)
    if (std::strcmp(e.name, name) == 0) {
      *out = e.fn;
      return XR_SUCCESS;
    }
  return XR_ERROR_FUNCTION_UNSUPPORTED;
}

}  // namespace

extern "C" XrResult xrNegotiateLoaderRuntimeInterface(const FakeXrNegotiateLoaderInfo* loaderInfo,
                                                      FakeXrNegotiateRuntimeRequest* runtimeRequest) {
  if (!loaderInfo || !runtimeRequest) return XR_ERROR_INITIALIZATION_FAILED;
  if (loaderInfo->structType != kLoaderInterfaceStructLoaderInfo || loaderInfo->structVersion != 1 ||
      loaderInfo->structSize != sizeof(FakeXrNegotiateLoaderInfo))
    return XR_ERROR_INITIALIZATION_FAILED;
  if (runtimeRequest->structType != kLoaderInterfaceStructRuntimeRequest || runtimeRequest->structVersion != 1 ||
      runtimeRequest->structSize != sizeof(FakeXrNegotiateRuntimeRequest))
    return XR_ERROR_INITIALIZATION_FAILED;
  if (loaderInfo->minInterfaceVersion > kLoaderRuntimeInterfaceVersion ||
      loaderInfo->maxInterfaceVersion < kLoaderRuntimeInterfaceVersion)
    return XR_ERROR_INITIALIZATION_FAILED;
  const XrVersion api = XR_MAKE_VERSION(1, 0, 0);
  if (loaderInfo->maxApiVersion < api || loaderInfo->minApiVersion > XR_CURRENT_API_VERSION)
    return XR_ERROR_INITIALIZATION_FAILED;
  runtimeRequest->runtimeInterfaceVersion = kLoaderRuntimeInterfaceVersion;
  runtimeRequest->runtimeApiVersion = XR_CURRENT_API_VERSION;
  runtimeRequest->getInstanceProcAddr = &GetInstanceProcAddr;
  return XR_SUCCESS;
}
