// The persisted session state machine and the one API through which the
// interactive app and simulated participants drive a participant:
//
//   created -> task 1 .. task k (the within order) -> questionnaires -> complete
//   withdrawn / aborted from any state
//
// Every change is one transaction: a trial's summary row and all its metrics
// commit together when it ends (after the logger has flushed its events), so
// a crash leaves either the whole trial or a `running` row. resume() marks a
// running trial `interrupted` and, per the protocol's policy, reruns it as a
// new attempt or skips it. Callers never write SQL.
//
// Practice: when the protocol gives a task a practice trial, it is that
// task's trial_index 0 (trial.practice = 1), and next() offers it first. The
// participant either runs it (begin_trial) or declines it (skip_practice,
// stored and audited, so it is not offered again after a resume). The
// counted trials are trial_index 1.. either way; exports and the analysis
// never count a practice trial.
//
// Aborting a task (abort_task, the console's "Abort task"): the experimenter
// gives up on the current task with a reason. Its running trial, if any,
// becomes `aborted`; its remaining trials are never run (their cells stay
// missing in exports and the analysis, never zero); the reason is stored
// (table task_abort) and audited (task_aborted) in one transaction with the
// session's move to the next task of the within order (or to the
// questionnaires). The questionnaires of an aborted task are not asked:
// next() never lists them and record_tlx / record_realism refuse them; the
// task_abort row is the record of that choice. A resume never runs an
// aborted task again. Each Session borrows a
// Database it does not own; timestamps are passed in (system or virtual clock).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.hpp"
#include "study/enrollment/enrollment.hpp"
#include "study/protocol/protocol.hpp"
#include "study/questionnaire/nasa_tlx.hpp"
#include "study/questionnaire/tlx_presentation.hpp"
#include "study/session/condition.hpp"
#include "study/store/database.hpp"

namespace heritage::study {

enum class SessionState { created, task, questionnaires, complete, withdrawn, aborted };
std::string_view to_string(SessionState state);
common::Result<SessionState> parse_session_state(std::string_view text);
inline bool is_terminal(SessionState s) {
  return s == SessionState::complete || s == SessionState::withdrawn || s == SessionState::aborted;
}

struct Metric {
  std::string name;  // e.g. tct_s, error_rate_percent, uniformity_percent
  double value = 0;  // finite
  std::string unit;  // e.g. s, percent, mm
};

struct TrialRef {
  std::int64_t trial_id = 0;
  int task_position = 0;  // index into Condition::tasks
  std::string task_id;
  int trial_index = 0;  // 0-based within the task, practice included
  int attempt = 1;      // > 1 when an interrupted attempt is rerun
  bool practice = false;
};

struct NextStep {
  enum class Kind { trial, questionnaires, finished };
  Kind kind = Kind::finished;
  int task_position = 0;  // for Kind::trial
  int trial_index = 0;    // for Kind::trial
  bool practice = false;  // for Kind::trial: it is the task's practice trial (skip_practice may decline it)
  // For Kind::questionnaires: the (task, instrument) pairs still unanswered.
  std::vector<std::pair<std::string, Questionnaire>> pending;
};

struct ResumeReport {
  int interrupted_trials = 0;  // running trials found and marked interrupted
  NextStep next;
};

// Called by end_trial before it commits: it must return once every event and
// telemetry sample of the trial is in the database (Logger::flush).
using FlushFn = std::function<common::Status()>;

// The devices and drivers a session runs with ('' for a part it does not use).
struct SessionDevices {
  std::string haptic_device;        // e.g. "OpenHaptics device", "mouse"
  std::string openhaptics_version;  // the OpenHaptics runtime's version
  std::string xr_runtime;           // OpenXR runtime name and version
  std::string gl_renderer;          // GL_RENDERER
  std::string gl_version;           // GL_VERSION
};

class Session {
 public:
  // Opens the session of an enrolled participant. `actor` goes into the audit rows.
  static common::Result<Session> open(store::Database& db, const Protocol& protocol, std::string_view participant_code,
                                      std::string actor = "session");
  // Enrolls a participant and opens its session in one step.
  static common::Result<Session> enroll(store::Database& db, const Protocol& protocol, const EnrollRequest& request,
                                        const EnrollContext& context);

  const Condition& condition() const { return condition_; }
  const std::string& code() const { return condition_.participant_code; }
  std::int64_t id() const { return session_id_; }
  SessionState state() const { return state_; }
  int step_index() const { return step_index_; }

  // True when a trial is `running` in the database (after a crash, or while
  // this process runs it).
  common::Result<bool> has_running_trial();
  // Marks running trials interrupted (a crash happened) and applies the policy.
  common::Result<ResumeReport> resume(const std::string& at_utc);
  // What the participant does next. Refused while a trial is running.
  common::Result<NextStep> next();

  // Starts the next trial (created -> task on the first one).
  common::Result<TrialRef> begin_trial(const std::string& at_utc);
  // Commits the trial's summary and metrics in one transaction; advances to
  // the next task (or to questionnaires) after a task's last trial.
  common::Status end_trial(const TrialRef& trial, const std::vector<Metric>& metrics, const std::string& at_utc,
                           const FlushFn& flush = {});

  // Declines the practice trial of `task_id`, which must be the next step
  // (created -> task on the first task). Stored and audited in one
  // transaction; next() then offers the task's first counted trial.
  common::Status skip_practice(const std::string& task_id, const std::string& at_utc);

  // Aborts the current task `task_id` (state created or task, the task at
  // step_index; a trial of it may be running): see the header's paragraph.
  // An empty reason is bad input; nothing is written on refusal.
  common::Status abort_task(const std::string& task_id, const std::string& reason, const std::string& at_utc);

  // Questionnaires (state questionnaires), one per task and instrument; a
  // second answer to the same item is refused (corrections append instead).
  // `presentation`: the order, sides and choices of the 15 comparisons as
  // shown (weighted TLX only), validated against the response and stored and
  // audited in the response's transaction.
  common::Status record_tlx(const std::string& task_id, const TlxResponse& response, const std::string& at_utc,
                            const std::optional<TlxPresentationRecord>& presentation = std::nullopt);
  common::Status record_realism(const std::string& task_id, int rating, const std::string& at_utc);
  common::Status complete(const std::string& at_utc);

  // What this run of the session uses, recorded by the session app when it
  // starts or resumes the session: stored (chained) with this build's version
  // and git commit, and listed in every export's provenance.
  common::Status record_environment(const SessionDevices& devices, const std::string& at_utc);

  // Terminal transitions; a running trial becomes `aborted`. Data stays.
  common::Status withdraw(const std::string& reason, const std::string& at_utc);
  common::Status abort(const std::string& reason, const std::string& at_utc);

 private:
  Session(store::Database& db, const Protocol& protocol, Condition condition, std::int64_t session_id,
          std::string actor)
      : db_(&db), protocol_(&protocol), condition_(std::move(condition)), session_id_(session_id), actor_(std::move(actor)) {}
  common::Status reload();
  common::Result<NextStep> compute_next();
  common::Result<std::optional<int>> next_trial_index();  // of the current task; empty when it is done
  common::Result<bool> task_aborted(const std::string& task_id);
  common::Status transition(SessionState to, int step_index, const std::string& at_utc, const std::string& note);
  common::Status advance_if_task_done(const std::string& at_utc);
  // `also` runs inside the response's transaction, after its rows.
  common::Status record_items(const std::string& instrument, const std::string& task_id,
                              const std::vector<std::pair<std::string, double>>& items, const std::string& at_utc,
                              const std::function<common::Status()>& also = {});
  common::Status terminate(SessionState to, const std::string& reason, const std::string& at_utc);

  store::Database* db_;
  const Protocol* protocol_;
  Condition condition_;
  std::int64_t session_id_ = 0;
  std::string actor_;
  SessionState state_ = SessionState::created;
  int step_index_ = 0;
};

// Withdraws a participant by code without needing the protocol (the CLI's
// `study withdraw`): records the withdrawal, ends the session and audits it.
common::Status withdraw_participant(store::Database& db, const std::string& code, const std::string& reason,
                                    const std::string& at_utc, const std::string& actor);

// Corrections (append, never overwrite): study/session/correction.hpp.

}  // namespace heritage::study
