#include "engine/haptics/usb_probe.hpp"

#include "tests/support/fixture.hpp"

namespace heritage::engine::haptics {
namespace {

class UsbProbeTest : public ::heritage::testing::HeritageTest {};

TEST_F(UsbProbeTest, RecognisesBothTouchProductIds) {
  EXPECT_TRUE(is_touch(0x2988, 0x0302));
  EXPECT_TRUE(is_touch(0x2988, 0x0301));
  EXPECT_FALSE(is_touch(0x2988, 0x0303));
  EXPECT_FALSE(is_touch(0x1234, 0x0302));
}

TEST_F(UsbProbeTest, UdevRuleNamesTheVendorAndProducts) {
  const std::string rule = touch_udev_rule();
  EXPECT_NE(rule.find("ATTRS{idVendor}==\"2988\", ATTRS{idProduct}==\"0302\""), std::string::npos) << rule;
  EXPECT_NE(rule.find("ATTRS{idProduct}==\"0301\""), std::string::npos) << rule;
  EXPECT_NE(rule.find("ttyACM"), std::string::npos) << rule;
  EXPECT_NE(permission_advice().find("/etc/udev/rules.d/99-3dsystems-touch.rules"), std::string::npos);
  EXPECT_NE(permission_advice().find("udevadm"), std::string::npos);
}

TEST_F(UsbProbeTest, ProbeEitherEnumeratesOrSaysWhyNot) {
  auto r = probe_usb();
  if (r.ok()) {
    for (const UsbTouch& t : r->touches) EXPECT_TRUE(is_touch(t.vendor_id, t.product_id));
    EXPECT_LE(r->touches.size(), r->devices_seen);
  } else {
    EXPECT_NE(r.error().reason.find("USB cannot be enumerated"), std::string::npos) << r.error().reason;
  }
}

TEST_F(UsbProbeTest, HotplugMonitorStartsAndStopsOrExplains) {
  UsbHotplugMonitor monitor;
  const common::Status s = monitor.start([](int, int) {});
  if (s.ok()) {
    monitor.stop();
    EXPECT_EQ(monitor.disconnects(), 0u);
  } else {
    EXPECT_FALSE(s.error().reason.empty());
  }
}

}  // namespace
}  // namespace heritage::engine::haptics
