// usb_probe: finds 3D Systems Touch devices on USB with libusb (VID 0x2988,
// PID 0x0302; one report has 0x0301), with bus, address and serial number,
// detects when the user lacks permission to open one and says which udev
// rule fixes it, and watches for a disconnect through libusb hotplug where
// the platform supports it. It does not talk to the device: its protocol is
// unpublished, and forces go through OpenHaptics.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "common/result.hpp"

namespace heritage::engine::haptics {

inline constexpr std::uint16_t kTouchVendorId = 0x2988;
inline constexpr std::uint16_t kTouchProductIds[] = {0x0302, 0x0301};

bool is_touch(std::uint16_t vendor_id, std::uint16_t product_id) noexcept;

struct UsbTouch {
  int bus = 0;
  int address = 0;
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::string serial;              // empty when it could not be read
  bool permission_denied = false;  // libusb_open returned LIBUSB_ERROR_ACCESS
  std::string open_error;          // any other libusb_open failure, by name
};

struct UsbProbeReport {
  std::vector<UsbTouch> touches;
  std::size_t devices_seen = 0;    // all USB devices enumerated
  bool hotplug_supported = false;  // libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG)
};

// Enumerates the bus. A failure (no USB subsystem, as in most containers) is
// an Error saying so; finding no Touch is a success with an empty list.
common::Result<UsbProbeReport> probe_usb();

// The udev rule that grants non-root access to the Touch, for
// /etc/udev/rules.d/99-3dsystems-touch.rules, and the commands to apply it.
std::string touch_udev_rule();
std::string permission_advice();

// Watches for a Touch being unplugged while it runs. on_disconnect runs on
// the monitor's own thread (never the servo thread). Not available where
// libusb lacks hotplug support: start() then returns an Error.
class UsbHotplugMonitor {
 public:
  UsbHotplugMonitor() = default;
  ~UsbHotplugMonitor();
  UsbHotplugMonitor(const UsbHotplugMonitor&) = delete;
  UsbHotplugMonitor& operator=(const UsbHotplugMonitor&) = delete;

  common::Status start(std::function<void(int bus, int address)> on_disconnect);
  void stop();
  std::uint64_t disconnects() const noexcept { return disconnects_.load(std::memory_order_relaxed); }

 private:
  struct Impl;
  Impl* impl_ = nullptr;
  std::atomic<std::uint64_t> disconnects_{0};
};

}  // namespace heritage::engine::haptics
