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

}  // namespace
}  // namespace heritage::engine::haptics
