// Device choice and loss for a live session, and the threads behind the
// device: the haptic servo thread (ServoLoop, or the OpenHaptics
// scheduler) running LiveEngine, and the Logger thread writing its rings to
// SQLite. The study side reaches the servo thread only through here: the
// engine commands (start and stop a trial, pause, resume, app events), the
// hand position the mouse gives (HandInput), and what the servo side
// publishes (LiveStatus, ServoSnapshot).
//
// Device choice: the visual-only arm moves the tool with the mouse
// (MouseDevice). The multimodal arm needs an OpenHaptics Touch, or, where
// the protocol allows it, the simulated Touch driven by the mouse.
// Device loss: LiveEngine marks a lost Touch itself (zero force, trial
// paused, event logged); a vendor scheduler that stops calling back is seen
// only from the study thread (watch()), which then pauses the trial.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include <glm/vec3.hpp>

#include "common/log.hpp"
#include "common/result.hpp"
#include "common/seqlock.hpp"
#include "engine/haptics/openhaptics_device.hpp"
#include "engine/haptics/servo_loop.hpp"
#include "engine/scene/scene.hpp"
#include "study/app/hand_devices.hpp"
#include "study/app/live_engine.hpp"
#include "study/logger/logger.hpp"

namespace heritage::study::app {

struct DeviceChoice {
  bool haptics = false;                  // the multimodal arm
  std::string libhd = "libHD.so";        // the OpenHaptics runtime
  bool allow_simulated = false;          // the protocol allows the simulated Touch
  std::string protocol_id;               // for the error when it does not
  const engine::Scene* first_scene = nullptr;  // where the simulated Touch's hand starts
};

struct ServoOptions {
  std::filesystem::path db_path;  // the Logger's database
  double telemetry_rate_Hz = 100;
  bool passivity_control = false;  // the protocol's, for the multimodal arm
};

class DeviceLink {
 public:
  // The device of the condition (nothing runs yet).
  static common::Result<std::unique_ptr<DeviceLink>> choose(const DeviceChoice& choice, common::Log& log);
  ~DeviceLink();
  DeviceLink(const DeviceLink&) = delete;
  DeviceLink& operator=(const DeviceLink&) = delete;

  // Starts the Logger and the servo thread.
  common::Status start(const ServoOptions& options);
  std::string_view device_name() const;
  // The OpenHaptics runtime's version; '' when the session runs on a hand device.
  std::string openhaptics_version() const;
  bool simulated() const { return simulated_; }

  // Every frame, the study thread: the device's loss and return.
  enum class Change { none, lost, back };
  Change watch(bool in_trial);
  bool lost() const { return lost_; }
  bool stalled() const { return stalled_; }        // the OpenHaptics scheduler stopped calling back
  const std::string& loss_detail() const { return loss_detail_; }  // the HD error, or "no servo callbacks ..."

  // Commands to the servo thread. False when its queue is full (nothing sent).
  bool send(const EngineCommand& command) { return live_->send(command); }
  void pause(PauseReason reason);
  void resume();
  void log_event(engine::EventKind kind, std::int32_t index, double value = 0.0);
  // Stops the trial's world and waits (2 s at most) for the servo thread to let go of it.
  common::Status stop_world();
  // stop_world, also when a stalled vendor scheduler never acknowledges.
  common::Status release_world();

  LiveStatus status() const { return live_->status(); }
  engine::haptics::ServoSnapshot servo() const { return servo_snapshot_.load(); }
  void publish_hand(const HandInput& hand) { hand_.store(hand); }
  const LoggerChannels& channels() const { return *channels_; }
  common::Status flush() { return logger_->flush(); }
  const engine::haptics::ServoLoop* loop() const { return loop_.get(); }
  bool running() const { return servo_running_; }

  // Stops the servo thread, then the Logger (its status).
  common::Status shutdown();

 private:
  explicit DeviceLink(common::Log& log) : log_(log) {}

  common::Log& log_;
  bool haptics_ = false, simulated_ = false;
  common::Seqlock<HandInput> hand_;
  common::Seqlock<engine::haptics::ServoSnapshot> servo_snapshot_;
  std::unique_ptr<engine::haptics::OpenHapticsDevice> openhaptics_;
  std::unique_ptr<engine::haptics::Device> hand_device_;
  std::unique_ptr<LoggerChannels> channels_;
  std::unique_ptr<Logger> logger_;
  std::unique_ptr<LiveEngine> live_;
  std::unique_ptr<engine::haptics::ServoCore> core_;
  std::unique_ptr<engine::haptics::ServoLoop> loop_;
  bool servo_running_ = false;
  bool lost_ = false;     // the servo side reports the device lost, or its scheduler stalled
  bool stalled_ = false;  // the OpenHaptics scheduler stopped calling the servo callback
  std::uint64_t callbacks_seen_ = 0;
  std::int64_t callbacks_changed_ns_ = 0;
  std::string loss_detail_;
};

}  // namespace heritage::study::app
