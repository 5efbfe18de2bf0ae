// Haptic servo benchmarks (issue 4):
//  - BM_LoopJitter/*: a 1 kHz loop for 2 s; counters p50/p99/max wake-up
//    lateness [us]. "bare" is a plain clock_nanosleep(TIMER_ABSTIME) loop,
//    "servo" is ServoLoop running the full body (SimulatedTouch, a wall,
//    passivity, Safety), each with the default timer slack and with
//    PR_SET_TIMERSLACK = 1 ns, so the servo's p99 can be compared with the
//    bare loop measured in the same run.
//  - BM_SafetyPassivityPerTick: the cost of PassivityController + Safety.
//  - BM_SimulatedTouchSubsteps/N: one servo period of the plant with N
//    substeps; counter err_um is the trajectory error against 1024 substeps.
#include <benchmark/benchmark.h>
#include <sys/prctl.h>
#include <time.h>

#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "common/log.hpp"
#include "engine/haptics/period_stats.hpp"
#include "engine/haptics/servo_loop.hpp"
#include "engine/haptics/simulated_touch.hpp"

namespace hx = heritage::engine::haptics;

namespace {

constexpr double kSeconds = 2.0;

void report(benchmark::State& state, const hx::PeriodStats& s) {
  state.counters["p50_us"] = s.quantile_us(0.50);
  state.counters["p99_us"] = s.quantile_us(0.99);
  state.counters["p999_us"] = s.quantile_us(0.999);
  state.counters["max_us"] = s.max_us();
  state.counters["overruns"] = static_cast<double>(s.overruns());
  state.counters["ticks"] = static_cast<double>(s.count());
}

std::int64_t now_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

void BM_BareLoop(benchmark::State& state) {
  const long slack_ns = state.range(0);
  for (auto _ : state) {
    hx::PeriodStats stats;
    std::thread t([&] {
      if (slack_ns > 0) prctl(PR_SET_TIMERSLACK, static_cast<unsigned long>(slack_ns), 0, 0, 0);
      std::int64_t deadline = now_ns();
      const auto n = static_cast<int>(kSeconds * 1000);
      for (int i = 0; i < n; ++i) {
        deadline += 1000000;
        timespec ts{static_cast<time_t>(deadline / 1000000000LL), static_cast<long>(deadline % 1000000000LL)};
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
        stats.record(now_ns() - deadline);
      }
    });
    t.join();
    report(state, stats);
  }
}
BENCHMARK(BM_BareLoop)->Name("BM_LoopJitter/bare/slack_ns")->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

struct Wall {
  double stiffness_N_per_m = 400.0;
  heritage::engine::ForceCommand operator()(const heritage::engine::DeviceSample& s, double) const noexcept {
    heritage::engine::ForceCommand f;
    if (s.position_m.z < 0) f.force_N.z = -stiffness_N_per_m * s.position_m.z;
    return f;
  }
};

void BM_ServoLoop(benchmark::State& state) {
  const long slack_ns = state.range(0);
  const bool fifo = state.range(1) != 0;
  for (auto _ : state) {
    hx::SimulatedTouch touch;
    Wall wall;
    hx::ServoCore core(touch, hx::bind_step(wall), hx::SafetyParams::for_device(touch.limits()),
                       hx::PassivityParams::for_device(touch.limits(), true));
    hx::ServoLoopParams lp;
    lp.timer_slack_ns = slack_ns;
    lp.try_fifo = fifo;
    hx::ServoLoop loop(core, lp);
    heritage::common::Log quiet([](const heritage::common::LogRecord&) {});
    if (!loop.start(quiet).ok()) {
      state.SkipWithError("could not start the servo thread");
      return;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(kSeconds));
    loop.stop();
    if (fifo && !loop.realtime()) {
      state.SkipWithError("SCHED_FIFO not permitted here");
      return;
    }
    report(state, loop.stats());
    state.counters["missed"] = static_cast<double>(loop.stats().missed());
  }
}
BENCHMARK(BM_ServoLoop)->Name("BM_LoopJitter/servo/slack_ns,fifo")->Args({0, 0})->Args({1, 0})->Args({1, 1})
    ->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// A device that costs nothing, so only passivity + Safety are timed.
class NullDevice final : public hx::Device {
 public:
  std::string_view name() const noexcept override { return "null"; }
  const hx::DeviceLimits& limits() const noexcept override { return limits_; }
  heritage::engine::DeviceSample begin_tick() noexcept override { return {}; }
  void end_tick(const heritage::engine::ForceCommand&) noexcept override {}

 private:
  hx::DeviceLimits limits_ = hx::touch_limits();
};

void BM_SafetyPassivityPerTick(benchmark::State& state) {
  hx::Safety safety(hx::SafetyParams::for_device(hx::touch_limits()));
  hx::PassivityController pc(hx::PassivityParams::for_device(hx::touch_limits(), true));
  heritage::engine::DeviceSample s;
  std::uint64_t k = 0;
  for (auto _ : state) {
    s.tick = k;
    s.time_s = k * 1e-3;
    s.position_m.z = -0.002 + 0.001 * std::sin(0.01 * static_cast<double>(k));
    s.velocity_m_per_s.z = 0.01 * std::cos(0.01 * static_cast<double>(k));
    const heritage::engine::ForceCommand env{glm::dvec3(0.0, 0.0, -800.0 * s.position_m.z)};
    const auto damped = pc.apply(s, env);
    const auto sent = safety.apply(s, damped, s.time_s);
    pc.sent(sent);
    benchmark::DoNotOptimize(sent);
    ++k;
  }
}
BENCHMARK(BM_SafetyPassivityPerTick);

double final_z(int substeps, int periods) {
  hx::SimulatedTouchParams p;
  p.substeps = substeps;
  p.encoder_resolution_m = 0.0;
  hx::SimulatedTouch touch(p);
  for (int k = 0; k < periods; ++k) {
    touch.set_hand_target(glm::dvec3(0.0, 0.0, 0.01 * std::sin(0.02 * k)));
    (void)touch.begin_tick();
    touch.end_tick(heritage::engine::ForceCommand{glm::dvec3(0.0, 0.0, 0.5 * std::cos(0.05 * k))});
  }
  return touch.plant().position_m.z;
}

void BM_SimulatedTouchSubsteps(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double err_m = std::fabs(final_z(n, 1000) - final_z(1024, 1000));
  hx::SimulatedTouchParams p;
  p.substeps = n;
  hx::SimulatedTouch touch(p);
  const heritage::engine::ForceCommand f{glm::dvec3(0.0, 0.0, 0.3)};
  for (auto _ : state) {
    benchmark::DoNotOptimize(touch.begin_tick());
    touch.end_tick(f);
  }
  state.counters["err_um"] = err_m * 1e6;  // after 1 s of a driven trajectory
}
BENCHMARK(BM_SimulatedTouchSubsteps)->RangeMultiplier(2)->Range(1, 64);

}  // namespace
