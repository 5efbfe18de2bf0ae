#include "engine/haptics/usb_probe.hpp"

#include <libusb.h>

#include <cstdio>
#include <memory>

namespace heritage::engine::haptics {

namespace {

struct ContextDeleter {
  void operator()(libusb_context* c) const { libusb_exit(c); }
};
using ContextPtr = std::unique_ptr<libusb_context, ContextDeleter>;
struct ListDeleter {
  void operator()(libusb_device** l) const { libusb_free_device_list(l, 1); }
};
using ListPtr = std::unique_ptr<libusb_device*, ListDeleter>;
struct HandleDeleter {
  void operator()(libusb_device_handle* h) const { libusb_close(h); }
};
using HandlePtr = std::unique_ptr<libusb_device_handle, HandleDeleter>;

common::Result<ContextPtr> make_context() {
  libusb_context* raw = nullptr;
  const int rc = libusb_init(&raw);
  if (rc != 0)
    return common::failure("", "", std::string("USB cannot be enumerated here (libusb_init: ") + libusb_error_name(rc) +
                                       "); is /dev/bus/usb available?");
  return ContextPtr(raw);
}

}  // namespace

bool is_touch(std::uint16_t vendor_id, std::uint16_t product_id) noexcept {
  if (vendor_id != kTouchVendorId) return false;
  for (std::uint16_t p : kTouchProductIds)
    if (p == product_id) return true;
  return false;
}

std::string touch_udev_rule() {
  std::string rule;
  char line[256];
  for (std::uint16_t pid : kTouchProductIds) {
    std::snprintf(line, sizeof line, "SUBSYSTEM==\"usb\", ATTRS{idVendor}==\"%04x\", ATTRS{idProduct}==\"%04x\", MODE=\"0666\"\n",
                  kTouchVendorId, pid);
    rule += line;
  }
  std::snprintf(line, sizeof line, "KERNEL==\"ttyACM[0-9]*\", ATTRS{idVendor}==\"%04x\", MODE=\"0666\"\n", kTouchVendorId);
  rule += line;
  return rule;
}

std::string permission_advice() {
  return "permission denied opening the Touch (LIBUSB_ERROR_ACCESS). Put these lines in "
         "/etc/udev/rules.d/99-3dsystems-touch.rules:\n" +
         touch_udev_rule() +
         "then run: sudo udevadm control --reload-rules && sudo udevadm trigger, and replug the Touch.";
}

common::Result<UsbProbeReport> probe_usb() {
  auto ctx = make_context();
  if (!ctx.ok()) return ctx.error();
  UsbProbeReport report;
  report.hotplug_supported = libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG) != 0;
  libusb_device** raw_list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx->get(), &raw_list);
  if (n < 0)
    return common::failure("", "", std::string("USB cannot be enumerated (libusb_get_device_list: ") +
                                       libusb_error_name(static_cast<int>(n)) + ")");
  ListPtr list(raw_list);
  report.devices_seen = static_cast<std::size_t>(n);
  for (ssize_t i = 0; i < n; ++i) {
    libusb_device* dev = raw_list[i];
    libusb_device_descriptor desc{};
    if (libusb_get_device_descriptor(dev, &desc) != 0) continue;
    if (!is_touch(desc.idVendor, desc.idProduct)) continue;
    UsbTouch t;
    t.bus = libusb_get_bus_number(dev);
    t.address = libusb_get_device_address(dev);
    t.vendor_id = desc.idVendor;
    t.product_id = desc.idProduct;
    libusb_device_handle* raw_handle = nullptr;
    const int rc = libusb_open(dev, &raw_handle);
    if (rc == LIBUSB_ERROR_ACCESS) {
      t.permission_denied = true;
    } else if (rc != 0) {
      t.open_error = libusb_error_name(rc);
    } else {
      HandlePtr handle(raw_handle);
      unsigned char serial[256] = {};
      if (desc.iSerialNumber != 0 &&
          libusb_get_string_descriptor_ascii(handle.get(), desc.iSerialNumber, serial, sizeof serial) > 0)
        t.serial = reinterpret_cast<const char*>(serial);
    }
    report.touches.push_back(std::move(t));
  }
  return report;
}

struct UsbHotplugMonitor::Impl {
  ContextPtr ctx;
  libusb_hotplug_callback_handle handle = 0;
  std::thread thread;
  std::atomic<bool> stop{false};
  std::function<void(int, int)> on_disconnect;
  std::atomic<std::uint64_t>* disconnects = nullptr;

  static int LIBUSB_CALL callback(libusb_context*, libusb_device* dev, libusb_hotplug_event event, void* user) {
    auto* self = static_cast<Impl*>(user);
    if (event == LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT) {
      libusb_device_descriptor desc{};
      // A device that has left may not answer; libusb caches the descriptor.
      if (libusb_get_device_descriptor(dev, &desc) == 0 && !is_touch(desc.idVendor, desc.idProduct)) return 0;
      self->disconnects->fetch_add(1, std::memory_order_relaxed);
      if (self->on_disconnect) self->on_disconnect(libusb_get_bus_number(dev), libusb_get_device_address(dev));
    }
    return 0;
  }
};

UsbHotplugMonitor::~UsbHotplugMonitor() { stop(); }

common::Status UsbHotplugMonitor::start(std::function<void(int bus, int address)> on_disconnect) {
  if (impl_) return {};
  if (libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG) == 0)
    return common::failure("", "", "this libusb has no hotplug support, so a disconnect is only seen as a device error");
  auto ctx = make_context();
  if (!ctx.ok()) return ctx.error();
  auto impl = std::make_unique<Impl>();
  impl->ctx = std::move(ctx.value());
  impl->on_disconnect = std::move(on_disconnect);
  impl->disconnects = &disconnects_;
  const int rc = libusb_hotplug_register_callback(
      impl->ctx.get(), LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT, LIBUSB_HOTPLUG_NO_FLAGS, kTouchVendorId,
      LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY, &Impl::callback, impl.get(), &impl->handle);
  if (rc != LIBUSB_SUCCESS)
    return common::failure("", "", std::string("libusb_hotplug_register_callback failed: ") + libusb_error_name(rc));
  Impl* raw = impl.get();
  raw->thread = std::thread([raw] {
    while (!raw->stop.load(std::memory_order_acquire)) {
      timeval tv{0, 100000};  // wake every 100 ms to notice stop()
      libusb_handle_events_timeout_completed(raw->ctx.get(), &tv, nullptr);
    }
  });
  impl_ = impl.release();
  return {};
}

void UsbHotplugMonitor::stop() {
  if (!impl_) return;
  impl_->stop.store(true, std::memory_order_release);
  libusb_hotplug_deregister_callback(impl_->ctx.get(), impl_->handle);  // also wakes the event loop
  if (impl_->thread.joinable()) impl_->thread.join();
  delete impl_;
  impl_ = nullptr;
}

}  // namespace heritage::engine::haptics
