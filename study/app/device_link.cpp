#include "study/app/device_link.hpp"

#include <chrono>
#include <thread>

#include "study/app/frame_timing.hpp"
#include "study/app/mouse_control.hpp"

namespace heritage::study::app {

namespace hx = engine::haptics;

common::Result<std::unique_ptr<DeviceLink>> DeviceLink::choose(const DeviceChoice& choice, common::Log& log) {
  std::unique_ptr<DeviceLink> link(new DeviceLink(log));
  link->haptics_ = choice.haptics;
  if (!choice.haptics) {
    link->hand_device_ = std::make_unique<MouseDevice>(link->hand_, 1e-3);
    return link;
  }
  auto device = hx::OpenHapticsDevice::open(hx::OpenHapticsOptions{choice.libhd, ""});
  if (device.ok()) {
    link->openhaptics_ = std::move(device).value();
    return link;
  }
  if (!choice.allow_simulated)
    return common::failure(choice.libhd, "",
                           "the multimodal arm needs a Touch and the OpenHaptics runtime (" + device.error().reason +
                               "); run `heritage devices` to see what is missing (protocol '" + choice.protocol_id +
                               "' does not allow the simulated device)");
  link->simulated_ = true;
  log.info("no OpenHaptics device (" + device.error().reason +
           "); the protocol allows the simulated Touch, driven by the mouse");
  glm::dvec3 home{0.0};
  if (const engine::Scene* s = choice.first_scene)
    home = s->hoop ? s->hoop->center_m + glm::dvec3(0.0, MouseControl::kHoverHeight_m, 0.0)
                   : (s->vase ? s->vase->base_center_m : glm::dvec3(0.0));
  link->hand_.store(HandInput{home, 0});
  link->hand_device_ = std::make_unique<MouseDrivenTouch>(link->hand_, home);
  return link;
}

DeviceLink::~DeviceLink() { (void)shutdown(); }

std::string_view DeviceLink::device_name() const {
  return openhaptics_ ? openhaptics_->name() : hand_device_->name();
}

std::string DeviceLink::openhaptics_version() const { return openhaptics_ ? openhaptics_->runtime_version() : ""; }

common::Status DeviceLink::start(const ServoOptions& options) {
  channels_ = std::make_unique<LoggerChannels>(1 << 14, 1 << 16);
  LoggerOptions lo;
  lo.telemetry_rate_Hz = options.telemetry_rate_Hz;
  auto logger = Logger::start(options.db_path, *channels_, lo);
  HERITAGE_TRY(logger);
  logger_ = std::move(logger).value();
  hx::Device& device = openhaptics_ ? static_cast<hx::Device&>(*openhaptics_) : *hand_device_;
  live_ = std::make_unique<LiveEngine>(*channels_, device.limits().servo_period_s, options.telemetry_rate_Hz);
  core_ = std::make_unique<hx::ServoCore>(
      device, hx::bind_step(*live_), hx::SafetyParams::for_device(device.limits()),
      hx::PassivityParams::for_device(device.limits(), haptics_ && options.passivity_control), nullptr,
      &servo_snapshot_);
  live_->set_core(core_.get());
  if (openhaptics_) live_->set_loss_signal(loss_signal_of(*openhaptics_));
  if (openhaptics_) {
    HERITAGE_TRY(openhaptics_->start(*core_));
  } else {
    hx::ServoLoopParams p;
    p.period_s = device.limits().servo_period_s;
    loop_ = std::make_unique<hx::ServoLoop>(*core_, p);
    common::Log quiet = common::Log::to_stderr();
    HERITAGE_TRY(loop_->start(haptics_ ? log_ : quiet));
  }
  servo_running_ = true;
  return {};
}

DeviceLink::Change DeviceLink::watch(bool in_trial) {
  if (!openhaptics_ || !servo_running_) return Change::none;
  // The servo side marks a lost device itself (LiveEngine: zero force, pause,
  // event); a scheduler that stops calling back is seen only from here.
  constexpr std::int64_t kStall_ns = 500'000'000;
  const std::int64_t now_ns = monotonic_ns();
  const std::uint64_t callbacks = openhaptics_->callbacks();
  if (callbacks != callbacks_seen_ || callbacks_changed_ns_ == 0) {
    callbacks_seen_ = callbacks;
    callbacks_changed_ns_ = now_ns;
  }
  const bool stalled = now_ns - callbacks_changed_ns_ > kStall_ns;
  // Applied (and logged) by the servo thread if the scheduler comes back.
  if (stalled && !stalled_ && in_trial) pause(PauseReason::device_lost);
  stalled_ = stalled;
  const bool lost = live_->status().device_lost || stalled;
  if (lost == lost_) return Change::none;
  lost_ = lost;
  if (!lost) return Change::back;
  loss_detail_ = stalled ? "no servo callbacks for 0.5 s" : std::string(hx::hd_error_name(openhaptics_->loss_error()));
  return Change::lost;
}

void DeviceLink::pause(PauseReason reason) {
  EngineCommand p;
  p.kind = EngineCommand::Kind::pause;
  p.event.index = static_cast<std::int32_t>(reason);
  (void)live_->send(p);
}

void DeviceLink::resume() {
  EngineCommand r;
  r.kind = EngineCommand::Kind::resume;
  (void)live_->send(r);
}

void DeviceLink::log_event(engine::EventKind kind, std::int32_t index, double value) {
  EngineCommand c;
  c.kind = EngineCommand::Kind::log_event;
  c.event.kind = kind;
  c.event.index = index;
  c.event.value = value;
  if (!live_->send(c)) log_.warning("the engine command queue is full; an app event was not logged");
}

common::Status DeviceLink::stop_world() {
  EngineCommand stop;
  stop.kind = EngineCommand::Kind::stop_trial;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (!live_->send(stop)) {
    if (std::chrono::steady_clock::now() > deadline) return common::failure("", "", "the engine command queue stays full");
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  while (!live_->acknowledged()) {
    if (std::chrono::steady_clock::now() > deadline)
      return common::failure("", "", "the haptic servo thread stopped answering (no acknowledgement in 2 s)");
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return {};
}

common::Status DeviceLink::release_world() {
  common::Status released = stop_world();
  // A stalled vendor scheduler never acknowledges: stop it, then its
  // queued pause (logged as device_lost) and stop run here, and the world is ours.
  if (!released.ok() && stalled_ && openhaptics_) {
    openhaptics_->stop();
    servo_running_ = false;
    live_->apply_pending_after_stop();
    released = {};
  }
  return released;
}

common::Status DeviceLink::shutdown() {
  if (servo_running_) {
    if (openhaptics_) openhaptics_->stop();
    if (loop_) loop_->stop();
    servo_running_ = false;
  }
  common::Status logged;
  if (logger_) logged = logger_->stop();
  return logged;
}

}  // namespace heritage::study::app
