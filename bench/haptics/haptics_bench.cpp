// Haptic servo benchmarks (issue 4):
//  - BM_LoopJitter/*: a 1 kHz loop for 2 s; counters p50/p99/max wake-up
//    lateness [us]. "bare" is a plain clock_nanosleep(TIMER_ABSTIME) loop,
//    "servo" is ServoLoop running the full body (SimulatedTouch, a wall,
//    passivity, Safety), each with the default timer slack and with
//    PR_SET_TIMERSLACK = 1 ns, so the servo's p99 can be compared with the
//    bare loop measured in the same run.
//  - BM_LoopJitter/paired/seconds_each:N: the goal in one run, servo
//    p99 <= 1.2x the bare loop's p99. Both loops run under identical
//    conditions (same CPU, same policy: SCHED_FIFO when permitted or best
//    effort for both, timer slack 1 ns, memory locked when permitted),
//    interleaved in 1 s blocks (bare, servo, servo, bare, ...) so a change of
//    machine load hits both alike; N s of each (N = 10, or
//    $HERITAGE_JITTER_SECONDS_EACH). Counters: p50/p99/p99.9/max
//    and overruns of each, p99_ratio, goal_met; the label says it in words.
//  - BM_SafetyPassivityPerTick: the cost of PassivityController + Safety.
//  - BM_SimulatedTouchSubsteps/N: one servo period of the plant with N
//    substeps; the knob touch_substeps of `heritage bench report`
//    (bench/knob.hpp): counter "error" is the trajectory error [um] against
//    1024 substeps, the label marks SimulatedTouchParams' default.
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "bench/knob.hpp"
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

// The conditions both loops of the paired run share, settled once.
struct LoopConditions {
  bool fifo = false;     // SCHED_FIFO permitted (then both loops use it)
  bool mlocked = false;  // mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  int cpu = -1;          // the CPU both loops are pinned to
};

constexpr int kFifoPriority = 80;

bool pin_and_schedule(pthread_t thread, const LoopConditions& c) {
  bool ok = true;
  if (c.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(c.cpu), &set);
    ok = pthread_setaffinity_np(thread, sizeof set, &set) == 0;
  }
  if (c.fifo) {
    sched_param sp{};
    sp.sched_priority = kFifoPriority;
    ok = pthread_setschedparam(thread, SCHED_FIFO, &sp) == 0 && ok;
  }
  return ok;
}

const LoopConditions& loop_conditions() {
  static const LoopConditions c = [] {
    LoopConditions out;
    out.mlocked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0)
      for (int i = CPU_SETSIZE - 1; i >= 0; --i)
        if (CPU_ISSET(i, &set)) {
          out.cpu = i;  // the highest CPU we may use: usually the least busy with interrupts
          break;
        }
    std::thread probe([] { std::this_thread::sleep_for(std::chrono::milliseconds(1)); });
    sched_param sp{};
    sp.sched_priority = kFifoPriority;
    out.fifo = pthread_setschedparam(probe.native_handle(), SCHED_FIFO, &sp) == 0;
    probe.join();
    return out;
  }();
  return c;
}

struct Wall {
  double stiffness_N_per_m = 400.0;
  heritage::engine::ForceCommand operator()(const heritage::engine::DeviceSample& s, double) const noexcept {
    heritage::engine::ForceCommand f;
    if (s.position_m.z < 0) f.force_N.z = -stiffness_N_per_m * s.position_m.z;
    return f;
  }
};

bool servo_block(const LoopConditions& c, double seconds, hx::PeriodStats& stats) {
  hx::SimulatedTouch touch;
  Wall wall;
  hx::ServoCore core(touch, hx::bind_step(wall), hx::SafetyParams::for_device(touch.limits()),
                     hx::PassivityParams::for_device(touch.limits(), true));
  hx::ServoLoopParams lp;
  lp.timer_slack_ns = 1;
  lp.try_fifo = c.fifo;
  lp.fifo_priority = kFifoPriority;
  lp.cpu = c.cpu;
  hx::ServoLoop loop(core, lp);
  heritage::common::Log quiet([](const heritage::common::LogRecord&) {});
  if (!loop.start(quiet).ok()) return false;
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  loop.stop();
  stats.merge(loop.stats());
  return true;
}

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

// The bare loop: ServoLoop::run() without the tick, on a thread set up as
// ServoLoop sets up its own.
void bare_block(const LoopConditions& c, double seconds, hx::PeriodStats& stats) {
  std::thread t([&] {
    prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);
    constexpr std::int64_t period_ns = 1000000;
    std::int64_t deadline = now_ns();
    const auto n = static_cast<std::int64_t>(seconds * 1000);
    for (std::int64_t i = 0; i < n; ++i) {
      deadline += period_ns;
      timespec ts{static_cast<time_t>(deadline / 1000000000LL), static_cast<long>(deadline % 1000000000LL)};
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
      }
      stats.record(now_ns() - deadline);
      const std::int64_t end = now_ns();
      if (end > deadline + period_ns) {
        stats.record_overrun();
        const std::int64_t behind = (end - deadline) / period_ns;
        stats.record_missed(static_cast<std::uint64_t>(behind));
        deadline += behind * period_ns;
        i += behind;
      }
    }
  });
  pin_and_schedule(t.native_handle(), c);
  t.join();
}

void BM_LoopJitterPaired(benchmark::State& state) {
  const LoopConditions& c = loop_conditions();
  const int blocks_each = static_cast<int>(state.range(0));
  for (auto _ : state) {
    hx::PeriodStats bare, servo;
    for (int i = 0; i < 2 * blocks_each; ++i) {
      // bare, servo, servo, bare, bare, servo, ...: neither loop always runs first
      const bool bare_turn = (i % 4 == 0) || (i % 4 == 3);
      hx::PeriodStats block;
      if (bare_turn) {
        bare_block(c, 1.0, block);
        bare.merge(block);
      } else {
        if (!servo_block(c, 1.0, block)) {
          state.SkipWithError("could not start the servo thread");
          return;
        }
        servo.merge(block);
      }
    }
    const double ratio = servo.quantile_us(0.99) / std::max(1.0, bare.quantile_us(0.99));
    auto put = [&](const char* prefix, const hx::PeriodStats& s) {
      const std::string p(prefix);
      state.counters[p + "_p50_us"] = s.quantile_us(0.50);
      state.counters[p + "_p99_us"] = s.quantile_us(0.99);
      state.counters[p + "_p999_us"] = s.quantile_us(0.999);
      state.counters[p + "_max_us"] = s.max_us();
      state.counters[p + "_overruns"] = static_cast<double>(s.overruns());
      state.counters[p + "_ticks"] = static_cast<double>(s.count());
    };
    put("bare", bare);
    put("servo", servo);
    state.counters["p99_ratio"] = ratio;
    state.counters["goal_met"] = ratio <= 1.2 ? 1.0 : 0.0;
    state.counters["fifo"] = c.fifo ? 1.0 : 0.0;
    state.counters["mlocked"] = c.mlocked ? 1.0 : 0.0;
    state.counters["cpu"] = c.cpu;
    double load[1] = {0.0};
    if (getloadavg(load, 1) == 1) state.counters["load1"] = load[0];
    char label[256];
    std::snprintf(label, sizeof label, "%s, %s, CPU %d, load %.1f: servo p99 %.0f us vs bare %.0f us = %.2fx (goal <= 1.2x: %s)",
                  c.fifo ? "SCHED_FIFO" : "best effort", c.mlocked ? "mlocked" : "not mlocked", c.cpu, load[0],
                  servo.quantile_us(0.99), bare.quantile_us(0.99), ratio, ratio <= 1.2 ? "met" : "missed");
    state.SetLabel(label);
  }
}
// N = $HERITAGE_JITTER_SECONDS_EACH (1..3600), 10 s when unset.
int jitter_seconds_each() {
  const char* e = std::getenv("HERITAGE_JITTER_SECONDS_EACH");
  const int v = e ? std::atoi(e) : 10;
  return v >= 1 && v <= 3600 ? v : 10;
}
BENCHMARK(BM_LoopJitterPaired)->Name("BM_LoopJitter/paired")->ArgName("seconds_each")->Arg(jitter_seconds_each())
    ->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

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
  // Timed on the same driven trajectory (its hand targets and forces made
  // beforehand), so the tip slides, stops and reverses as in a trial: a held
  // tip would time only the plant's held-axis shortcut.
  constexpr int kPeriods = 1000;
  std::vector<glm::dvec3> targets_m, forces_N;
  for (int k = 0; k < kPeriods; ++k) {
    targets_m.emplace_back(0.0, 0.0, 0.01 * std::sin(0.02 * k));
    forces_N.emplace_back(0.0, 0.0, 0.5 * std::cos(0.05 * k));
  }
  int k = 0;
  for (auto _ : state) {
    touch.set_hand_target(targets_m[static_cast<std::size_t>(k)]);
    benchmark::DoNotOptimize(touch.begin_tick());
    touch.end_tick(heritage::engine::ForceCommand{forces_N[static_cast<std::size_t>(k)]});
    k = k + 1 == kPeriods ? 0 : k + 1;
  }
  // after 1 s of a driven trajectory
  heritage::bench::report_knob(state,
                               {.knob = "touch_substeps", .value = std::to_string(n) + " substeps",
                                .is_default = n == hx::SimulatedTouchParams{}.substeps, .error_unit = "um"},
                               err_m * 1e6);
}
BENCHMARK(BM_SimulatedTouchSubsteps)->RangeMultiplier(2)->Range(1, 64);

}  // namespace
