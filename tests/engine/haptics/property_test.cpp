// Property test: 1e5 randomized trajectories through the servo body
// (passivity control + Safety), with NaN and Inf in the commands and the
// samples, 10 cm teleports in one tick and 50 ms stalls of the sample stream.
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include <glm/geometric.hpp>

#include "engine/haptics/servo_loop.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::engine::haptics {
namespace {

class SafetyPropertyTest : public ::heritage::testing::HeritageTest {};

constexpr double kT = 1e-3;

// A scripted device: the test decides each sample; end_tick records the force.
class ScriptedDevice final : public Device {
 public:
  std::string_view name() const noexcept override { return "scripted"; }
  const DeviceLimits& limits() const noexcept override { return limits_; }
  engine::DeviceSample begin_tick() noexcept override { return next; }
  void end_tick(const engine::ForceCommand& c) noexcept override { sent = c.force_N; }
  engine::DeviceSample next{};
  glm::dvec3 sent{0.0};

 private:
  DeviceLimits limits_ = touch_limits();
};

struct RandomStep {
  std::mt19937_64* rng;
  int mode = 0;
  engine::ForceCommand operator()(const engine::DeviceSample& s, double) noexcept {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_int_distribution<int> pick(0, 99);
    engine::ForceCommand f;
    switch (mode) {
      case 0: f.force_N = glm::dvec3(u(*rng), u(*rng), u(*rng)) * 10.0; break;   // anything up to 17 N
      case 1: f.force_N = -1000.0 * s.position_m; break;                       // a stiff spring to home
      default: f.force_N = glm::dvec3(0.0, 0.0, 2.0 * u(*rng)); break;
    }
    const int p = pick(*rng);
    if (p == 0) f.force_N.x = std::numeric_limits<double>::quiet_NaN();
    if (p == 1) f.force_N.y = std::numeric_limits<double>::infinity();
    if (p == 2) f.force_N.z = -std::numeric_limits<double>::infinity();
    return f;
  }
};

TEST_F(SafetyPropertyTest, RandomTrajectoriesNeverBreakTheInvariants) {
  constexpr int kTrajectories = 100000;
  constexpr int kTicks = 40;   // most trajectories; those with a stall run longer
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 99);
  std::uint64_t nan_sent = 0, over_peak = 0, impulse_broken = 0, watchdog_late = 0;
  std::uint64_t stalls = 0, teleports = 0, bad_samples = 0, ticks = 0;

  for (int t = 0; t < kTrajectories; ++t) {
    ScriptedDevice device;
    RandomStep step{&rng, t % 3};
    SafetyParams sp = SafetyParams::for_device(device.limits());
    sp.ramp_s = (t % 2) ? 0.0 : 0.01;  // half with a short ramp, half without
    ServoCore core(device, bind_step(step), sp, PassivityParams::for_device(device.limits(), t % 4 != 0));
    const double budget_N = sp.max_force_rate_N_per_s * kT * (1.0 + 1e-12);
    const double peak_N = sp.peak_force_N * (1.0 + 1e-12);

    const bool stall = pick(rng) < 10;
    const int stall_start = 5 + pick(rng) % 10;
    const int stall_ticks = 50;  // 50 ms
    const int n = stall ? stall_start + stall_ticks + 10 : kTicks;
    stalls += stall;
    glm::dvec3 pos(u(rng), u(rng), u(rng));
    pos *= 0.02;
    glm::dvec3 prev(0.0);
    engine::DeviceSample frozen{};
    for (int k = 0; k < n; ++k) {
      const bool stalled = stall && k >= stall_start && k < stall_start + stall_ticks;
      if (!stalled) {
        glm::dvec3 vel = glm::dvec3(u(rng), u(rng), u(rng)) * 0.3;
        pos += vel * kT;
        const int p = pick(rng);
        if (p < 3) {  // a 10 cm teleport in one tick
          pos += glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)) + glm::dvec3(1e-9)) * 0.1;
          ++teleports;
        }
        engine::DeviceSample s;
        s.position_m = pos;
        s.velocity_m_per_s = vel;
        s.tick = static_cast<std::uint64_t>(k);
        s.time_s = k * kT;
        if (p == 3) { s.position_m.y = std::numeric_limits<double>::quiet_NaN(); ++bad_samples; }
        if (p == 4) { s.velocity_m_per_s.z = std::numeric_limits<double>::infinity(); ++bad_samples; }
        if (glm::length(pos) > 0.06) pos *= 0.5;  // stay mostly inside the workspace
        device.next = s;
        frozen = s;
      } else {
        device.next = frozen;  // the device stopped updating
      }
      core.tick(k * kT);
      ++ticks;
      const glm::dvec3 f = device.sent;
      const bool finite = std::isfinite(f.x) && std::isfinite(f.y) && std::isfinite(f.z);
      if (!finite) ++nan_sent;
      if (finite && glm::length(f) > peak_N) ++over_peak;
      // The safe state (exactly zero) is always allowed; any other change is bounded.
      if (finite && f != glm::dvec3(0.0) && glm::length(f - prev) > budget_N) ++impulse_broken;
      // The last fresh sample was at stall_start - 1: zero by 2 ms after it.
      if (stalled && k >= stall_start + 1 && f != glm::dvec3(0.0)) ++watchdog_late;
      prev = f;
    }
  }
  EXPECT_EQ(nan_sent, 0u);
  EXPECT_EQ(over_peak, 0u);
  EXPECT_EQ(impulse_broken, 0u);
  EXPECT_EQ(watchdog_late, 0u);
  // The faults were really injected.
  EXPECT_GT(stalls, 5000u);
  EXPECT_GT(teleports, 50000u);
  EXPECT_GT(bad_samples, 50000u);
  EXPECT_GT(ticks, 4000000u);
}

}  // namespace
}  // namespace heritage::engine::haptics
