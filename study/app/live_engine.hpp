// The live session's engine side: the function the haptic servo thread runs
// every tick (bound into engine::haptics::ServoCore), and what it shares with
// the other threads. It owns the trial's engine::State while a trial runs,
// calls engine::step, pushes the trial's events and telemetry into the
// logger's SPSC rings, and publishes the engine::Snapshot (triple buffer) and
// a small status (seqlock). The study thread commands it through an SPSC
// queue (start/stop a trial, pause, resume, log an app event) and reads the
// acknowledgement count before it touches a TrialWorld again. On the servo
// thread nothing here allocates, locks, logs or throws.
//
// Device loss: every tick it asks the DeviceLossSignal whether the haptic
// device is lost. In the tick it learns so, the force it returns is zero, a
// running trial is paused (its engine time stops) and a device_lost event is
// logged (flag false; flag true when the device answers again, the trial
// staying paused); LiveStatus::device_lost tells the other threads. A
// resume is refused while the device is lost.
#pragma once

#include <cstdint>
#include <memory>

#include "common/seqlock.hpp"
#include "common/spsc_ring.hpp"
#include "engine/event.hpp"
#include "engine/model.hpp"
#include "engine/snapshot.hpp"
#include "engine/state.hpp"
#include "study/app/triple_buffer.hpp"
#include "study/logger/logger.hpp"

namespace heritage::engine::haptics {
class ServoCore;
}

namespace heritage::study::app {

// What the render thread draws: the snapshot and when the servo thread published it.
struct LiveFrame {
  engine::Snapshot snapshot;
  std::int64_t published_ns = 0;  // CLOCK_MONOTONIC [ns]
  std::uint64_t sequence = 0;     // servo ticks of the trial at publication
};

// One trial's engine side, built by the study thread before start_trial and
// left alone by it until the stop is acknowledged.
struct TrialWorld {
  explicit TrialWorld(const engine::Model& m)
      : model(&m), state(engine::make_state(m)), frames(LiveFrame{engine::make_snapshot(m), 0, 0}) {}
  const engine::Model* model;
  engine::State state;
  TripleBuffer<LiveFrame> frames;
};

// Whether the haptic device is lost, read on the servo thread every tick
// (e.g. OpenHapticsDevice::lost()); must not allocate, lock or block.
struct DeviceLossSignal {
  const void* context = nullptr;
  bool (*lost)(const void* context) noexcept = nullptr;
};
template <typename D>
DeviceLossSignal loss_signal_of(const D& device) {
  return DeviceLossSignal{&device, [](const void* d) noexcept { return static_cast<const D*>(d)->lost(); }};
}

// Values of Event::index for the app's own event kinds.
enum class PauseReason : std::int32_t { experimenter = 0, device_lost = 1 };
enum class SessionFlag : std::int32_t {
  stereo_preview = 0,    // vr_stereo condition shown as the desktop side-by-side preview (no OpenXR session)
  simulated_device = 1,  // multimodal arm on the simulated Touch (the protocol allows it)
  practice = 2,          // the trial is the task's practice trial
  openxr_session = 3,    // vr_stereo condition shown in an OpenXR headset session
};

struct EngineCommand {
  enum class Kind : std::uint8_t { start_trial, stop_trial, pause, resume, log_event };
  Kind kind = Kind::log_event;
  TrialWorld* world = nullptr;  // start_trial
  std::int64_t trial_id = 0;    // start_trial
  engine::Event event{};        // log_event (time_s/tick are filled in by the servo thread); pause: index = reason
};

// What the study thread and the console read every frame (trivially copyable).
struct LiveStatus {
  std::int64_t trial_id = 0;         // 0: no trial running
  bool paused = false;
  bool device_lost = false;          // the haptic device is lost now (force zeroed; trial paused)
  std::uint64_t device_losses = 0;   // times it was lost, since the start
  bool task_done = false;            // the engine reported task_done for the trial
  bool task_completed = false;       // ... by completion, not by its time limit
  double trial_time_s = 0;           // [s] engine time of the trial
  std::uint64_t commands_done = 0;   // commands applied so far (the acknowledgement)
  int retries = 0;                   // pushes into the fabric that came back without a puncture
  std::uint64_t step_warnings = 0;   // engine::StepWarnings::total()
  std::uint64_t engine_events_dropped = 0;
  // Servo timing over the last window of ticks (interval between ticks).
  double rate_Hz = 0;
  double jitter_p50_us = 0;          // |interval - period| quantiles [us]
  double jitter_p99_us = 0;
  std::uint64_t overruns = 0;        // the servo core's overruns (ServoSnapshot::overruns: intervals longer than 1.5 periods), since the start
  std::uint64_t ticks = 0;           // since the start
};

class LiveEngine {
 public:
  LiveEngine(LoggerChannels& channels, double servo_period_s, double telemetry_rate_Hz);

  // The servo thread's per-tick function (bind with engine::haptics::bind_step).
  engine::ForceCommand operator()(const engine::DeviceSample& sample, double dt_s) noexcept;

  // The core whose last sent force goes into telemetry (set before the loop starts).
  void set_core(const engine::haptics::ServoCore* core) { core_ = core; }
  // The device's loss signal (set before the loop starts; none: never lost).
  void set_loss_signal(const DeviceLossSignal& signal) { loss_ = signal; }

  // Study thread. False when the queue is full (nothing sent).
  bool send(const EngineCommand& command);
  std::uint64_t commands_sent() const { return sent_; }
  // Whether every command sent so far has been applied.
  bool acknowledged() const { return status().commands_done >= sent_; }

  LiveStatus status() const { return status_.load(); }

  // Applies the commands still queued on the calling thread. Only once the
  // servo thread has stopped for good (its scheduler stopped and joined): a
  // stalled device's queued pause and stop are then logged and acknowledged.
  void apply_pending_after_stop() noexcept;

 private:
  void apply(const EngineCommand& c, const engine::DeviceSample& sample) noexcept;
  void time_tick() noexcept;
  void offer(const engine::Event& e) noexcept;
  void watch_device(const engine::DeviceSample& sample) noexcept;

  LoggerChannels& channels_;
  common::SpscRing<EngineCommand> commands_;
  common::Seqlock<LiveStatus> status_;
  std::uint64_t sent_ = 0;  // study thread
  const engine::haptics::ServoCore* core_ = nullptr;
  DeviceLossSignal loss_{};
  double period_s_;
  std::uint64_t telemetry_every_;
  // Servo thread only:
  TrialWorld* world_ = nullptr;
  LiveStatus live_{};
  std::uint64_t trial_ticks_ = 0;
  bool pushing_ = false;     // the needle is in the fabric's deformation phase
  bool popped_ = false;      // ... and went through during this push
  std::int64_t last_ns_ = 0;
  std::uint64_t window_count_ = 0;
  std::int64_t window_start_ns_ = 0;
  static constexpr int kJitterBins = 1000;  // 1 us bins
  static constexpr std::uint64_t kWindowTicks = 500;
  std::uint32_t jitter_bins_[kJitterBins] = {};
};

}  // namespace heritage::study::app
