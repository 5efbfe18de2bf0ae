// OpenXR's C API as the headset display (xr_display.cpp) and the fake
// runtime of its tests use it: the Xlib/GLX platform with the OpenGL
// binding, epoxy's glx.h standing in for GL/glx.h, Xlib's macros that
// collide with ordinary names (Status, None, Bool, True, False) removed,
// and three small helpers. Include it before anything else that pulls in
// Xlib or GL/glx.h (GLFW's native access may follow it).
#pragma once

#include <epoxy/gl.h>
#include <epoxy/glx.h>
#define XR_USE_PLATFORM_XLIB
#define XR_USE_GRAPHICS_API_OPENGL
#include <openxr/openxr.h>
#include <openxr/openxr_platform.h>
#include <openxr/openxr_reflection.h>
// Read here, while Xlib's Status macro is defined, so that GLFW's native
// header (which includes it) can follow.
#include <X11/extensions/Xrandr.h>
#undef Status
#undef None
#undef Bool
#undef True
#undef False

#include <string>

namespace heritage::study::app {

// An OpenXR struct with its type set and everything else zero.
template <typename T>
T xr_struct(XrStructureType type) {
  T v{};
  v.type = type;
  return v;
}

// XrResult as its name without an instance (xrResultToString needs one).
inline std::string xr_result_name(XrResult r) {
  switch (r) {
#define HERITAGE_XR_RESULT_CASE(name, value) \
  case name:                                 \
    return #name;
    XR_LIST_ENUM_XrResult(HERITAGE_XR_RESULT_CASE)
#undef HERITAGE_XR_RESULT_CASE
    default:
      return "XrResult " + std::to_string(static_cast<int>(r));
  }
}

inline std::string xr_session_state_name(XrSessionState s) {
  switch (s) {
#define HERITAGE_XR_STATE_CASE(name, value) \
  case name:                                \
    return #name;
    XR_LIST_ENUM_XrSessionState(HERITAGE_XR_STATE_CASE)
#undef HERITAGE_XR_STATE_CASE
    default:
      return "XrSessionState " + std::to_string(static_cast<int>(s));
  }
}

}  // namespace heritage::study::app
