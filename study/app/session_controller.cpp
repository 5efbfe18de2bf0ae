#include "study/app/session_controller.hpp"

#include <cctype>

#include "common/clock.hpp"
#include "study/app/frame_timing.hpp"
#include "study/enrollment/enrollment.hpp"
#include "study/protocol/scene_overrides.hpp"
#include "study/session/trial_metrics.hpp"
#include "study/store/study_store.hpp"

namespace heritage::study::app {

using common::Result;
using common::Status;

std::string task_label(const std::string& task_id) {
  std::string s = task_id;
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

Result<std::unique_ptr<SessionController>> SessionController::open(const std::filesystem::path& db_path,
                                                                  const std::string& participant_code,
                                                                  const Progress& progress) {
  std::unique_ptr<SessionController> c(new SessionController(progress));
  auto db = store::open_study(db_path);
  HERITAGE_TRY(db);
  c->db_.emplace(std::move(db).value());
  auto protocol = study_protocol(*c->db_);
  HERITAGE_TRY(protocol);
  c->protocol_.emplace(std::move(protocol).value());
  auto session = Session::open(*c->db_, *c->protocol_, participant_code, "session");
  HERITAGE_TRY(session);
  c->session_.emplace(std::move(session).value());
  if (is_terminal(c->session_->state()))
    return common::bad_input("--participant", "",
                             "the session of '" + participant_code + "' is already " +
                                 std::string(to_string(c->session_->state())) + "; nothing to run");
  for (const TaskCondition& t : c->session_->condition().tasks) {
    TaskPlan a;
    a.condition = t;
    a.spec = c->protocol_->find_task(t.task_id);
    if (!a.spec) return common::bad_input(c->protocol_->source_path.string(), "/tasks", "no task '" + t.task_id + "'");
    auto scene = scene_for_task(*c->protocol_, *a.spec, t.shader_override);
    HERITAGE_TRY(scene);
    a.scene = std::move(scene).value();
    auto model = engine::Model::build(a.scene);
    HERITAGE_TRY(model);
    a.model = std::make_unique<engine::Model>(std::move(model).value());
    c->trials_total_ += t.total_trials();
    c->tasks_.push_back(std::move(a));
  }
  return c;
}

std::string SessionController::now() const { return common::system_utc_now(); }

common::Status SessionController::record_environment(const SessionDevices& devices) {
  return session_->record_environment(devices, now());
}

Result<int> SessionController::resume() {
  auto resumed = session_->resume(now());
  HERITAGE_TRY(resumed);
  if (resumed->interrupted_trials > 0)
    progress_.say("resumed: " + std::to_string(resumed->interrupted_trials) +
                  " interrupted trial(s) marked interrupted");
  return resumed->interrupted_trials;
}

void SessionController::attach(DeviceLink& link, SessionHooks* hooks) {
  link_ = &link;
  hooks_ = hooks ? hooks : &no_hooks_;
}

Status SessionController::advance() {
  Status s = [&]() -> Status {
    auto next = session_->next();
    HERITAGE_TRY(next);
    next_ = *next;
    if (next_.kind == NextStep::Kind::trial) {
      task_position_ = next_.task_position;
      HERITAGE_TRY(hooks_->task_ahead(static_cast<std::size_t>(task_position_)));
      phase_ = Phase::instructions;
      progress_.say("instructions " + task().condition.task_id + " " + std::to_string(next_.trial_index) +
                    (next_.practice ? " (practice offered)" : ""));
      return {};
    }
    if (next_.kind == NextStep::Kind::questionnaires && !next_.pending.empty()) {
      const auto& [task_id, instrument] = next_.pending.front();
      questionnaire_task_ = task_id;
      progress_.say(std::string("questionnaire ") +
                    (instrument == Questionnaire::nasa_tlx ? "nasa_tlx " : "realism_likert7 ") + task_id);
      phase_ = Phase::questionnaire;
      return {};
    }
    if (!is_terminal(session_->state())) HERITAGE_TRY(session_->complete(now()));
    phase_ = Phase::done;
    progress_.say("complete");
    return {};
  }();
  hooks_->step_changed();
  return s;
}

Status SessionController::begin_trial() {
  auto ref = session_->begin_trial(now());
  HERITAGE_TRY(ref);
  trial_ = *ref;
  world_ = std::make_unique<TrialWorld>(*task().model);
  hooks_->trial_starting(static_cast<std::size_t>(task_position_));
  camera_checks_ = 0;
  overruns_at_start_ = link_->status().overruns;
  EngineCommand start;
  start.kind = EngineCommand::Kind::start_trial;
  start.world = world_.get();
  start.trial_id = trial_->trial_id;
  if (!link_->send(start)) return common::failure("", "", "the engine command queue is full");
  auto flag = [&](SessionFlag f) { link_->log_event(engine::EventKind::session_flag, static_cast<std::int32_t>(f)); };
  for (SessionFlag f : hooks_->display_flags()) flag(f);
  if (link_->simulated()) flag(SessionFlag::simulated_device);
  if (trial_->practice) flag(SessionFlag::practice);
  trial_started_ns_ = monotonic_ns();
  phase_ = Phase::trial;
  hooks_->step_changed();
  progress_.say("trial " + trial_->task_id + " " + std::to_string(trial_->trial_index) + " started (trial " +
                std::to_string(trial_->trial_id) + ", attempt " + std::to_string(trial_->attempt) + ")");
  return {};
}

Status SessionController::start_from_instructions(bool decline_practice) {
  if (phase_ != Phase::instructions) return {};
  if (next_.kind == NextStep::Kind::trial && next_.practice && decline_practice) {
    const std::string task_id = tasks_.at(static_cast<std::size_t>(next_.task_position)).condition.task_id;
    HERITAGE_TRY(session_->skip_practice(task_id, now()));
    progress_.say("practice declined " + task_id);
    --trials_total_;  // the progress bar's total counted the practice
    HERITAGE_TRY(advance());
    if (phase_ != Phase::instructions) return {};
  }
  return begin_trial();
}

void SessionController::camera_check() {
  if (phase_ != Phase::trial) return;
  ++camera_checks_;
  link_->log_event(engine::EventKind::camera_check, -1, 0.0);
}

void SessionController::end_trial_state() {
  trial_.reset();
  world_.reset();
}

Status SessionController::finish_trial(bool ended_by_experimenter) {
  HERITAGE_TRY(link_->stop_world());
  const LiveStatus status = link_->status();
  // The servo thread has let go of the world (acknowledged): its state is ours now.
  std::vector<Metric> metrics = trial_metrics(*task().model, world_->state, {camera_checks_, status.retries});
  if (ended_by_experimenter) metrics.push_back(ended_by_experimenter_metric());
  // The servo ticks of this trial that overran (an analysis plan's exclusion rule reads it).
  metrics.push_back(servo_overruns_metric(status.overruns - overruns_at_start_));
  HERITAGE_TRY(session_->end_trial(*trial_, metrics, now(), [this] { return link_->flush(); }));
  ++trials_done_;
  std::string summary;
  for (const auto& m : metrics) {
    if (m.name == "tct_s" || m.name == "error_rate_percent" || m.name == "stitched" || m.name == "coverage_percent")
      summary += " " + m.name + "=" + std::to_string(m.value);
  }
  progress_.say("trial " + trial_->task_id + " " + std::to_string(trial_->trial_index) + " committed" + summary);
  end_trial_state();
  return advance();
}

Status SessionController::abort_task(const std::string& reason) {
  if (phase_ != Phase::instructions && phase_ != Phase::trial) return {};
  const TaskPlan& t = task();
  const std::string task_id = t.condition.task_id;
  const int index = phase_ == Phase::trial && trial_ ? trial_->trial_index : next_.trial_index;
  if (phase_ == Phase::trial) HERITAGE_TRY(link_->release_world());
  HERITAGE_TRY(session_->abort_task(task_id, reason, now()));
  trials_total_ -= t.condition.total_trials() - index;  // the progress bar no longer counts the trials not run
  progress_.say("task aborted " + task_id + ": " + reason);
  end_trial_state();
  return advance();
}

Status SessionController::end_session(End end, const std::string& reason) {
  if (phase_ == Phase::trial) HERITAGE_TRY(link_->release_world());
  if (end == End::withdraw) HERITAGE_TRY(session_->withdraw(reason, now()));
  else HERITAGE_TRY(session_->abort(reason, now()));
  progress_.say(std::string(end == End::withdraw ? "withdrawn: " : "aborted: ") + reason);
  end_trial_state();
  phase_ = Phase::done;
  hooks_->step_changed();
  return {};
}

Status SessionController::record_tlx(const TlxResponse& response,
                                     const std::optional<TlxPresentationRecord>& presentation) {
  // The pairs' order and sides go with the response, in its transaction.
  HERITAGE_TRY(session_->record_tlx(questionnaire_task_, response, now(), presentation));
  progress_.say("recorded nasa_tlx " + questionnaire_task_);
  return advance();
}

Status SessionController::record_realism(int rating) {
  HERITAGE_TRY(session_->record_realism(questionnaire_task_, rating, now()));
  progress_.say("recorded realism_likert7 " + questionnaire_task_ + " = " + std::to_string(rating));
  return advance();
}

}  // namespace heritage::study::app
