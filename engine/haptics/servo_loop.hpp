// The 1 kHz haptic servo loop. ServoCore is the loop body: read a sample,
// run the step fixed at start-up, apply passivity control and Safety, send
// the force, publish a snapshot. ServoLoop drives that body from its own
// thread at absolute deadlines (clock_nanosleep, TIMER_ABSTIME,
// CLOCK_MONOTONIC), SCHED_FIFO where permitted; run_virtual() drives the same
// body under a virtual clock, deterministically, for tests and simulated
// participants; OpenHapticsDevice drives it from the vendor's scheduler.
// Nothing in the body allocates, locks, logs or throws.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>

#include "common/log.hpp"
#include "common/result.hpp"
#include "common/seqlock.hpp"
#include "common/spsc_ring.hpp"
#include "engine/device_io.hpp"
#include "engine/haptics/device.hpp"
#include "engine/haptics/passivity.hpp"
#include "engine/haptics/period_stats.hpp"
#include "engine/haptics/safety.hpp"

namespace heritage::engine::haptics {

// The per-tick computation (e.g. engine::step over a Model and State),
// as a plain function and context fixed when the core is built.
using StepFunction = engine::ForceCommand (*)(void* context, const engine::DeviceSample& sample,
                                              double dt_s) noexcept;
struct StepBinding {
  StepFunction function = nullptr;
  void* context = nullptr;
};

// Binds any callable `ForceCommand f(const DeviceSample&, double dt_s)`; the
// callable must outlive the core. An exception escaping it terminates.
template <typename F>
StepBinding bind_step(F& callable) {
  return StepBinding{[](void* c, const engine::DeviceSample& s, double dt_s) noexcept -> engine::ForceCommand {
                       return (*static_cast<F*>(c))(s, dt_s);
                     },
                     &callable};
}

// What the servo thread publishes every tick (trivially copyable).
struct ServoSnapshot {
  engine::DeviceSample sample{};
  glm::dvec3 step_force_N{0.0};  // [N] what the step asked for
  glm::dvec3 sent_force_N{0.0};  // [N] what reached the device
  SafetyCounters safety{};
  PassivityState passivity{};
  double now_s = 0.0;            // [s] servo clock at the tick
  std::uint64_t ticks = 0;       // ticks run so far
  std::uint64_t telemetry_drops = 0;
  std::uint64_t overruns = 0;    // ticks whose servo-clock interval since the previous tick exceeded 1.5 periods
};

class ServoCore {
 public:
  // telemetry: optional ring the core pushes a snapshot into every tick (drops
  // are counted, never waited on); snapshot: optional seqlock for readers.
  ServoCore(Device& device, StepBinding step, const SafetyParams& safety, const PassivityParams& passivity,
            common::SpscRing<ServoSnapshot>* telemetry = nullptr, common::Seqlock<ServoSnapshot>* snapshot = nullptr);

  // The loop body. now_s: the servo clock (monotonic or virtual) [s].
  void tick(double now_s) noexcept;

  Device& device() noexcept { return device_; }
  const Safety& safety() const noexcept { return safety_; }
  Safety& safety() noexcept { return safety_; }
  const PassivityController& passivity() const noexcept { return passivity_; }
  const ServoSnapshot& last() const noexcept { return last_; }  // servo thread (or after it stopped)
  double period_s() const noexcept { return period_s_; }

 private:
  Device& device_;
  StepBinding step_;
  Safety safety_;
  PassivityController passivity_;
  common::SpscRing<ServoSnapshot>* telemetry_;
  common::Seqlock<ServoSnapshot>* snapshot_;
  ServoSnapshot last_{};
  double period_s_;
};

// Runs `ticks` ticks of the core under a virtual clock starting at start_s.
// before_tick(k, now_s), if given, runs first in each tick (a simulated
// participant moving the hand, a test injecting faults).
template <typename BeforeTick>
void run_virtual(ServoCore& core, std::uint64_t ticks, BeforeTick&& before_tick, double start_s = 0.0) {
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const double now_s = start_s + static_cast<double>(k) * core.period_s();
    before_tick(k, now_s);
    core.tick(now_s);
  }
}
inline void run_virtual(ServoCore& core, std::uint64_t ticks, double start_s = 0.0) {
  run_virtual(core, ticks, [](std::uint64_t, double) {}, start_s);
}

struct ServoLoopParams {
  double period_s = 1e-3;       // [s]
  bool try_fifo = true;         // ask for SCHED_FIFO; fall back to best effort
  int fifo_priority = 80;
  long timer_slack_ns = 1;      // PR_SET_TIMERSLACK for the servo thread (0: leave the default)
  int cpu = -1;                 // pin the servo thread to this CPU (-1: let the scheduler choose)
};

class ServoLoop {
 public:
  ServoLoop(ServoCore& core, const ServoLoopParams& params = {});
  ~ServoLoop();
  ServoLoop(const ServoLoop&) = delete;
  ServoLoop& operator=(const ServoLoop&) = delete;

  // Starts the thread. Says once on `log` when SCHED_FIFO is not permitted,
  // or when the thread could not be pinned to params.cpu.
  common::Status start(common::Log& log);
  // Stops and joins; idempotent.
  void stop();

  bool running() const noexcept { return running_.load(std::memory_order_acquire); }
  bool realtime() const noexcept { return realtime_; }
  bool pinned() const noexcept { return pinned_; }  // pinned to params.cpu
  std::uint64_t ticks() const noexcept { return ticks_.load(std::memory_order_acquire); }
  // Valid once stop() has returned.
  const PeriodStats& stats() const noexcept { return stats_; }
  double elapsed_s() const noexcept { return elapsed_s_; }  // from the first deadline to the stop

 private:
  void run() noexcept;

  ServoCore& core_;
  ServoLoopParams params_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_requested_{false};
  std::atomic<std::uint64_t> ticks_{0};
  bool realtime_ = false;
  bool pinned_ = false;
  PeriodStats stats_;
  double elapsed_s_ = 0.0;
};

}  // namespace heritage::engine::haptics
