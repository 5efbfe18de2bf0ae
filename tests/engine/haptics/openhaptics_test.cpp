// OpenHapticsDevice against the fake libHD.so built by these tests: the real
// dlopen, dlsym, frame and scheduler path.
#include "engine/haptics/openhaptics_device.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <thread>

#include <dlfcn.h>

#include "engine/haptics/detail/hd_api.hpp"  // the HD codes, to check their messages
#include "common/seqlock.hpp"
#include "engine/haptics/servo_loop.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::engine::haptics {
namespace {

class OpenHapticsTest : public ::heritage::testing::HeritageTest {
 protected:
  void TearDown() override {
    unsetenv("FAKE_HD_FAIL");
    HeritageTest::TearDown();
  }
};

struct PushDown {
  std::uint64_t calls = 0;
  engine::ForceCommand operator()(const engine::DeviceSample&, double) noexcept {
    ++calls;
    return engine::ForceCommand{glm::dvec3(0.0, 0.0, -0.05)};
  }
};

TEST_F(OpenHapticsTest, InitialisesRunsTheServoCallbackReadsLimitsAndShutsDown) {
  auto opened = OpenHapticsDevice::open(OpenHapticsOptions{HERITAGE_FAKE_LIBHD, ""});
  ASSERT_TRUE(opened.ok()) << opened.error().message();
  OpenHapticsDevice& dev = **opened;
  // The fake reports the Touch's figures in HD's units (N/mm, N*s/mm).
  EXPECT_DOUBLE_EQ(dev.limits().nominal_max_stiffness_N_per_m, 500.0);
  EXPECT_DOUBLE_EQ(dev.limits().nominal_max_damping_Ns_per_m, 3.0);
  EXPECT_DOUBLE_EQ(dev.limits().peak_force_N, 3.3);
  EXPECT_DOUBLE_EQ(dev.limits().continuous_force_N, 0.88);

  PushDown step;
  SafetyParams sp = SafetyParams::for_device(dev.limits());
  sp.ramp_s = 0.05;
  // Scheduler jitter on a shared CI machine must not trip the watchdog here:
  // after a trip the start-up rule waits for a small command, which this
  // constant push never gives, so the force would stay zero (a 2-core CI run
  // under ctest -j2 once stalled the fake's thread past 50 ms).
  sp.watchdog_timeout_s = 0.25;
  common::Seqlock<ServoSnapshot> snapshot;
  ServoCore core(dev, bind_step(step), sp, PassivityParams::for_device(dev.limits(), false), nullptr, &snapshot);
  ASSERT_TRUE(dev.start(core).ok());
  // Watch what the servo sends while it runs, as the session's UI thread does:
  // on a loaded machine a stall longer than the watchdog can still zero the
  // force and re-arm the start-up rule just before the end (CI, load 16).
  double most_negative_sent_z_N = 0.0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
  while (std::chrono::steady_clock::now() < until) {
    most_negative_sent_z_N = std::min(most_negative_sent_z_N, snapshot.load().sent_force_N.z);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  dev.stop();
  const std::uint64_t calls = step.calls;
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(step.calls, calls);  // the scheduler really stopped
  EXPECT_GT(calls, 100u);
  EXPECT_EQ(dev.callbacks(), calls);
  EXPECT_EQ(dev.servo_errors(), 0u) << hd::error_message(dev.last_servo_error(), 0);
  // Samples arrived in metres: the fake starts the tip at 10 mm on each axis.
  const engine::DeviceSample s = core.last().sample;
  EXPECT_NEAR(s.position_m.x, 0.01, 0.005);
  EXPECT_EQ(s.buttons, 1u);
  // Engaged and pushing down, within the commanded force (a scheduler
  // hiccup may have re-armed the ramp, so only the sign and the bound are
  // certain), at some time during the run; the counters say why if not.
  const SafetyCounters& c = core.last().safety;
  EXPECT_LT(most_negative_sent_z_N, 0.0) << "watchdog gaps " << c.watchdog_tick_gap << ", stale " << c.watchdog_stale_sample
                                         << ", start-up holds " << c.startup_hold << ", safe states " << c.safe_state_entries;
  EXPECT_GE(most_negative_sent_z_N, -0.05 - 1e-12);
  EXPECT_LE(core.last().sent_force_N.z, 0.0);
}

TEST_F(OpenHapticsTest, InitFailureGivesTheClearMessage) {
  setenv("FAKE_HD_FAIL", "init", 1);
  auto opened = OpenHapticsDevice::open(OpenHapticsOptions{HERITAGE_FAKE_LIBHD, ""});
  ASSERT_FALSE(opened.ok());
  const std::string m = opened.error().message();
  EXPECT_NE(m.find("hdInitDevice"), std::string::npos) << m;
  EXPECT_NE(m.find("HD_COMM_ERROR"), std::string::npos) << m;
  EXPECT_NE(m.find("check the USB cable"), std::string::npos) << m;
}

TEST_F(OpenHapticsTest, SchedulerFailureGivesTheClearMessage) {
  setenv("FAKE_HD_FAIL", "scheduler", 1);
  auto opened = OpenHapticsDevice::open(OpenHapticsOptions{HERITAGE_FAKE_LIBHD, ""});
  ASSERT_TRUE(opened.ok()) << opened.error().message();
  PushDown step;
  ServoCore core(**opened, bind_step(step), SafetyParams::for_device((*opened)->limits()),
                 PassivityParams::for_device((*opened)->limits(), false));
  const common::Status s = (*opened)->start(core);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message().find("HD_TIMER_ERROR"), std::string::npos) << s.error().message();
}

TEST_F(OpenHapticsTest, MissingLibraryAndMissingEntryPointAreNamed) {
  auto none = OpenHapticsDevice::open(OpenHapticsOptions{"/nonexistent/libHD.so", ""});
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message().find("cannot load the OpenHaptics runtime"), std::string::npos);
  EXPECT_NE(none.error().message().find("--libhd"), std::string::npos);

  auto incomplete = OpenHapticsDevice::open(OpenHapticsOptions{HERITAGE_INCOMPLETE_LIBHD, ""});
  ASSERT_FALSE(incomplete.ok());
  EXPECT_NE(incomplete.error().message().find("hdDisableDevice"), std::string::npos) << incomplete.error().message();

  EXPECT_TRUE(probe_hd_runtime(HERITAGE_FAKE_LIBHD).found);
  EXPECT_FALSE(probe_hd_runtime(HERITAGE_INCOMPLETE_LIBHD).found);
}

TEST_F(OpenHapticsTest, EveryKnownErrorCodeHasANameAndAnExplanation) {
  for (hd::HDerror code : {hd::kInvalidEnum, hd::kInvalidValue, hd::kInvalidOperation, hd::kInvalidInputType,
                           hd::kBadHandle, hd::kWarmMotors, hd::kExceededMaxForce, hd::kExceededMaxForceImpulse,
                           hd::kExceededMaxVelocity, hd::kForceError, hd::kDeviceFault, hd::kDeviceAlreadyInitiated,
                           hd::kCommError, hd::kCommConfigError, hd::kTimerError, hd::kIllegalBegin, hd::kIllegalEnd,
                           hd::kFrameError, hd::kInvalidPriority, hd::kSchedulerFull, hd::kInvalidLicense}) {
    EXPECT_FALSE(hd::error_name(code).empty()) << code;
    EXPECT_EQ(hd::error_message(code, 0).find("no description"), std::string::npos) << code;
  }
  EXPECT_NE(hd::error_message(0x0777, 3).find("unknown HD error (0x0777, internal 3)"), std::string::npos);
}

}  // namespace
}  // namespace heritage::engine::haptics
