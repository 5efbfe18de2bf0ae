// `heritage devices` and `heritage haptics wall` as a user runs them.
#include <nlohmann/json.hpp>

#include "tests/support/fixture.hpp"

namespace heritage::engine::haptics {
namespace {

class HapticsCliTest : public ::heritage::testing::HeritageTest {};

std::string bin() { return ::heritage::testing::heritage_bin().string(); }

TEST_F(HapticsCliTest, DevicesExitsZeroAndSaysWhatIsMissing) {
  const auto r = ::heritage::testing::run_command("env -u HERITAGE_LIBHD " + bin() + " devices --libhd /nonexistent/libHD.so");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Simulated Touch: present"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("USB Touch:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("OpenHaptics runtime: not found"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("next step"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Only the simulated Touch is usable here"), std::string::npos) << r.output;
}

TEST_F(HapticsCliTest, DevicesFindsTheRuntimeThroughTheEnvironment) {
  const auto r = ::heritage::testing::run_command("HERITAGE_LIBHD=" + std::string(HERITAGE_FAKE_LIBHD) + " " + bin() + " devices");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("OpenHaptics runtime: found at"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("device: initialised"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nominal max stiffness 500 N/m"), std::string::npos) << r.output;
}

nlohmann::json wall(const std::string& args) {
  const auto r = ::heritage::testing::run_command(bin() + " haptics wall " + args + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output, nullptr, false);
}

TEST_F(HapticsCliTest, WallJsonReportsTheExperiment) {
  const auto off = wall("--stiffness-N-per-m 2000 --damping-Ns-per-m 0 --passivity off --seconds 2");
  ASSERT_FALSE(off.is_discarded());
  for (const char* key : {"peak_force_N", "max_penetration_m", "net_energy_generated_J", "sustained_oscillation", "safety"})
    EXPECT_TRUE(off.contains(key)) << key;
  EXPECT_TRUE(off["sustained_oscillation"].get<bool>());
  EXPECT_GT(off["net_energy_generated_J"].get<double>(), 0.0);
  EXPECT_FALSE(off["device_check"]["passive"].get<bool>());
  EXPECT_EQ(off["safety"]["startup_hold"].get<int>(), 3);  // engaged on the 4th small cycle

  const auto on = wall("--stiffness-N-per-m 2000 --damping-Ns-per-m 0 --passivity on --seconds 2");
  EXPECT_FALSE(on["sustained_oscillation"].get<bool>());
  EXPECT_LT(on["net_energy_generated_J"].get<double>(), 1e-4);
  EXPECT_GT(on["passivity_controller"]["active_ticks"].get<int>(), 0);
  EXPECT_GT(on["max_penetration_m"].get<double>(), 0.0);
  EXPECT_LE(on["peak_force_N"].get<double>(), 3.3 + 1e-12);
}

TEST_F(HapticsCliTest, BadWallInputIsExitTwoNamingTheFlag) {
  auto r = ::heritage::testing::run_command(bin() + " haptics wall --stiffness-N-per-m -5 --damping-Ns-per-m 0 --passivity on --seconds 1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--stiffness-N-per-m"), std::string::npos) << r.output;
  r = ::heritage::testing::run_command(bin() + " haptics wall --stiffness-N-per-m 400 --damping-Ns-per-m 0 --passivity maybe --seconds 1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--passivity"), std::string::npos) << r.output;
  r = ::heritage::testing::run_command(bin() + " haptics wall --stiffness-N-per-m 400 --damping-Ns-per-m 0 --passivity on --seconds 0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--seconds"), std::string::npos) << r.output;
}

nlohmann::json devices_json(const std::string& env_and_args) {
  const auto r = ::heritage::testing::run_command(env_and_args + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output, nullptr, false);
}

// Every documented key is present with its type (null where it does not apply).
void expect_devices_shape(const nlohmann::json& j) {
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.value("schema", ""), "heritage.devices/1");
  const auto& sim = j.at("simulated_touch");
  EXPECT_TRUE(sim.at("available").get<bool>());
  for (const char* k : {"peak_force_N", "continuous_force_N", "nominal_max_stiffness_N_per_m", "nominal_max_damping_Ns_per_m",
                        "workspace_radius_m", "max_velocity_m_per_s", "device_damping_Ns_per_m", "servo_period_s",
                        "transport_delay_s"})
    EXPECT_TRUE(sim.at("limits").at(k).is_number()) << k;
  EXPECT_EQ(sim["limits"]["peak_force_N"].get<double>(), 3.3);
  EXPECT_TRUE(sim.at("max_passive_stiffness_N_per_m").is_number());

  const auto& usb = j.at("usb");
  ASSERT_TRUE(usb.at("checked").is_boolean());
  EXPECT_TRUE(usb.at("touches").is_array());
  if (usb["checked"].get<bool>()) {
    EXPECT_TRUE(usb.at("error").is_null());
    EXPECT_TRUE(usb.at("devices_seen").is_number_integer());
    EXPECT_TRUE(usb.at("hotplug_supported").is_boolean());
  } else {
    EXPECT_TRUE(usb.at("error").is_string());
    EXPECT_TRUE(usb.at("devices_seen").is_null());
    EXPECT_TRUE(usb.at("hotplug_supported").is_null());
    EXPECT_TRUE(usb.at("next_step").is_string());
  }
  for (const auto& t : usb["touches"]) {
    for (const char* k : {"bus", "address"}) EXPECT_TRUE(t.at(k).is_number_integer()) << k;
    EXPECT_EQ(t.at("vendor_id").get<std::string>(), "2988");
    const std::string access = t.at("access").get<std::string>();
    EXPECT_TRUE(access == "ok" || access == "permission_denied" || access == "open_failed") << access;
    EXPECT_EQ(t.at("udev_rule").is_string(), access == "permission_denied");
    EXPECT_TRUE(t.contains("serial") && t.contains("open_error"));
  }
  EXPECT_TRUE(usb.contains("next_step"));

  const auto& oh = j.at("openhaptics");
  EXPECT_TRUE(oh.at("library").is_string());
  ASSERT_TRUE(oh.at("found").is_boolean());
  for (const char* k : {"path", "reason", "device", "next_step"}) EXPECT_TRUE(oh.contains(k)) << k;
  EXPECT_TRUE(j.at("haptic_session_ready").is_boolean());
  EXPECT_TRUE(j.at("missing").is_array());
}

bool contains(const nlohmann::json& array, const std::string& s) {
  for (const auto& e : array)
    if (e == s) return true;
  return false;
}

TEST_F(HapticsCliTest, DevicesJsonSaysWhatIsMissingAndWhy) {
  const auto j = devices_json("env -u HERITAGE_LIBHD " + bin() + " devices --libhd /nonexistent/libHD.so");
  expect_devices_shape(j);
  const auto& oh = j["openhaptics"];
  EXPECT_FALSE(oh["found"].get<bool>());
  EXPECT_EQ(oh["library"].get<std::string>(), "/nonexistent/libHD.so");
  EXPECT_NE(oh["reason"].get<std::string>().find("/nonexistent/libHD.so"), std::string::npos) << oh;  // dlerror names it
  EXPECT_TRUE(oh["path"].is_null());
  EXPECT_TRUE(oh["device"].is_null());
  EXPECT_NE(oh["next_step"].get<std::string>().find("OpenHaptics"), std::string::npos);
  EXPECT_FALSE(j["haptic_session_ready"].get<bool>());
  EXPECT_TRUE(contains(j["missing"], "openhaptics_runtime")) << j["missing"];
  // No Touch on this machine's USB (or no USB at all): said either way.
  EXPECT_TRUE(contains(j["missing"], "usb_touch")) << j["missing"];
}

TEST_F(HapticsCliTest, DevicesJsonReportsTheRuntimeAndTheDevicesLimits) {
  const auto j = devices_json("HERITAGE_LIBHD=" + std::string(HERITAGE_FAKE_LIBHD) + " " + bin() + " devices");
  expect_devices_shape(j);
  const auto& oh = j["openhaptics"];
  EXPECT_TRUE(oh["found"].get<bool>());
  EXPECT_NE(oh["path"].get<std::string>().find("libHD.so"), std::string::npos) << oh;
  EXPECT_TRUE(oh["reason"].is_null());
  EXPECT_TRUE(oh["device"]["initialised"].get<bool>());
  EXPECT_TRUE(oh["device"]["error"].is_null());
  EXPECT_EQ(oh["device"]["limits"]["nominal_max_stiffness_N_per_m"].get<double>(), 500.0);  // what the fake reports
  EXPECT_TRUE(oh["next_step"].is_null());
  EXPECT_TRUE(j["haptic_session_ready"].get<bool>());
  EXPECT_FALSE(contains(j["missing"], "openhaptics_runtime"));
  EXPECT_FALSE(contains(j["missing"], "openhaptics_device"));
}

TEST_F(HapticsCliTest, WallWithTremorAndDelayShowsTheSeedsWallBuzzing) {
  const std::string seed = "--stiffness-N-per-m 800 --damping-Ns-per-m 0 --seconds 3 --transport-delay-ticks 1";
  const auto off = wall(seed + " --passivity off");
  ASSERT_FALSE(off.is_discarded());
  EXPECT_NEAR(off["tremor_rms_m"].get<double>(), 0.1e-3, 1e-15);  // the default hand trembles
  EXPECT_EQ(off["transport_delay_ticks"].get<int>(), 1);
  EXPECT_NEAR(off["device_damping_Ns_per_m"].get<double>(), 0.75, 1e-12);
  EXPECT_TRUE(off["sustained_oscillation"].get<bool>());
  EXPECT_GT(off["window_port_energy_generated_J"].get<double>(), 1e-3);
  const auto on = wall(seed + " --passivity on");
  EXPECT_FALSE(on["sustained_oscillation"].get<bool>());
  EXPECT_LT(on["net_energy_generated_J"].get<double>(), 1e-4);
  EXPECT_LT(on["window_port_energy_generated_J"].get<double>(), 3e-5);
  // The stock stiffness with the same hand and delay: no buzz.
  const auto stock = wall("--stiffness-N-per-m 400 --damping-Ns-per-m 0 --seconds 3 --transport-delay-ticks 1 --passivity off");
  EXPECT_FALSE(stock["sustained_oscillation"].get<bool>());
  EXPECT_GT(stock["tremor_response_rms_m"].get<double>(), 0.0);
}

TEST_F(HapticsCliTest, BadTremorOrDelayIsExitTwoNamingTheFlag) {
  const std::string base = bin() + " haptics wall --stiffness-N-per-m 400 --damping-Ns-per-m 0 --passivity on --seconds 1 ";
  auto r = ::heritage::testing::run_command(base + "--tremor-Hz 50");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--tremor-Hz"), std::string::npos) << r.output;
  r = ::heritage::testing::run_command(base + "--tremor-rms-mm -1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--tremor-rms-mm"), std::string::npos) << r.output;
  r = ::heritage::testing::run_command(base + "--transport-delay-ticks 9");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--transport-delay-ticks"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace heritage::engine::haptics
