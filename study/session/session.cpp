#include "study/session/session.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "study/questionnaire/likert.hpp"
#include "study/store/audit.hpp"
#include "study/store/build_info.hpp"
#include "study/store/questionnaires.hpp"
#include "study/store/session_environment.hpp"
#include "study/store/sessions.hpp"
#include "study/store/trial_metrics.hpp"
#include "study/store/trials.hpp"

namespace heritage::study {

namespace {

using common::bad_input;
using common::failure;
using common::Result;
using common::Status;
using store::Database;
using Json = nlohmann::ordered_json;


Status write_transition(Database& db, std::int64_t session_id, const std::string& code, SessionState from,
                        SessionState to, int step_index, const std::string& at_utc, const std::string& note,
                        const std::string& actor) {
  HERITAGE_TRY(store::update_session(db, session_id, {std::string(to_string(to)), step_index}, at_utc));
  HERITAGE_TRY(store::insert_session_transition(
      db, {session_id, std::string(to_string(from)), std::string(to_string(to)), step_index, at_utc, note}));
  Json details = {{"from", to_string(from)}, {"to", to_string(to)}, {"step_index", step_index}, {"note", note}};
  auto audit = store::append_audit(db, {at_utc, actor, "transition", code, details.dump()});
  if (!audit.ok()) return audit.error();
  return {};
}

struct SessionRow {
  SessionState state = SessionState::created;
  int step_index = 0;
};

Result<SessionRow> load_session_row(Database& db, std::int64_t session_id) {
  auto row = store::read_session(db, session_id);
  HERITAGE_TRY(row);
  if (!*row) return failure(db.path(), "session", "session " + std::to_string(session_id) + " does not exist");
  auto state = parse_session_state((*row)->state);
  HERITAGE_TRY(state);
  return SessionRow{*state, (*row)->step_index};
}

Status check_reason(const std::string& reason) {
  if (reason.empty()) return bad_input("--reason", "", "a reason is required");
  if (reason.size() > 2000) return bad_input("--reason", "", "is longer than 2000 characters");
  return {};
}

Status terminate_session(Database& db, std::int64_t session_id, std::int64_t participant_id, const std::string& code,
                         SessionState to, const std::string& reason, const std::string& at_utc, const std::string& actor) {
  HERITAGE_TRY(check_reason(reason));
  auto tx = store::Transaction::begin(db);
  HERITAGE_TRY(tx);
  auto row = load_session_row(db, session_id);
  HERITAGE_TRY(row);
  if (row->state == SessionState::withdrawn)
    return bad_input("--participant", "", "participant '" + code + "' is already withdrawn");
  if (to == SessionState::aborted && is_terminal(row->state))
    return bad_input("--participant", "", "the session of '" + code + "' has already ended (" +
                                              std::string(to_string(row->state)) + ")");
  auto aborted_trials = store::abort_running_trials(db, session_id, at_utc);
  HERITAGE_TRY(aborted_trials);
  if (to == SessionState::withdrawn) HERITAGE_TRY(store::insert_withdrawal(db, participant_id, reason, at_utc));
  Json details = {{"reason", reason}, {"from", to_string(row->state)}, {"aborted_trials", *aborted_trials}};
  HERITAGE_TRY(store::append_audit(db, {at_utc, actor, to == SessionState::withdrawn ? "withdraw" : "abort", code, details.dump()}));
  HERITAGE_TRY(write_transition(db, session_id, code, row->state, to, row->step_index, at_utc, reason, actor));
  return tx->commit();
}

// The presentation rows and their audit row (the response's transaction is open).
Status store_tlx_presentation(Database& db, std::int64_t session_id, const std::string& code, const std::string& task_id,
                              const TlxPresentationRecord& p, const std::string& at_utc, const std::string& actor) {
  const std::string seed = std::to_string(p.order_seed);
  auto name = [](TlxDimension d) { return std::string(kTlxNames[static_cast<size_t>(d)]); };
  Json pairs = Json::array();
  for (size_t k = 0; k < p.pairs.size(); ++k) {
    const TlxPresentedPair& pair = p.pairs[k];
    HERITAGE_TRY(store::insert_tlx_presentation(db, session_id,
                                                {"", task_id, static_cast<int>(k + 1), pair.pair_index, name(pair.left),
                                                 name(pair.right), name(p.chosen[k]), seed}));
    pairs.push_back({pair.pair_index, name(pair.left), name(pair.right), name(p.chosen[k])});
  }
  Json details = {{"task", task_id}, {"order_seed", seed}, {"pairs", pairs}};
  auto audit = store::append_audit(db, {at_utc, actor, "tlx_presentation", code, details.dump()});
  if (!audit.ok()) return audit.error();
  return {};
}

Status validate_metrics(const std::vector<Metric>& metrics) {
  std::set<std::string> seen;
  for (const auto& m : metrics) {
    const std::string field = "metric '" + m.name + "'";
    if (m.name.empty() || m.name.size() > 64 ||
        m.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos ||
        !std::islower(static_cast<unsigned char>(m.name[0])))
      return bad_input("trial_metric", field, "a metric name is 1-64 of a-z, 0-9 and '_', starting with a letter");
    if (!std::isfinite(m.value)) return bad_input("trial_metric", field, "value is not a finite number");
    if (m.unit.empty()) return bad_input("trial_metric", field, "has no unit (write \"1\" for a dimensionless value)");
    if (!seen.insert(m.name).second) return bad_input("trial_metric", field, "is given twice");
  }
  return {};
}

}  // namespace

std::string_view to_string(SessionState s) {
  switch (s) {
    case SessionState::created: return "created";
    case SessionState::task: return "task";
    case SessionState::questionnaires: return "questionnaires";
    case SessionState::complete: return "complete";
    case SessionState::withdrawn: return "withdrawn";
    case SessionState::aborted: return "aborted";
  }
  return "?";
}

Result<SessionState> parse_session_state(std::string_view text) {
  for (auto s : {SessionState::created, SessionState::task, SessionState::questionnaires, SessionState::complete,
                 SessionState::withdrawn, SessionState::aborted})
    if (to_string(s) == text) return s;
  return failure("", "session.state", "unknown session state '" + std::string(text) + "'");
}

Result<Session> Session::open(Database& db, const Protocol& protocol, std::string_view code, std::string actor) {
  auto e = find_enrollment(db, std::string(code));
  HERITAGE_TRY(e);
  auto c = condition_for(protocol, e->allocation, e->code);
  HERITAGE_TRY(c);
  Session s(db, protocol, std::move(*c), e->session_id, std::move(actor));
  HERITAGE_TRY(s.reload());
  return s;
}

Result<Session> Session::enroll(Database& db, const Protocol& protocol, const EnrollRequest& request,
                                const EnrollContext& context) {
  auto e = study::enroll(db, protocol, request, context);
  HERITAGE_TRY(e);
  return open(db, protocol, e->code, context.actor);
}

Status Session::reload() {
  auto row = load_session_row(*db_, session_id_);
  HERITAGE_TRY(row);
  state_ = row->state;
  step_index_ = row->step_index;
  return {};
}

Result<bool> Session::has_running_trial() {
  return store::has_running_trial(*db_, session_id_);
}

Result<NextStep> Session::compute_next() {
  NextStep next;
  if (is_terminal(state_)) return next;
  if (state_ == SessionState::created) {
    next.kind = NextStep::Kind::trial;
    next.practice = !condition_.tasks.empty() && condition_.tasks.front().is_practice(0);
    return next;
  }
  if (state_ == SessionState::questionnaires) {
    next.kind = NextStep::Kind::questionnaires;
    for (const auto& t : condition_.tasks) {
      auto aborted = task_aborted(t.task_id);  // an aborted task's questionnaires are not asked
      HERITAGE_TRY(aborted);
      if (*aborted) continue;
      for (const auto instrument : protocol_->questionnaires) {
        auto has = store::has_questionnaire_response(*db_, session_id_, std::string(instrument_name(instrument)), t.task_id);
        HERITAGE_TRY(has);
        if (!*has) next.pending.emplace_back(t.task_id, instrument);
      }
    }
    return next;
  }
  auto index = next_trial_index();
  HERITAGE_TRY(index);
  if (!*index) return failure(db_->path(), "session", "the current task is finished but the session did not advance");
  next.kind = NextStep::Kind::trial;
  next.task_position = step_index_;
  next.trial_index = **index;
  next.practice = condition_.tasks[static_cast<size_t>(step_index_)].is_practice(**index);
  return next;
}

Result<std::optional<int>> Session::next_trial_index() {
  CHECK(state_ == SessionState::task);
  CHECK_LT(step_index_, static_cast<int>(condition_.tasks.size()));
  const TaskCondition& t = condition_.tasks[static_cast<size_t>(step_index_)];
  auto aborted = task_aborted(t.task_id);
  HERITAGE_TRY(aborted);
  if (*aborted) return std::optional<int>();
  const bool skip = protocol_->interrupted_trial_policy == InterruptedTrialPolicy::skip;
  auto done_indices = store::done_trial_indices(*db_, session_id_, t.task_id, skip);
  HERITAGE_TRY(done_indices);
  std::set<int>& done = *done_indices;
  if (t.practice_trial) {
    auto skipped = store::practice_skipped(*db_, session_id_, t.task_id);
    HERITAGE_TRY(skipped);
    if (*skipped) done.insert(0);
  }
  for (int i = 0; i < t.total_trials(); ++i)
    if (!done.count(i)) return std::optional<int>(i);
  return std::optional<int>();
}

Result<bool> Session::task_aborted(const std::string& task_id) {
  return store::task_aborted(*db_, session_id_, task_id);
}

Result<NextStep> Session::next() {
  HERITAGE_TRY(reload());
  auto running = has_running_trial();
  HERITAGE_TRY(running);
  if (*running) return failure(db_->path(), "trial", "a trial of '" + code() + "' is still running; resume the session first");
  return compute_next();
}

Status Session::transition(SessionState to, int step_index, const std::string& at_utc, const std::string& note) {
  HERITAGE_TRY(write_transition(*db_, session_id_, code(), state_, to, step_index, at_utc, note, actor_));
  state_ = to;
  step_index_ = step_index;
  return {};
}

Status Session::advance_if_task_done(const std::string& at_utc) {
  if (state_ != SessionState::task) return {};
  auto index = next_trial_index();
  HERITAGE_TRY(index);
  if (*index) return {};  // a trial of this task is still to do
  const int k = static_cast<int>(condition_.tasks.size());
  const std::string done_task = condition_.tasks[static_cast<size_t>(step_index_)].task_id;
  if (step_index_ + 1 < k) return transition(SessionState::task, step_index_ + 1, at_utc, "finished " + done_task);
  return transition(SessionState::questionnaires, k, at_utc, "finished " + done_task);
}

Result<ResumeReport> Session::resume(const std::string& at_utc) {
  ResumeReport report;
  {
    auto tx = store::Transaction::begin(*db_);
    HERITAGE_TRY(tx);
    HERITAGE_TRY(reload());
    auto running = store::running_trials(*db_, session_id_);
    HERITAGE_TRY(running);
    std::vector<Json> interrupted;
    for (const auto& t : *running)
      interrupted.push_back({{"trial_id", t.id}, {"task", t.task}, {"trial_index", t.trial_index}, {"attempt", t.attempt}});
    if (!interrupted.empty()) {
      const char* policy = protocol_->interrupted_trial_policy == InterruptedTrialPolicy::rerun ? "rerun" : "skip";
      for (auto& t : interrupted) {
        HERITAGE_TRY(store::end_trial_row(*db_, t["trial_id"].get<std::int64_t>(), "interrupted", at_utc));
        t["policy"] = policy;
        HERITAGE_TRY(store::append_audit(*db_, {at_utc, actor_, "trial_interrupted", code(), t.dump()}));
      }
      HERITAGE_TRY(advance_if_task_done(at_utc));
      HERITAGE_TRY(tx->commit());
    }
    report.interrupted_trials = static_cast<int>(interrupted.size());
  }
  HERITAGE_TRY(reload());
  auto next = compute_next();
  HERITAGE_TRY(next);
  report.next = std::move(*next);
  return report;
}

Result<TrialRef> Session::begin_trial(const std::string& at_utc) {
  // Between trials is a quiet moment: checkpoint here (if the WAL is due) so
  // that the next trial's commit does not.
  HERITAGE_TRY(db_->checkpoint_if_due());
  TrialRef ref;
  Status s = [&]() -> Status {
    auto tx = store::Transaction::begin(*db_);
    HERITAGE_TRY(tx);
    auto next = this->next();
    HERITAGE_TRY(next);
    if (next->kind != NextStep::Kind::trial)
      return failure(db_->path(), "session", "participant '" + code() + "' has no trial to run (state " +
                                                 std::string(to_string(state_)) + ")");
    if (state_ == SessionState::created) HERITAGE_TRY(transition(SessionState::task, 0, at_utc, "first trial"));
    const TaskCondition& t = condition_.tasks[static_cast<size_t>(next->task_position)];
    ref.task_position = next->task_position;
    ref.task_id = t.task_id;
    ref.trial_index = next->trial_index;
    ref.practice = t.is_practice(next->trial_index);
    auto last = store::last_attempt(*db_, session_id_, t.task_id, ref.trial_index);
    HERITAGE_TRY(last);
    ref.attempt = *last + 1;
    store::TrialRecord row;
    row.session_id = session_id_;
    row.task = t.task_id;
    row.within_level = t.within_level;
    row.trial_index = ref.trial_index;
    row.attempt = ref.attempt;
    row.practice = ref.practice;
    row.condition_json = condition_.task_json(t);
    row.started_utc = at_utc;
    auto id = store::insert_trial(*db_, row);
    HERITAGE_TRY(id);
    ref.trial_id = *id;
    return tx->commit();
  }();
  if (!s.ok()) {
    (void)reload();
    return s.error();
  }
  return ref;
}

Status Session::skip_practice(const std::string& task_id, const std::string& at_utc) {
  Status s = [&]() -> Status {
    auto tx = store::Transaction::begin(*db_);
    HERITAGE_TRY(tx);
    auto next = this->next();
    HERITAGE_TRY(next);
    if (next->kind != NextStep::Kind::trial)
      return bad_input("practice", task_id, "participant '" + code() + "' has no trial to run (state " +
                                                std::string(to_string(state_)) + ")");
    const TaskCondition& t = condition_.tasks[static_cast<size_t>(next->task_position)];
    if (t.task_id != task_id)
      return bad_input("practice", task_id, "the next task of '" + code() + "' is '" + t.task_id + "'");
    if (!next->practice)
      return bad_input("practice", task_id,
                       t.practice_trial ? "the practice trial is already done or declined; the next trial is a counted one"
                                        : "the protocol gives this task no practice trial");
    if (state_ == SessionState::created) HERITAGE_TRY(transition(SessionState::task, 0, at_utc, "first task"));
    HERITAGE_TRY(store::insert_practice_skip(*db_, session_id_, task_id, at_utc));
    Json details = {{"task", task_id}, {"trial_index", next->trial_index}};
    HERITAGE_TRY(store::append_audit(*db_, {at_utc, actor_, "practice_skipped", code(), details.dump()}));
    HERITAGE_TRY(advance_if_task_done(at_utc));
    return tx->commit();
  }();
  (void)reload();
  return s;
}

Status Session::abort_task(const std::string& task_id, const std::string& reason, const std::string& at_utc) {
  HERITAGE_TRY(check_reason(reason));
  Status s = [&]() -> Status {
    auto tx = store::Transaction::begin(*db_);
    HERITAGE_TRY(tx);
    HERITAGE_TRY(reload());
    if (state_ != SessionState::created && state_ != SessionState::task)
      return bad_input("task", task_id, "participant '" + code() + "' has no task under way (state " +
                                              std::string(to_string(state_)) + ")");
    const int position = state_ == SessionState::created ? 0 : step_index_;
    CHECK_LT(position, static_cast<int>(condition_.tasks.size()));
    const TaskCondition& t = condition_.tasks[static_cast<size_t>(position)];
    if (t.task_id != task_id)
      return bad_input("task", task_id, "the current task of '" + code() + "' is '" + t.task_id + "'");
    auto running = store::running_trials(*db_, session_id_);
    HERITAGE_TRY(running);
    Json aborted_trial = nullptr;
    std::optional<std::int64_t> aborted_id;
    for (const auto& r : *running) {
      if (r.task != task_id || aborted_id)
        return failure(db_->path(), "trial", "trial " + std::to_string(r.id) + " of '" + code() +
                                                 "' is running but is not the current trial of '" + task_id + "'");
      aborted_id = r.id;
      aborted_trial = {{"trial_id", r.id}, {"trial_index", r.trial_index}, {"attempt", r.attempt}};
    }
    if (aborted_id) HERITAGE_TRY(store::end_trial_row(*db_, *aborted_id, "aborted", at_utc));
    auto done = store::completed_counted_trials(*db_, session_id_, task_id);
    HERITAGE_TRY(done);
    const std::int64_t completed = *done;
    if (state_ == SessionState::created) HERITAGE_TRY(transition(SessionState::task, 0, at_utc, "first task"));
    HERITAGE_TRY(store::insert_task_abort(*db_, {session_id_, "", task_id, reason, aborted_id, at_utc}));
    Json details = {{"task", task_id},
                    {"reason", reason},
                    {"aborted_trial", aborted_trial},
                    {"counted_trials_completed", completed},
                    {"counted_trials_planned", t.trials}};
    HERITAGE_TRY(store::append_audit(*db_, {at_utc, actor_, "task_aborted", code(), details.dump()}));
    const int k = static_cast<int>(condition_.tasks.size());
    const std::string note = "aborted " + task_id + ": " + reason;
    if (step_index_ + 1 < k) HERITAGE_TRY(transition(SessionState::task, step_index_ + 1, at_utc, note));
    else HERITAGE_TRY(transition(SessionState::questionnaires, k, at_utc, note));
    return tx->commit();
  }();
  (void)reload();
  return s;
}

Status Session::end_trial(const TrialRef& trial, const std::vector<Metric>& metrics, const std::string& at_utc,
                          const FlushFn& flush) {
  HERITAGE_TRY(validate_metrics(metrics));
  if (flush) HERITAGE_TRY(flush());
  // The commit path: one read (session state and trial status together), the
  // metric rows, the trial update, the audit row and the session's advance,
  // all with cached statements, then one COMMIT (one WAL fsync; it never
  // checkpoints, see store/database.hpp).
  Status s = [&]() -> Status {
    auto tx = store::Transaction::begin(*db_);
    HERITAGE_TRY(tx);
    {
      auto check = store::read_commit_check(*db_, session_id_, trial.trial_id);
      HERITAGE_TRY(check);
      if (!*check) return failure(db_->path(), "session", "session " + std::to_string(session_id_) + " does not exist");
      auto state = parse_session_state((*check)->session_state);
      HERITAGE_TRY(state);
      state_ = *state;
      step_index_ = (*check)->step_index;
      const auto& status = (*check)->trial_status;
      if (!status)
        return failure(db_->path(), "trial", "trial " + std::to_string(trial.trial_id) + " is not a trial of '" + code() + "'");
      if (*status != "running")
        return failure(db_->path(), "trial", "trial " + std::to_string(trial.trial_id) + " is " + *status + ", not running");
    }
    Json metric_json = Json::object();
    for (const auto& m : metrics) {
      HERITAGE_TRY(store::insert_trial_metric(*db_, trial.trial_id, {m.name, m.value, m.unit}));
      metric_json[m.name] = m.value;
    }
    HERITAGE_TRY(store::end_trial_row(*db_, trial.trial_id, "completed", at_utc));
    Json details = {{"trial_id", trial.trial_id}, {"task", trial.task_id}, {"trial_index", trial.trial_index},
                    {"attempt", trial.attempt},   {"practice", trial.practice}, {"metrics", metric_json}};
    HERITAGE_TRY(store::append_audit(*db_, {at_utc, actor_, "trial_end", code(), details.dump()}));
    HERITAGE_TRY(advance_if_task_done(at_utc));
    return tx->commit();
  }();
  if (!s.ok()) (void)reload();
  return s;
}

Status Session::record_items(const std::string& instrument, const std::string& task_id,
                             const std::vector<std::pair<std::string, double>>& items, const std::string& at_utc,
                             const std::function<Status()>& also) {
  const auto it = std::find_if(condition_.tasks.begin(), condition_.tasks.end(), [&](const TaskCondition& t) { return t.task_id == task_id; });
  if (it == condition_.tasks.end()) return bad_input(instrument, "task", "'" + task_id + "' is not a task of this session");
  const Questionnaire q = instrument == kTlxInstrument ? Questionnaire::nasa_tlx : Questionnaire::realism_likert7;
  if (std::find(protocol_->questionnaires.begin(), protocol_->questionnaires.end(), q) == protocol_->questionnaires.end())
    return bad_input(instrument, "", "the protocol does not include this questionnaire");
  Status s = [&]() -> Status {
    auto tx = store::Transaction::begin(*db_);
    HERITAGE_TRY(tx);
    HERITAGE_TRY(reload());
    if (state_ != SessionState::questionnaires)
      return bad_input(instrument, "", "questionnaires are answered after the tasks; the session is in state " +
                                           std::string(to_string(state_)));
    auto aborted = task_aborted(task_id);
    HERITAGE_TRY(aborted);
    if (*aborted) return bad_input(instrument, task_id, "the task was aborted; its questionnaires are not asked");
    auto answered = store::has_questionnaire_response(*db_, session_id_, instrument, task_id);
    HERITAGE_TRY(answered);
    if (*answered)
      return bad_input(instrument, task_id, "already answered; a change is a correction, which appends rather than overwrites");
    for (const auto& [item, value] : items)
      HERITAGE_TRY(store::insert_questionnaire_item(*db_, session_id_, {instrument, task_id, item, value}, at_utc));
    if (also) HERITAGE_TRY(also());
    return tx->commit();
  }();
  if (!s.ok()) (void)reload();
  return s;
}

Status Session::record_tlx(const std::string& task_id, const TlxResponse& r, const std::string& at_utc,
                           const std::optional<TlxPresentationRecord>& presentation) {
  const std::string field = std::string(kTlxInstrument) + "[" + task_id + "]";
  HERITAGE_TRY(validate_tlx(r, protocol_->nasa_tlx_weighted, field));
  if (presentation) HERITAGE_TRY(validate_tlx_presentation(*presentation, r, field));
  const TlxScores scores = score_tlx(r);
  std::vector<std::pair<std::string, double>> items;
  for (size_t i = 0; i < kTlxDimensions; ++i) items.emplace_back(std::string(kTlxNames[i]), r.ratings[i]);
  if (r.weights)
    for (size_t i = 0; i < kTlxDimensions; ++i) items.emplace_back("weight_" + std::string(kTlxNames[i]), (*r.weights)[i]);
  items.emplace_back("raw_0_100", scores.raw_0_100);
  if (scores.weighted_0_100) items.emplace_back("weighted_0_100", *scores.weighted_0_100);
  if (!presentation) return record_items(kTlxInstrument, task_id, items, at_utc);
  return record_items(kTlxInstrument, task_id, items, at_utc,
                      [&]() -> Status { return store_tlx_presentation(*db_, session_id_, code(), task_id, *presentation, at_utc, actor_); });
}

Status Session::record_realism(const std::string& task_id, int rating, const std::string& at_utc) {
  HERITAGE_TRY(validate_realism(rating, std::string(kRealismInstrument) + "[" + task_id + "]"));
  return record_items(kRealismInstrument, task_id, {{"realism", static_cast<double>(rating)}}, at_utc);
}

Status Session::record_environment(const SessionDevices& d, const std::string& at_utc) {
  auto tx = store::Transaction::begin(*db_);
  HERITAGE_TRY(tx);
  HERITAGE_TRY(store::insert_session_environment(
      *db_, session_id_,
      {at_utc, store::heritage_version(), store::heritage_git_commit(), d.haptic_device, d.openhaptics_version, d.xr_runtime,
       d.gl_renderer, d.gl_version}));
  return tx->commit();
}

Status Session::complete(const std::string& at_utc) {
  Status s = [&]() -> Status {
    auto tx = store::Transaction::begin(*db_);
    HERITAGE_TRY(tx);
    auto next = this->next();
    HERITAGE_TRY(next);
    if (next->kind != NextStep::Kind::questionnaires)
      return failure(db_->path(), "session", "participant '" + code() + "' cannot complete in state " + std::string(to_string(state_)));
    if (!next->pending.empty())
      return bad_input("questionnaires", next->pending.front().first,
                       std::string(instrument_name(next->pending.front().second)) + " is not answered yet");
    HERITAGE_TRY(transition(SessionState::complete, step_index_, at_utc, "complete"));
    return tx->commit();
  }();
  (void)reload();
  return s;
}

Status Session::terminate(SessionState to, const std::string& reason, const std::string& at_utc) {
  auto e = find_enrollment(*db_, code());
  HERITAGE_TRY(e);
  Status s = terminate_session(*db_, session_id_, e->participant_id, code(), to, reason, at_utc, actor_);
  (void)reload();
  return s;
}

Status Session::withdraw(const std::string& reason, const std::string& at_utc) {
  return terminate(SessionState::withdrawn, reason, at_utc);
}

Status Session::abort(const std::string& reason, const std::string& at_utc) {
  return terminate(SessionState::aborted, reason, at_utc);
}

Status withdraw_participant(Database& db, const std::string& code, const std::string& reason, const std::string& at_utc,
                            const std::string& actor) {
  auto e = find_enrollment(db, code);
  HERITAGE_TRY(e);
  return terminate_session(db, e->session_id, e->participant_id, code, SessionState::withdrawn, reason, at_utc, actor);
}

}  // namespace heritage::study
