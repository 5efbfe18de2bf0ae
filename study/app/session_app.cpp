#include "study/app/session_app.hpp"

#include <epoxy/gl.h>  // before GLFW, which would include GL/gl.h
#include <GLFW/glfw3.h>

#include <chrono>
#include <memory>
#include <optional>
#include <thread>

#include "study/app/console_view.hpp"
#include "study/app/device_link.hpp"
#include "study/app/frame_timing.hpp"
#include "study/app/participant_view.hpp"
#include "study/app/progress.hpp"
#include "study/app/screenshots.hpp"
#include "study/app/session_controller.hpp"

namespace heritage::study::app {

namespace {

using common::Result;
using common::Status;

// The frame loop: the console's requests and the device's changes carried
// out through the controller, then one participant frame (and a console
// frame every third), paced at 60 Hz unless a headset session paces them.
class SessionApp {
 public:
  SessionApp(const SessionAppOptions& options, common::Log& log, std::ostream& progress)
      : options_(options), log_(log), progress_(progress), screenshots_(options.screenshot_dir, log) {}

  Result<SessionAppReport> run();

 private:
  Status open();
  Status loop();
  void watch_device();
  // The console's requests; false when the session ended.
  Result<bool> carry_out(const ConsoleRequests& requests);
  void message(const std::string& text) {
    if (console_) console_->set_message(text);
  }
  Status write_measurements() const;

  const SessionAppOptions& options_;
  common::Log& log_;
  Progress progress_;
  SessionAppReport report_;
  Screenshots screenshots_;
  FrameTiming timing_;
  std::unique_ptr<SessionController> controller_;
  std::unique_ptr<DeviceLink> link_;
  // Destroyed in reverse: the console, then the participant window's context.
  std::unique_ptr<ParticipantView> participant_;
  std::unique_ptr<ConsoleView> console_;
  std::uint64_t frame_ = 0;
};

Status SessionApp::open() {
  auto controller = SessionController::open(options_.db_path, options_.participant_code, progress_);
  HERITAGE_TRY(controller);
  controller_ = std::move(controller).value();
  DeviceChoice choice;
  choice.haptics = controller_->haptics();
  choice.libhd = options_.libhd;
  choice.allow_simulated = controller_->protocol().haptics.allow_simulated_device;
  choice.protocol_id = controller_->protocol().id;
  choice.first_scene = controller_->tasks().empty() ? nullptr : &controller_->tasks().front().scene;
  auto link = DeviceLink::choose(choice, log_);
  HERITAGE_TRY(link);
  link_ = std::move(link).value();
  return {};
}

void SessionApp::watch_device() {
  const bool in_trial = controller_->phase() == Phase::trial;
  const DeviceLink::Change change = link_->watch(in_trial);
  if (change == DeviceLink::Change::none) return;
  if (change == DeviceLink::Change::back) {
    message("The haptic device answers again: Resume the trial, or abort / withdraw.");
    progress_.say("device answers again");
    return;
  }
  screenshots_.device_lost(frame_);
  const bool stalled = link_->stalled();
  const std::string& detail = link_->loss_detail();
  message("The haptic device stopped answering (" + detail + "): " + (stalled ? "no force is sent" : "force zeroed") +
          " and the trial paused. When it answers again, Resume; otherwise abort the session or withdraw the "
          "participant.");
  // A stalled scheduler cannot be sent a zero: the runtime holds no force without its callbacks.
  progress_.say("device lost (" + detail + "): " + (stalled ? "no force is sent" : "force zeroed") +
                (in_trial ? ", trial paused" : ""));
}

Result<bool> SessionApp::carry_out(const ConsoleRequests& r) {
  SessionController& c = *controller_;
  const bool trial = c.phase() == Phase::trial;
  if (r.pause && trial) {
    link_->pause(PauseReason::experimenter);
    progress_.say("paused");
  }
  if (r.resume && trial) {
    if (link_->lost()) {
      message("The haptic device is still lost: the trial stays paused. Abort the session or withdraw the "
              "participant if it does not come back.");
      progress_.say("resume refused: the device is still lost");
    } else {
      link_->resume();
      progress_.say("resumed");
    }
  }
  const std::string reason = console_ ? console_->reason() : std::string();
  if (r.withdraw || r.abort) {
    const std::string why = !reason.empty() ? reason : (r.withdraw ? "participant withdrew" : "aborted by the experimenter");
    HERITAGE_TRY(c.end_session(r.withdraw ? SessionController::End::withdraw : SessionController::End::abort, why));
    return false;
  }
  if (r.abort_task) {
    if (reason.empty()) {
      message("Abort task needs a reason: type it in the Reason field, then press Abort task again.");
      progress_.say("abort task refused: no reason");
    } else if (c.phase() == Phase::instructions || c.phase() == Phase::trial) {
      const std::string task_id = c.task().condition.task_id;
      if (console_) console_->clear_reason();
      HERITAGE_TRY(c.abort_task(reason));
      message("Task " + task_id + " aborted: " + reason);
      if (c.phase() == Phase::done) return false;
    }
  }
  bool start = r.start || participant_->take_start();
  if (c.phase() == Phase::instructions && start && link_->lost()) {
    start = false;
    message("The haptic device is lost: no trial starts until it answers again.");
    progress_.say("start refused: the device is lost");
  }
  if (c.phase() == Phase::instructions && start) HERITAGE_TRY(c.start_from_instructions(participant_->declined_practice()));
  return true;
}

Status SessionApp::loop() {
  constexpr std::int64_t kFrame_ns = 16'666'667;
  std::int64_t next_frame_ns = monotonic_ns();
  SessionController& c = *controller_;
  while (c.phase() != Phase::done) {
    glfwPollEvents();
    if (participant_->should_close() || (console_ && console_->should_close())) {
      report_.window_closed = true;
      break;
    }
    watch_device();
    const ConsoleRequests requests = console_ ? console_->take_requests() : ConsoleRequests{};
    auto goes_on = carry_out(requests);
    HERITAGE_TRY(goes_on);
    if (!*goes_on) break;
    if (c.phase() == Phase::trial) {
      const LiveStatus s = link_->status();
      if (s.trial_id == c.trial()->trial_id && s.task_done && !screenshots_.pending(c.trial()->task_id)) {
        HERITAGE_TRY(c.finish_trial(false));
      } else if (requests.end_trial) {
        HERITAGE_TRY(c.finish_trial(true));
      } else if (options_.measure_seconds > 0 &&
                 static_cast<double>(monotonic_ns() - c.trial_started_ns()) * 1e-9 >= options_.measure_seconds) {
        report_.window_closed = true;
        break;
      }
    }
    if (c.phase() == Phase::questionnaire) HERITAGE_TRY(participant_->answer());
    if (c.phase() == Phase::done) break;
    participant_->frame(frame_, timing_);
    if (console_ && (frame_ % 3 == 0 || screenshots_.console_due())) console_->frame(timing_, participant_->headset());
    ++frame_;
    next_frame_ns += kFrame_ns;
    const std::int64_t t = monotonic_ns();
    const bool headset_paces = participant_->headset() && participant_->headset()->running();
    if (next_frame_ns > t && !headset_paces) std::this_thread::sleep_for(std::chrono::nanoseconds(next_frame_ns - t));
    else next_frame_ns = t;
  }
  return {};
}

Status SessionApp::write_measurements() const {
  if (!options_.measure_path) return {};
  FrameTiming::Context context;
  if (participant_) {
    context.gl_renderer = participant_->context().renderer();
    context.software_rasterizer = participant_->context().is_software();
  }
  const Headset* headset = participant_ ? participant_->headset() : nullptr;
  const bool headset_used = headset && headset->used();
  context.render = options_.render;
  context.stereo_preview = controller_->stereo() && (!headset_used || headset->fell_back());
  context.openxr_session = headset_used;
  context.width_px = options_.width_px;
  context.height_px = options_.height_px;
  return timing_.write(*options_.measure_path, context, link_->loop());
}

Result<SessionAppReport> SessionApp::run() {
  HERITAGE_TRY(open());
  auto interrupted = controller_->resume();
  HERITAGE_TRY(interrupted);
  report_.interrupted_trials = *interrupted;
  Status status = [&]() -> Status {
    ParticipantViewOptions po;
    po.width_px = options_.width_px;
    po.height_px = options_.height_px;
    po.render = options_.render;
    auto participant = ParticipantView::open(po, *controller_, *link_, screenshots_, log_, progress_);
    HERITAGE_TRY(participant);
    participant_ = std::move(participant).value();
    if (options_.console) {
      auto console = ConsoleView::open(options_.width_px + 16, participant_->context(), *controller_, *link_,
                                       screenshots_);
      HERITAGE_TRY(console);
      console_ = std::move(console).value();
    }
    progress_.say("participant window open (" + participant_->context().renderer() + ")");
    participant_->open_headset();
    const ServoOptions servo{options_.db_path, controller_->protocol().telemetry_rate_Hz,
                             controller_->protocol().haptics.passivity_control};
    HERITAGE_TRY(link_->start(servo));
    progress_.say(std::string("haptic servo thread running on ") + std::string(link_->device_name()));
    const Headset* headset = participant_->headset();
    HERITAGE_TRY(controller_->record_environment({std::string(link_->device_name()), link_->openhaptics_version(),
                                                  headset ? headset->runtime_name() : "", participant_->context().renderer(),
                                                  participant_->context().version()}));
    controller_->attach(*link_, participant_.get());
    HERITAGE_TRY(controller_->advance());
    return loop();
  }();
  const std::optional<TrialRef> mid_trial = controller_->trial();
  if (mid_trial && link_->running()) (void)link_->stop_world();
  const Status stopped = link_->shutdown();
  if (participant_) participant_->release();
  console_.reset();
  const Status measured = write_measurements();
  HERITAGE_TRY(status);
  HERITAGE_TRY(stopped);
  HERITAGE_TRY(measured);
  report_.final_state = std::string(to_string(controller_->session().state()));
  report_.trials_committed = controller_->trials_done();
  if (report_.window_closed && mid_trial)
    return common::failure(options_.db_path.string(), "",
                           "the session window closed during trial " + std::to_string(mid_trial->trial_id) + " (" +
                               mid_trial->task_id + "); it stays `running` and is marked interrupted when the session "
                               "resumes: run `heritage session run` for '" + controller_->session().code() + "' again");
  return report_;
}

}  // namespace

Result<SessionAppReport> run_session_app(const SessionAppOptions& options, common::Log& log, std::ostream& progress) {
  if (options.width_px < 160 || options.width_px > 8192 || options.height_px < 120 || options.height_px > 8192)
    return common::bad_input("--size", "", "the participant window must be 160x120 to 8192x8192 pixels");
  if (!(options.measure_seconds >= 0) || options.measure_seconds > 3600)
    return common::bad_input("--measure-seconds", "", "must be in [0, 3600] seconds");
  SessionApp app(options, log, progress);
  return app.run();
}

}  // namespace heritage::study::app
