// What the fake OpenXR runtime (tests/app/fake_openxr) shows an app: a
// head-mounted "display" whose two eyes sit kIpd_m apart with asymmetric
// fields of view, on a head that turns and sways slowly, and the environment
// variables that steer it. Shared by the fake and by the tests that check
// what the app submitted against it.
#pragma once

#include <openxr/openxr.h>

#include <array>
#include <cmath>

namespace heritage::testing::fake_xr {

// Environment: where the runtime writes its JSON report (at xrDestroySession
// and xrDestroyInstance), and after how many frames with a projection layer
// it sends XR_SESSION_STATE_LOSS_PENDING (unset: never).
inline constexpr const char* kReportEnv = "HERITAGE_FAKE_XR_REPORT";
inline constexpr const char* kLossAfterFramesEnv = "HERITAGE_FAKE_XR_LOSS_AFTER_FRAMES";
// Set (to anything): the runtime runs but no headset is connected (xrGetSystem
// answers XR_ERROR_FORM_FACTOR_UNAVAILABLE).
inline constexpr const char* kNoHeadsetEnv = "HERITAGE_FAKE_XR_NO_HEADSET";

inline constexpr const char* kRuntimeName = "Heritage fake OpenXR runtime";
inline constexpr const char* kSystemName = "Heritage fake HMD";
inline constexpr float kIpd_m = 0.064f;
inline constexpr int kEyeWidth_px = 192, kEyeHeight_px = 160;  // recommended per eye
inline constexpr double kFramePeriod_s = 1.0 / 90.0;

// Left (0) and right (1) eye FOVs, as XrFovf (left and down negative): each
// wider on its own side, as a headset's are.
inline constexpr std::array<XrFovf, 2> kFov = {XrFovf{-0.80f, 0.60f, 0.55f, -0.65f},
                                               XrFovf{-0.60f, 0.80f, 0.55f, -0.65f}};

// The eyes' poses in the LOCAL space at display time t [s]: the head yaws
// +-0.1 rad and sways +-1 cm at 0.5 Hz about the LOCAL origin.
inline std::array<XrPosef, 2> eye_poses(double t_s) {
  const double w = 2.0 * 3.14159265358979323846 * 0.5;
  const float yaw = static_cast<float>(0.1 * std::sin(w * t_s));
  const float sway_m = static_cast<float>(0.01 * std::sin(w * t_s));
  const XrQuaternionf q{0.0f, std::sin(0.5f * yaw), 0.0f, std::cos(0.5f * yaw)};
  std::array<XrPosef, 2> poses{};
  for (int k = 0; k < 2; ++k) {
    const float dx = (k == 0 ? -0.5f : 0.5f) * kIpd_m;
    // The eye offset along the head's x axis, turned by yaw about +y.
    poses[static_cast<std::size_t>(k)] = XrPosef{q, XrVector3f{sway_m + dx * std::cos(yaw), 0.0f, -dx * std::sin(yaw)}};
  }
  return poses;
}

}  // namespace heritage::testing::fake_xr
