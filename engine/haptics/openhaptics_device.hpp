// OpenHapticsDevice: a Touch driven through the 3D Systems OpenHaptics
// runtime, libHD.so, loaded with dlopen at run time (so the build never needs
// it) and used through the few HD entry points it resolves. Positions and
// velocities arrive in mm and leave this class in metres. The vendor's own
// 1 kHz scheduler calls the ServoCore (start()), so no ServoLoop thread runs
// with this device. It is not an implementation of the Touch's USB protocol,
// which is unpublished.
//
// Device loss: an HD error that means the device is gone or faulted
// (is_device_loss) marks it lost on the servo thread, in the frame it is
// seen. While lost, end_tick() sends zero force whatever it is given and
// begin_tick() repeats the last good position at rest; it is found again
// after kRecoveryFrames error-free frames. lost() is what the other threads
// (and LiveEngine, on the servo thread) read.
//
// The vendor's types (engine/haptics/detail/hd_api.hpp) stay behind the
// implementation: callers see an HD error as an HdErrorCode and name it with
// hd_error_name().
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "common/result.hpp"
#include "engine/haptics/device.hpp"

namespace heritage::engine::haptics {

class ServoCore;

struct OpenHapticsOptions {
  std::string library_path = "libHD.so";  // a name for the loader's search path, or a path
  std::string device_name;                // HD configuration name; empty: the default device
};

// Whether the runtime can be loaded, and from where; does not touch a device.
struct HdRuntimeProbe {
  bool found = false;
  std::string path;    // the file the loader actually opened (dladdr), when found
  std::string detail;  // dlerror() or the missing entry point, when not
};
HdRuntimeProbe probe_hd_runtime(const std::string& library_path);

// An HD error code as the runtime reports it (HDerror; 0 is HD_SUCCESS).
using HdErrorCode = std::uint32_t;
// The code's HD symbol name ("HD_COMM_ERROR"); empty for a code HD does not define.
std::string_view hd_error_name(HdErrorCode code) noexcept;

class OpenHapticsDevice final : public Device {
 public:
  // Loads the runtime, resolves the entry points, initialises the device,
  // reads its nominal limits and enables force output. Every failure is a
  // common::Error naming the library or the HD error in one sentence.
  static common::Result<std::unique_ptr<OpenHapticsDevice>> open(const OpenHapticsOptions& options);
  ~OpenHapticsDevice() override;
  OpenHapticsDevice(const OpenHapticsDevice&) = delete;
  OpenHapticsDevice& operator=(const OpenHapticsDevice&) = delete;

  std::string_view name() const noexcept override { return "OpenHaptics device"; }
  const DeviceLimits& limits() const noexcept override { return limits_; }
  engine::DeviceSample begin_tick() noexcept override;
  void end_tick(const engine::ForceCommand& command) noexcept override;

  // Schedules core.tick() on the HD scheduler and starts it. stop() ends it.
  common::Status start(ServoCore& core);
  void stop();

  const std::string& library_path() const noexcept { return library_path_; }
  // hdGetString(HD_VERSION) of the loaded runtime; "unknown" when it lacks the call.
  std::string runtime_version() const;
  std::uint64_t servo_errors() const noexcept { return servo_errors_.load(std::memory_order_relaxed); }
  HdErrorCode last_servo_error() const noexcept { return last_servo_error_.load(std::memory_order_relaxed); }
  std::uint64_t callbacks() const noexcept { return callbacks_.load(std::memory_order_relaxed); }
  // Device loss (any thread).
  bool lost() const noexcept { return lost_.load(std::memory_order_acquire); }
  std::uint64_t losses() const noexcept { return losses_.load(std::memory_order_relaxed); }  // times it went lost
  HdErrorCode loss_error() const noexcept { return loss_error_.load(std::memory_order_relaxed); }
  static constexpr std::uint64_t kRecoveryFrames = 250;  // error-free frames before a lost device counts as back

  struct Api;  // the resolved entry points, the device and scheduler handles, the scheduler callback

 private:
  OpenHapticsDevice();
  void note_frame_error() noexcept;  // servo thread: reads hdGetError and counts it

  std::unique_ptr<Api> api_;
  void* library_ = nullptr;
  std::string library_path_;
  DeviceLimits limits_{};
  ServoCore* core_ = nullptr;
  bool scheduler_running_ = false;
  std::atomic<bool> stop_requested_{false};
  std::atomic<std::uint64_t> servo_errors_{0};
  std::atomic<HdErrorCode> last_servo_error_{0};
  std::atomic<std::uint64_t> callbacks_{0};
  std::atomic<bool> lost_{false};
  std::atomic<std::uint64_t> losses_{0};
  std::atomic<HdErrorCode> loss_error_{0};
  std::int64_t start_ns_ = 0;
  std::uint64_t tick_ = 0;
  // Servo thread only.
  bool frame_error_ = false;         // an error was reported in the current frame
  std::uint64_t clean_frames_ = 0;   // consecutive error-free frames
  glm::dvec3 last_position_m_{0.0};  // [m] the last position read without an error
};

}  // namespace heritage::engine::haptics
