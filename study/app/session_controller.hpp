// The study side of `heritage session run`, with no window and no GL: the
// participant's tasks in the allocated order and condition through
// study::Session, from one step to the next (advance), the trials (begin:
// the TrialWorld handed to the servo thread; finish: its metrics committed
// with the logger flushed), the questionnaires' answers, and the ends a
// session can take early (a task aborted, the session aborted, the
// participant withdrawn). The views read its phase and draw it; the
// console's buttons and the participant's answers call in here.
//
// The servo side is a DeviceLink; what the views must do at a step (build a
// task's GPU assets, put the hand in place before a trial, name the
// display's flags) they do through SessionHooks. Tests drive it headless
// with a mouse DeviceLink and no hooks.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/result.hpp"
#include "engine/model.hpp"
#include "study/app/device_link.hpp"
#include "study/app/live_engine.hpp"
#include "study/app/progress.hpp"
#include "study/protocol/protocol.hpp"
#include "study/questionnaire/tlx_presentation.hpp"
#include "study/session/session.hpp"
#include "study/store/database.hpp"

namespace heritage::study::app {

enum class Phase { instructions, trial, questionnaire, done };

// One task of the participant's condition, its model built before the
// session starts (a bad scene stops it before any window opens).
struct TaskPlan {
  TaskCondition condition;
  const Task* spec = nullptr;
  engine::Scene scene;
  std::unique_ptr<engine::Model> model;
};

class SessionHooks {
 public:
  virtual ~SessionHooks() = default;
  // The task at this position comes next (before its instructions show).
  virtual common::Status task_ahead(std::size_t /*position*/) { return {}; }
  // A trial of the task starts: before the servo thread gets its world.
  virtual void trial_starting(std::size_t /*position*/) {}
  // The display's session flags for a starting trial, logged first.
  virtual std::vector<SessionFlag> display_flags() const { return {}; }
  // The controller moved to another step (or ended).
  virtual void step_changed() {}
};

// "Glazing" for "glazing": a task's heading on the screens.
std::string task_label(const std::string& task_id);

class SessionController {
 public:
  // The enrolled participant's session and the models of its tasks; a
  // session already complete, withdrawn or aborted is bad input.
  static common::Result<std::unique_ptr<SessionController>> open(const std::filesystem::path& db_path,
                                                                 const std::string& participant_code,
                                                                 const Progress& progress);

  SessionController(const SessionController&) = delete;
  SessionController& operator=(const SessionController&) = delete;

  const Protocol& protocol() const { return *protocol_; }
  const Session& session() const { return *session_; }
  const Condition& condition() const { return session_->condition(); }
  const std::vector<TaskPlan>& tasks() const { return tasks_; }
  bool haptics() const { return condition().modality.haptics; }
  bool stereo() const { return condition().modality.display == "vr_stereo"; }

  // Records the devices and drivers this run uses (Session::record_environment).
  common::Status record_environment(const SessionDevices& devices);
  // Marks a trial left `running` interrupted; the number marked.
  common::Result<int> resume();
  // The servo side and the views' hooks (before advance(); the hooks may be null).
  void attach(DeviceLink& link, SessionHooks* hooks);

  // From the session's next step to a phase (the first step, after resume).
  common::Status advance();

  Phase phase() const { return phase_; }
  const NextStep& next() const { return next_; }
  int task_position() const { return task_position_; }
  const TaskPlan& task() const { return tasks_.at(static_cast<std::size_t>(task_position_)); }
  const std::optional<TrialRef>& trial() const { return trial_; }
  TrialWorld* world() const { return world_.get(); }
  std::int64_t trial_started_ns() const { return trial_started_ns_; }
  const std::string& questionnaire_task() const { return questionnaire_task_; }
  int trials_total() const { return trials_total_; }
  int trials_done() const { return trials_done_; }

  // The participant's start, or the console's: decline_practice records the
  // declined practice and starts the first counted trial; otherwise the
  // session's next trial runs (the practice, when one is offered).
  common::Status start_from_instructions(bool decline_practice);
  // The participant looked again (a camera rotation), during a trial.
  void camera_check();
  // The servo thread lets go of the world, the trial's metrics are committed.
  common::Status finish_trial(bool ended_by_experimenter);
  // The console's Abort task: the running trial (if any) ends `aborted`, the
  // task's other trials and questionnaires are not run, the session goes on.
  common::Status abort_task(const std::string& reason);
  // The console's Abort session and Withdraw participant: the session ends.
  enum class End { abort, withdraw };
  common::Status end_session(End end, const std::string& reason);
  common::Status record_tlx(const TlxResponse& response, const std::optional<TlxPresentationRecord>& presentation);
  common::Status record_realism(int rating);

 private:
  explicit SessionController(const Progress& progress) : progress_(progress) {}
  common::Status begin_trial();
  void end_trial_state();
  std::string now() const;

  Progress progress_;
  std::optional<store::Database> db_;
  std::optional<Protocol> protocol_;
  std::optional<Session> session_;
  std::vector<TaskPlan> tasks_;
  DeviceLink* link_ = nullptr;
  SessionHooks no_hooks_;
  SessionHooks* hooks_ = &no_hooks_;

  Phase phase_ = Phase::instructions;
  NextStep next_;
  int task_position_ = 0;
  std::string questionnaire_task_;
  std::optional<TrialRef> trial_;
  std::unique_ptr<TrialWorld> world_;
  int camera_checks_ = 0;
  std::uint64_t overruns_at_start_ = 0;  // LiveStatus::overruns when the trial began
  std::int64_t trial_started_ns_ = 0;
  int trials_total_ = 0, trials_done_ = 0;
};

}  // namespace heritage::study::app
