// Losing the haptic device mid-trial, below the windows: LiveEngine reads a
// loss signal every tick and, in the tick it turns true, returns zero force
// and pauses the trial (its clock stops), refuses a resume while the device
// is lost and leaves the trial paused when it answers again; and
// OpenHapticsDevice on the fake libHD (FAKE_HD_FAULT_FILE) marks itself lost
// in the frame the runtime reports HD_COMM_ERROR, sends no nonzero force
// while lost, and is found again after kRecoveryFrames clean frames.
#include <gtest/gtest.h>

#include <dlfcn.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include <glm/geometric.hpp>

#include "engine/haptics/openhaptics_device.hpp"
#include "engine/haptics/servo_loop.hpp"
#include "tests/app/live_engine_fixture.hpp"

namespace heritage::testing {
namespace {

using study::app::EngineCommand;
using study::app::LiveEngine;
using study::app::TrialWorld;

struct LossFlag {
  std::atomic<bool> flag{false};
  bool lost() const noexcept { return flag.load(); }
};

class DeviceLossTest : public LiveEngineFixture {
 protected:
  static void send(LiveEngine& e, EngineCommand::Kind kind) {
    EngineCommand c;
    c.kind = kind;
    ASSERT_TRUE(e.send(c));
  }
};

TEST_F(DeviceLossTest, LiveEngineZeroesTheForceAndPausesInTheTickTheDeviceIsLost) {
  study::LoggerChannels channels(1024, 8192);
  LiveEngine engine(channels, 1e-3, 100);
  LossFlag device;
  engine.set_loss_signal(study::app::loss_signal_of(device));
  TrialWorld world(*model_);
  EngineCommand start;
  start.kind = EngineCommand::Kind::start_trial;
  start.world = &world;
  start.trial_id = 7;
  ASSERT_TRUE(engine.send(start));
  const glm::dvec3 c = model_->scene().hoop->center_m;
  const glm::dvec3 up(0.0, 3e-3, 0.0), shallow(0.0, -0.5e-3, 0.0);
  move(engine, c + up, c + up);
  // Pressed into the silk (not through): the fabric pushes back.
  ASSERT_GT(move(engine, c + up, c + shallow), 0.05);
  const double t_before = engine.status().trial_time_s;

  device.flag = true;
  EXPECT_EQ(glm::length(engine(at(c + shallow), 1e-3).force_N), 0.0) << "zero in the very tick";
  study::app::LiveStatus s = engine.status();
  EXPECT_TRUE(s.device_lost);
  EXPECT_TRUE(s.paused);
  EXPECT_EQ(s.device_losses, 1u);
  for (int k = 0; k < 200; ++k) EXPECT_EQ(glm::length(engine(at(c + shallow), 1e-3).force_N), 0.0);
  EXPECT_EQ(engine.status().trial_time_s, t_before) << "a paused trial's clock stands still";

  // A resume is refused while the device is lost.
  send(engine, EngineCommand::Kind::resume);
  engine(at(c + shallow), 1e-3);
  EXPECT_TRUE(engine.acknowledged());
  EXPECT_TRUE(engine.status().paused);

  // Back: no longer lost, but paused until the experimenter resumes.
  device.flag = false;
  EXPECT_EQ(glm::length(engine(at(c + shallow), 1e-3).force_N), 0.0);
  EXPECT_FALSE(engine.status().device_lost);
  EXPECT_TRUE(engine.status().paused);
  send(engine, EngineCommand::Kind::resume);
  const glm::dvec3 again = engine(at(c + shallow), 1e-3).force_N;
  EXPECT_FALSE(engine.status().paused);
  EXPECT_GT(glm::length(again), 0.05);
  EXPECT_GT(engine.status().trial_time_s, t_before);

  // Lost between trials: the next trial starts paused.
  send(engine, EngineCommand::Kind::stop_trial);
  engine(at(c + up), 1e-3);
  device.flag = true;
  engine(at(c + up), 1e-3);
  EXPECT_EQ(engine.status().device_losses, 2u);
  TrialWorld second(*model_);
  start.world = &second;
  start.trial_id = 8;
  ASSERT_TRUE(engine.send(start));
  engine(at(c + up), 1e-3);
  EXPECT_EQ(engine.status().trial_id, 8);
  EXPECT_TRUE(engine.status().paused);
  EXPECT_EQ(second.state.tick, 0u) << "nothing stepped on a lost device";
  EXPECT_EQ(channels.events_dropped(), 0u);
}

#ifdef HERITAGE_FAKE_LIBHD
struct PushDown {
  engine::ForceCommand operator()(const engine::DeviceSample&, double) noexcept {
    return engine::ForceCommand{glm::dvec3(0.0, 0.0, -0.05)};
  }
};

// The fake's test hooks, from the library the device loaded (dlopen returns the same one).
struct FakeHooks {
  void* library = nullptr;
  std::uint64_t (*nonzero_while_lost)() = nullptr;
  std::uint64_t (*nonzero_before_loss)() = nullptr;
  void (*last_force)(double*) = nullptr;
  FakeHooks() {
    library = dlopen(HERITAGE_FAKE_LIBHD, RTLD_NOW | RTLD_LOCAL);
    if (!library) return;
    nonzero_while_lost = reinterpret_cast<std::uint64_t (*)()>(dlsym(library, "fake_hd_nonzero_forces_while_lost"));
    nonzero_before_loss = reinterpret_cast<std::uint64_t (*)()>(dlsym(library, "fake_hd_nonzero_forces_before_loss"));
    last_force = reinterpret_cast<void (*)(double*)>(dlsym(library, "fake_hd_last_force"));
  }
  ~FakeHooks() {
    if (library) dlclose(library);
  }
};

bool wait_for(const std::function<bool()>& condition, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return condition();
}

TEST_F(DeviceLossTest, OpenHapticsDeviceSendsNoForceWhileTheRuntimeReportsItLost) {
  namespace hx = engine::haptics;
  const auto fault = scratch() / "unplugged";
  ::setenv("FAKE_HD_FAULT_FILE", fault.c_str(), 1);
  auto opened = hx::OpenHapticsDevice::open(hx::OpenHapticsOptions{HERITAGE_FAKE_LIBHD, ""});
  ASSERT_TRUE(opened.ok()) << opened.error().message();
  hx::OpenHapticsDevice& dev = **opened;
  FakeHooks hooks;
  ASSERT_TRUE(hooks.nonzero_while_lost && hooks.nonzero_before_loss && hooks.last_force);
  PushDown step;
  hx::SafetyParams sp = hx::SafetyParams::for_device(dev.limits());
  sp.ramp_s = 0.02;
  sp.watchdog_timeout_s = 0.05;  // scheduler jitter on a loaded CI machine must not trip it
  hx::ServoCore core(dev, hx::bind_step(step), sp, hx::PassivityParams::for_device(dev.limits(), false));
  ASSERT_TRUE(dev.start(core).ok());
  ASSERT_TRUE(wait_for([&] { return hooks.nonzero_before_loss() > 50; }, 5.0)) << "the force reached the runtime";
  EXPECT_FALSE(dev.lost());

  std::ofstream(fault) << "unplugged\n";
  ASSERT_TRUE(wait_for([&] { return dev.lost(); }, 5.0));
  EXPECT_EQ(dev.losses(), 1u);
  EXPECT_EQ(hx::hd_error_name(dev.loss_error()), "HD_COMM_ERROR");
  const std::uint64_t callbacks = dev.callbacks();
  ASSERT_TRUE(wait_for([&] { return dev.callbacks() > callbacks + 100; }, 5.0)) << "the scheduler goes on";
  EXPECT_TRUE(dev.lost());
  EXPECT_EQ(hooks.nonzero_while_lost(), 0u);
  double f[3] = {1, 1, 1};
  hooks.last_force(f);
  EXPECT_EQ(f[0], 0.0);
  EXPECT_EQ(f[1], 0.0);
  EXPECT_EQ(f[2], 0.0);

  std::filesystem::remove(fault);
  ASSERT_TRUE(wait_for([&] { return !dev.lost(); }, 5.0)) << "found again after clean frames";
  ASSERT_TRUE(wait_for([&] {
    hooks.last_force(f);
    return f[2] < 0.0;
  }, 5.0)) << "force again once it is back";
  dev.stop();
  EXPECT_EQ(dev.losses(), 1u);
  EXPECT_EQ(hooks.nonzero_while_lost(), 0u);
  ::unsetenv("FAKE_HD_FAULT_FILE");
}
#endif

}  // namespace
}  // namespace heritage::testing
