// The subset of the OpenHaptics HD C API that Heritage uses, declared from
// the names and codes in public bindings (FACTS.md), so the build never needs
// the vendor's headers. Only types, constants and function-pointer types:
// OpenHapticsDevice resolves the functions with dlsym, and the fake libHD.so
// in tests/engine/haptics implements them. HD reports lengths in mm.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace heritage::engine::haptics::hd {

using HHD = unsigned int;
using HDenum = unsigned int;
using HDerror = unsigned int;
using HDdouble = double;
using HDint = int;
using HDushort = unsigned short;
using HDCallbackCode = unsigned int;
using HDSchedulerHandle = unsigned long;
using HDSchedulerCallback = HDCallbackCode (*)(void* user_data);

struct HDErrorInfo {
  HDerror errorCode;
  int internalErrorCode;
  HHD hHD;
};

inline constexpr HHD kInvalidHandle = 0xFFFFFFFFu;
inline constexpr HDCallbackCode kCallbackDone = 0;
inline constexpr HDCallbackCode kCallbackContinue = 1;
inline constexpr HDushort kMaxSchedulerPriority = 0xFFFF;

// Parameters.
inline constexpr HDenum kCurrentButtons = 0x2000;
inline constexpr HDenum kCurrentPosition = 0x2050;         // [mm]
inline constexpr HDenum kCurrentVelocity = 0x2051;         // [mm/s]
inline constexpr HDenum kNominalMaxStiffness = 0x2602;     // [N/mm]
inline constexpr HDenum kNominalMaxForce = 0x2603;         // [N]
inline constexpr HDenum kNominalMaxContinuousForce = 0x2604;  // [N]
inline constexpr HDenum kNominalMaxDamping = 0x2609;       // [N*s/mm]
inline constexpr HDenum kCurrentForce = 0x2700;            // [N]
// Capabilities.
inline constexpr HDenum kForceOutput = 0x4000;

// Error codes.
inline constexpr HDerror kSuccess = 0x0000;
inline constexpr HDerror kInvalidEnum = 0x0100;
inline constexpr HDerror kInvalidValue = 0x0101;
inline constexpr HDerror kInvalidOperation = 0x0102;
inline constexpr HDerror kInvalidInputType = 0x0103;
inline constexpr HDerror kBadHandle = 0x0104;
inline constexpr HDerror kWarmMotors = 0x0200;
inline constexpr HDerror kExceededMaxForce = 0x0201;
inline constexpr HDerror kExceededMaxForceImpulse = 0x0202;
inline constexpr HDerror kExceededMaxVelocity = 0x0203;
inline constexpr HDerror kForceError = 0x0204;
inline constexpr HDerror kDeviceFault = 0x0300;
inline constexpr HDerror kDeviceAlreadyInitiated = 0x0301;
inline constexpr HDerror kCommError = 0x0302;
inline constexpr HDerror kCommConfigError = 0x0303;
inline constexpr HDerror kTimerError = 0x0304;
inline constexpr HDerror kIllegalBegin = 0x0400;
inline constexpr HDerror kIllegalEnd = 0x0401;
inline constexpr HDerror kFrameError = 0x0402;
inline constexpr HDerror kInvalidPriority = 0x0500;
inline constexpr HDerror kSchedulerFull = 0x0501;
inline constexpr HDerror kInvalidLicense = 0x0600;

// Function types, named as the C symbols.
using hdInitDevice_t = HHD (*)(const char* config_name);
using hdDisableDevice_t = void (*)(HHD);
using hdEnable_t = void (*)(HDenum);
using hdStartScheduler_t = void (*)();
using hdStopScheduler_t = void (*)();
using hdScheduleAsynchronous_t = HDSchedulerHandle (*)(HDSchedulerCallback, void*, HDushort);
using hdUnschedule_t = void (*)(HDSchedulerHandle);
using hdBeginFrame_t = void (*)(HHD);
using hdEndFrame_t = void (*)(HHD);
using hdGetDoublev_t = void (*)(HDenum, HDdouble*);
using hdGetIntegerv_t = void (*)(HDenum, HDint*);
using hdSetDoublev_t = void (*)(HDenum, const HDdouble*);
using hdGetError_t = HDErrorInfo (*)();

// A clear, one-sentence message for every HD error code (the symbol name and
// what to do about it). Unknown codes say so, with the number.
std::string_view error_name(HDerror code) noexcept;
std::string error_message(HDerror code, int internal_code);
// Whether the code means the device is gone or faulted (not a warning about
// one frame's force or velocity): a device fault, a communication error or a
// handle the runtime no longer knows.
constexpr bool is_device_loss(HDerror code) noexcept {
  return code == kDeviceFault || code == kCommError || code == kCommConfigError || code == kBadHandle;
}

}  // namespace heritage::engine::haptics::hd
