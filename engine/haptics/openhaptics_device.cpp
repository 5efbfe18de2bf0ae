#include "engine/haptics/openhaptics_device.hpp"

#include <dlfcn.h>
#include <time.h>

#include <cstdio>
#include <type_traits>

#include "engine/haptics/detail/hd_api.hpp"
#include "engine/haptics/servo_loop.hpp"

namespace heritage::engine::haptics {

namespace hd {

std::string_view error_name(HDerror code) noexcept {
  switch (code) {
    case kSuccess: return "HD_SUCCESS";
    case kInvalidEnum: return "HD_INVALID_ENUM";
    case kInvalidValue: return "HD_INVALID_VALUE";
    case kInvalidOperation: return "HD_INVALID_OPERATION";
    case kInvalidInputType: return "HD_INVALID_INPUT_TYPE";
    case kBadHandle: return "HD_BAD_HANDLE";
    case kWarmMotors: return "HD_WARM_MOTORS";
    case kExceededMaxForce: return "HD_EXCEEDED_MAX_FORCE";
    case kExceededMaxForceImpulse: return "HD_EXCEEDED_MAX_FORCE_IMPULSE";
    case kExceededMaxVelocity: return "HD_EXCEEDED_MAX_VELOCITY";
    case kForceError: return "HD_FORCE_ERROR";
    case kDeviceFault: return "HD_DEVICE_FAULT";
    case kDeviceAlreadyInitiated: return "HD_DEVICE_ALREADY_INITIATED";
    case kCommError: return "HD_COMM_ERROR";
    case kCommConfigError: return "HD_COMM_CONFIG_ERROR";
    case kTimerError: return "HD_TIMER_ERROR";
    case kIllegalBegin: return "HD_ILLEGAL_BEGIN";
    case kIllegalEnd: return "HD_ILLEGAL_END";
    case kFrameError: return "HD_FRAME_ERROR";
    case kInvalidPriority: return "HD_INVALID_PRIORITY";
    case kSchedulerFull: return "HD_SCHEDULER_FULL";
    case kInvalidLicense: return "HD_INVALID_LICENSE";
    default: return "";
  }
}

namespace {
std::string_view explanation(HDerror code) noexcept {
  switch (code) {
    case kSuccess: return "no error";
    case kInvalidEnum: return "the runtime does not know a parameter Heritage asked for (an older or different OpenHaptics version?)";
    case kInvalidValue: return "a value passed to the runtime was out of range";
    case kInvalidOperation: return "the call is not valid in the device's current state";
    case kInvalidInputType: return "a parameter was read or written with the wrong type";
    case kBadHandle: return "the device handle is not valid: was the device initialised, or has it been disabled?";
    case kWarmMotors: return "the motors are too warm and force output was reduced; let the device cool down";
    case kExceededMaxForce: return "the commanded force exceeded the device's maximum and was clamped or stopped";
    case kExceededMaxForceImpulse: return "the force changed too fast (impulse limit), which the runtime blocks to prevent kicking";
    case kExceededMaxVelocity: return "the stylus moved faster than the velocity limit, so force output was stopped";
    case kForceError: return "the device reported a force error";
    case kDeviceFault: return "the device reported a fault: check that it is connected, powered and calibrated (run Touch_Setup / Touch_Diagnostic)";
    case kDeviceAlreadyInitiated: return "the device is already initialised, probably by another program";
    case kCommError: return "communication with the device failed: check the USB cable and that the Touch device driver is installed and running";
    case kCommConfigError: return "the device's communication is not configured: run the Touch setup utility and check the configuration name";
    case kTimerError: return "the runtime could not start its 1 kHz servo timer";
    case kIllegalBegin: return "hdBeginFrame was called inside an open frame";
    case kIllegalEnd: return "hdEndFrame was called without a matching hdBeginFrame";
    case kFrameError: return "a servo frame error occurred";
    case kInvalidPriority: return "the scheduler priority is invalid";
    case kSchedulerFull: return "the HD scheduler cannot take another callback";
    case kInvalidLicense: return "the OpenHaptics license is missing or invalid";
    default: return "the runtime returned an error code that Heritage has no description for";
  }
}
}  // namespace

std::string error_message(HDerror code, int internal_code) {
  char code_text[64];
  std::snprintf(code_text, sizeof code_text, "0x%04X, internal %d", code, internal_code);
  const std::string_view name = error_name(code);
  std::string m(name.empty() ? "unknown HD error" : name);
  m += " (";
  m += code_text;
  m += "): ";
  m += explanation(code);
  return m;
}

}  // namespace hd

static_assert(std::is_same_v<HdErrorCode, hd::HDerror> && hd::kSuccess == 0, "HdErrorCode is the runtime's HDerror");

std::string_view hd_error_name(HdErrorCode code) noexcept { return hd::error_name(code); }

struct OpenHapticsDevice::Api {
  static hd::HDCallbackCode servo_callback(void* self) noexcept;

  hd::HHD handle = hd::kInvalidHandle;
  hd::HDSchedulerHandle scheduled = 0;
  hd::hdInitDevice_t hdInitDevice = nullptr;
  hd::hdDisableDevice_t hdDisableDevice = nullptr;
  hd::hdEnable_t hdEnable = nullptr;
  hd::hdStartScheduler_t hdStartScheduler = nullptr;
  hd::hdStopScheduler_t hdStopScheduler = nullptr;
  hd::hdScheduleAsynchronous_t hdScheduleAsynchronous = nullptr;
  hd::hdUnschedule_t hdUnschedule = nullptr;
  hd::hdBeginFrame_t hdBeginFrame = nullptr;
  hd::hdEndFrame_t hdEndFrame = nullptr;
  hd::hdGetDoublev_t hdGetDoublev = nullptr;
  hd::hdGetIntegerv_t hdGetIntegerv = nullptr;
  hd::hdSetDoublev_t hdSetDoublev = nullptr;
  hd::hdGetError_t hdGetError = nullptr;
};

namespace {

// Resolves every entry point; returns the name of the first missing one, or nullptr.
const char* resolve(void* library, OpenHapticsDevice::Api& api) {
#define HERITAGE_HD_RESOLVE(sym)                                        \
  api.sym = reinterpret_cast<hd::sym##_t>(dlsym(library, #sym));        \
  if (api.sym == nullptr) return #sym;
  HERITAGE_HD_RESOLVE(hdInitDevice)
  HERITAGE_HD_RESOLVE(hdDisableDevice)
  HERITAGE_HD_RESOLVE(hdEnable)
  HERITAGE_HD_RESOLVE(hdStartScheduler)
  HERITAGE_HD_RESOLVE(hdStopScheduler)
  HERITAGE_HD_RESOLVE(hdScheduleAsynchronous)
  HERITAGE_HD_RESOLVE(hdUnschedule)
  HERITAGE_HD_RESOLVE(hdBeginFrame)
  HERITAGE_HD_RESOLVE(hdEndFrame)
  HERITAGE_HD_RESOLVE(hdGetDoublev)
  HERITAGE_HD_RESOLVE(hdGetIntegerv)
  HERITAGE_HD_RESOLVE(hdSetDoublev)
  HERITAGE_HD_RESOLVE(hdGetError)
#undef HERITAGE_HD_RESOLVE
  return nullptr;
}

std::string loaded_path(void* symbol, const std::string& fallback) {
  Dl_info info{};
  if (symbol && dladdr(symbol, &info) != 0 && info.dli_fname) return info.dli_fname;
  return fallback;
}

std::string next_step() {
  return "install the 3D Systems OpenHaptics runtime and the Touch device driver, "
         "or point --libhd (HERITAGE_LIBHD) at libHD.so";
}

std::int64_t monotonic_ns() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

constexpr unsigned kHdVersion = 0x2500;  // HD_VERSION (hdDefines.h)
using hdGetString_t = const char* (*)(unsigned);

}  // namespace

HdRuntimeProbe probe_hd_runtime(const std::string& library_path) {
  HdRuntimeProbe p;
  void* lib = dlopen(library_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    const char* e = dlerror();
    p.detail = e ? e : "dlopen failed";
    return p;
  }
  OpenHapticsDevice::Api api;
  if (const char* missing = resolve(lib, api)) {
    p.detail = std::string("it does not export ") + missing;
    p.path = loaded_path(dlsym(lib, "hdGetError"), library_path);
    dlclose(lib);
    return p;
  }
  p.found = true;
  p.path = loaded_path(reinterpret_cast<void*>(api.hdInitDevice), library_path);
  dlclose(lib);
  return p;
}

OpenHapticsDevice::OpenHapticsDevice() : api_(std::make_unique<Api>()) {}

common::Result<std::unique_ptr<OpenHapticsDevice>> OpenHapticsDevice::open(const OpenHapticsOptions& options) {
  std::unique_ptr<OpenHapticsDevice> d(new OpenHapticsDevice());
  d->library_ = dlopen(options.library_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!d->library_) {
    const char* e = dlerror();
    return common::failure(options.library_path, "",
                           std::string("cannot load the OpenHaptics runtime (") + (e ? e : "dlopen failed") + "); " +
                               next_step());
  }
  if (const char* missing = resolve(d->library_, *d->api_))
    return common::failure(options.library_path, missing,
                           "this library does not export the HD entry point, so it is not a usable OpenHaptics runtime");
  d->library_path_ = loaded_path(reinterpret_cast<void*>(d->api_->hdInitDevice), options.library_path);

  const Api& a = *d->api_;
  auto check = [&](const char* call) -> common::Status {
    const hd::HDErrorInfo e = a.hdGetError();
    if (e.errorCode == hd::kSuccess) return {};
    return common::failure(d->library_path_, call, hd::error_message(e.errorCode, e.internalErrorCode));
  };
  d->api_->handle = a.hdInitDevice(options.device_name.empty() ? nullptr : options.device_name.c_str());
  if (auto s = check("hdInitDevice"); !s.ok()) {
    d->api_->handle = hd::kInvalidHandle;
    return s.error();
  }
  if (d->api_->handle == hd::kInvalidHandle)
    return common::failure(d->library_path_, "hdInitDevice", "the runtime returned no device handle; " + next_step());

  DeviceLimits limits = touch_limits();
  limits.name = "OpenHaptics device";
  double v = 0;
  a.hdGetDoublev(hd::kNominalMaxStiffness, &v);
  HERITAGE_TRY(check("hdGetDoublev(HD_NOMINAL_MAX_STIFFNESS)"));
  limits.nominal_max_stiffness_N_per_m = v * 1000.0;  // N/mm -> N/m
  a.hdGetDoublev(hd::kNominalMaxDamping, &v);
  HERITAGE_TRY(check("hdGetDoublev(HD_NOMINAL_MAX_DAMPING)"));
  limits.nominal_max_damping_Ns_per_m = v * 1000.0;  // N*s/mm -> N*s/m
  a.hdGetDoublev(hd::kNominalMaxForce, &v);
  HERITAGE_TRY(check("hdGetDoublev(HD_NOMINAL_MAX_FORCE)"));
  limits.peak_force_N = v;
  a.hdGetDoublev(hd::kNominalMaxContinuousForce, &v);
  HERITAGE_TRY(check("hdGetDoublev(HD_NOMINAL_MAX_CONTINUOUS_FORCE)"));
  limits.continuous_force_N = v;
  d->limits_ = limits;

  a.hdEnable(hd::kForceOutput);
  HERITAGE_TRY(check("hdEnable(HD_FORCE_OUTPUT)"));
  return d;
}

OpenHapticsDevice::~OpenHapticsDevice() {
  stop();
  if (api_->handle != hd::kInvalidHandle && api_->hdDisableDevice) api_->hdDisableDevice(api_->handle);
  if (library_) dlclose(library_);
}

common::Status OpenHapticsDevice::start(ServoCore& core) {
  CHECK(!scheduler_running_);
  core_ = &core;
  stop_requested_.store(false, std::memory_order_release);
  start_ns_ = monotonic_ns();
  Api& a = *api_;
  a.scheduled = a.hdScheduleAsynchronous(&Api::servo_callback, this, hd::kMaxSchedulerPriority);
  hd::HDErrorInfo e = a.hdGetError();
  if (e.errorCode != hd::kSuccess)
    return common::failure(library_path_, "hdScheduleAsynchronous", hd::error_message(e.errorCode, e.internalErrorCode));
  a.hdStartScheduler();
  e = a.hdGetError();
  if (e.errorCode != hd::kSuccess) {
    a.hdUnschedule(a.scheduled);
    return common::failure(library_path_, "hdStartScheduler", hd::error_message(e.errorCode, e.internalErrorCode));
  }
  scheduler_running_ = true;
  return {};
}

void OpenHapticsDevice::stop() {
  if (!scheduler_running_) return;
  stop_requested_.store(true, std::memory_order_release);
  api_->hdStopScheduler();
  api_->hdUnschedule(api_->scheduled);
  scheduler_running_ = false;
}

hd::HDCallbackCode OpenHapticsDevice::Api::servo_callback(void* self_ptr) noexcept {
  auto* self = static_cast<OpenHapticsDevice*>(self_ptr);
  if (self->stop_requested_.load(std::memory_order_acquire)) return hd::kCallbackDone;
  self->core_->tick(static_cast<double>(monotonic_ns() - self->start_ns_) * 1e-9);
  self->callbacks_.fetch_add(1, std::memory_order_relaxed);
  return hd::kCallbackContinue;
}

void OpenHapticsDevice::note_frame_error() noexcept {
  const hd::HDErrorInfo e = api_->hdGetError();
  if (e.errorCode == hd::kSuccess) return;
  frame_error_ = true;
  servo_errors_.fetch_add(1, std::memory_order_relaxed);
  last_servo_error_.store(e.errorCode, std::memory_order_relaxed);
  if (hd::is_device_loss(e.errorCode)) {
    loss_error_.store(e.errorCode, std::memory_order_relaxed);
    if (!lost_.exchange(true, std::memory_order_acq_rel)) losses_.fetch_add(1, std::memory_order_relaxed);
  }
}

engine::DeviceSample OpenHapticsDevice::begin_tick() noexcept {
  const Api& a = *api_;
  frame_error_ = false;
  a.hdBeginFrame(a.handle);
  double p_mm[3] = {0, 0, 0}, v_mm[3] = {0, 0, 0};
  int buttons = 0;
  a.hdGetDoublev(hd::kCurrentPosition, p_mm);
  a.hdGetDoublev(hd::kCurrentVelocity, v_mm);
  a.hdGetIntegerv(hd::kCurrentButtons, &buttons);
  note_frame_error();
  engine::DeviceSample s;
  if (lost_.load(std::memory_order_relaxed) || frame_error_) {
    // What a lost device returns is not a position: hold the last good one, at rest.
    s.position_m = last_position_m_;
  } else {
    s.position_m = glm::dvec3(p_mm[0], p_mm[1], p_mm[2]) * 1e-3;
    s.velocity_m_per_s = glm::dvec3(v_mm[0], v_mm[1], v_mm[2]) * 1e-3;
    s.buttons = static_cast<std::uint32_t>(buttons);
    last_position_m_ = s.position_m;
  }
  s.time_s = static_cast<double>(monotonic_ns() - start_ns_) * 1e-9;
  s.tick = tick_++;
  return s;
}

void OpenHapticsDevice::end_tick(const engine::ForceCommand& command) noexcept {
  const Api& a = *api_;
  const bool lost = lost_.load(std::memory_order_relaxed);
  const double f[3] = {lost ? 0.0 : command.force_N.x, lost ? 0.0 : command.force_N.y, lost ? 0.0 : command.force_N.z};
  a.hdSetDoublev(hd::kCurrentForce, f);
  a.hdEndFrame(a.handle);
  note_frame_error();
  clean_frames_ = frame_error_ ? 0 : clean_frames_ + 1;
  if (lost && clean_frames_ >= kRecoveryFrames) lost_.store(false, std::memory_order_release);
}

std::string OpenHapticsDevice::runtime_version() const {
  const auto get = reinterpret_cast<hdGetString_t>(dlsym(library_, "hdGetString"));
  const char* v = get ? get(kHdVersion) : nullptr;
  return v ? std::string(v) : std::string("unknown");
}

}  // namespace heritage::engine::haptics
