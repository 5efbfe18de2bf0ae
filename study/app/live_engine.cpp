#include "study/app/live_engine.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>

#include "engine/haptics/servo_loop.hpp"
#include "engine/step.hpp"

namespace heritage::study::app {

namespace {

std::int64_t monotonic_ns() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

constexpr std::size_t kCommandCapacity = 256;

}  // namespace

LiveEngine::LiveEngine(LoggerChannels& channels, double servo_period_s, double telemetry_rate_Hz)
    : channels_(channels),
      commands_(kCommandCapacity),
      period_s_(servo_period_s),
      telemetry_every_(static_cast<std::uint64_t>(std::max(1.0, std::round(1.0 / (telemetry_rate_Hz * servo_period_s))))) {}

bool LiveEngine::send(const EngineCommand& command) {
  if (!commands_.push(command)) return false;
  ++sent_;
  return true;
}

void LiveEngine::offer(const engine::Event& e) noexcept {
  if (live_.trial_id != 0) channels_.offer_event(TrialEvent{live_.trial_id, e});
}

void LiveEngine::apply(const EngineCommand& c, const engine::DeviceSample& sample) noexcept {
  const double t = world_ ? world_->state.time_s : 0.0;
  const std::uint64_t tick = world_ ? world_->state.tick : 0;
  switch (c.kind) {
    case EngineCommand::Kind::start_trial:
      world_ = c.world;
      live_.trial_id = c.trial_id;
      live_.paused = live_.device_lost;  // a trial started on a lost device waits
      if (live_.device_lost)
        offer(engine::Event{engine::EventKind::device_lost, 0, 0.0, sample.position_m, 0.0,
                            static_cast<std::int32_t>(PauseReason::device_lost), false});
      live_.task_done = false;
      live_.task_completed = false;
      live_.retries = 0;
      live_.trial_time_s = 0;
      trial_ticks_ = 0;
      pushing_ = popped_ = false;
      break;
    case EngineCommand::Kind::stop_trial:
      world_ = nullptr;
      live_.trial_id = 0;
      live_.paused = false;
      break;
    case EngineCommand::Kind::pause:
      if (!live_.paused) {
        live_.paused = true;
        engine::Event e = c.event;
        e.kind = c.event.index == static_cast<std::int32_t>(PauseReason::device_lost) ? engine::EventKind::device_lost
                                                                                      : engine::EventKind::paused;
        e.time_s = t;
        e.tick = tick;
        e.position_m = sample.position_m;
        offer(e);
      }
      break;
    case EngineCommand::Kind::resume:
      if (live_.paused && !live_.device_lost) {
        live_.paused = false;
        offer(engine::Event{engine::EventKind::resumed, tick, t, sample.position_m, 0.0, -1, false});
      }
      break;
    case EngineCommand::Kind::log_event: {
      engine::Event e = c.event;
      e.time_s = t;
      e.tick = tick;
      offer(e);
      break;
    }
  }
  ++live_.commands_done;
}

void LiveEngine::time_tick() noexcept {
  const std::int64_t now = monotonic_ns();
  ++live_.ticks;
  if (core_) live_.overruns = core_->last().overruns;  // the core's count, through the previous tick
  if (last_ns_ != 0) {
    const double interval_s = static_cast<double>(now - last_ns_) * 1e-9;
    const double jitter_us = std::fabs(interval_s - period_s_) * 1e6;
    const int bin = std::min(kJitterBins - 1, static_cast<int>(jitter_us));
    ++jitter_bins_[bin];
    ++window_count_;
  } else {
    window_start_ns_ = now;
  }
  last_ns_ = now;
  if (window_count_ >= kWindowTicks) {
    live_.rate_Hz = static_cast<double>(window_count_) / (static_cast<double>(now - window_start_ns_) * 1e-9);
    auto quantile = [&](double q) {
      const double want = q * static_cast<double>(window_count_);
      double seen = 0;
      for (int i = 0; i < kJitterBins; ++i) {
        seen += jitter_bins_[i];
        if (seen >= want) return i + 1.0;
      }
      return static_cast<double>(kJitterBins);
    };
    live_.jitter_p50_us = quantile(0.5);
    live_.jitter_p99_us = quantile(0.99);
    std::fill(std::begin(jitter_bins_), std::end(jitter_bins_), 0u);
    window_count_ = 0;
    window_start_ns_ = now;
  }
}

void LiveEngine::watch_device(const engine::DeviceSample& sample) noexcept {
  const bool lost = loss_.lost && loss_.lost(loss_.context);
  if (lost == live_.device_lost) return;
  live_.device_lost = lost;
  if (lost) ++live_.device_losses;
  if (!world_) return;
  const bool pause = lost && !live_.paused && !live_.task_done;
  if (pause) live_.paused = true;
  offer(engine::Event{engine::EventKind::device_lost, world_->state.tick, world_->state.time_s, sample.position_m,
                      0.0, static_cast<std::int32_t>(PauseReason::device_lost), !lost});
}

void LiveEngine::apply_pending_after_stop() noexcept {
  const engine::DeviceSample sample = core_ ? core_->last().sample : engine::DeviceSample{};
  EngineCommand c;
  while (commands_.pop(c)) apply(c, sample);
  status_.store(live_);
}

engine::ForceCommand LiveEngine::operator()(const engine::DeviceSample& sample, double dt_s) noexcept {
  time_tick();
  EngineCommand c;
  for (std::size_t i = 0; i < kCommandCapacity && commands_.pop(c); ++i) apply(c, sample);
  watch_device(sample);

  engine::ForceCommand force{};
  if (world_ && !live_.paused && !live_.task_done && !live_.device_lost) {
    engine::State& state = world_->state;
    const engine::Model& model = *world_->model;
    force = engine::step(model, state, sample, dt_s);
    ++trial_ticks_;
    for (const engine::Event& e : state.events) {
      if (e.kind == engine::EventKind::task_done) {
        live_.task_done = true;
        live_.task_completed = e.flag;
      }
      if (e.kind == engine::EventKind::puncture) popped_ = true;
      offer(e);
    }
    state.events.clear();
    if (state.puncture) {
      const bool in_fabric = state.puncture->phase != engine::physics::PuncturePhase::approach;
      if (in_fabric && !pushing_) popped_ = false;
      if (!in_fabric && pushing_ && !popped_) ++live_.retries;
      pushing_ = in_fabric;
    }
    if (trial_ticks_ % telemetry_every_ == 1 || telemetry_every_ == 1) {
      TelemetrySample s;
      s.t_s = state.time_s;
      s.position_m = sample.position_m;
      s.velocity_m_per_s = sample.velocity_m_per_s;
      s.force_commanded_N = force.force_N;
      s.force_sent_N = core_ ? core_->last().sent_force_N : force.force_N;
      s.buttons = sample.buttons;
      channels_.offer_sample(TrialSample{live_.trial_id, s});
    }
    LiveFrame& f = world_->frames.back();
    engine::write_snapshot(model, state, f.snapshot);
    f.published_ns = monotonic_ns();
    f.sequence = trial_ticks_;
    world_->frames.publish();
    live_.trial_time_s = state.time_s;
    live_.step_warnings = state.warnings.total();
    live_.engine_events_dropped = state.events.dropped();
  }
  status_.store(live_);
  return force;
}

}  // namespace heritage::study::app
