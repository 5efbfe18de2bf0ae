#include "study/store/trials.hpp"

#include "study/store/row_chain.hpp"

namespace heritage::study::store {

Result<std::int64_t> insert_trial(Database& db, const TrialRecord& t) {
  auto ins = db.prepare_cached(
      "INSERT INTO trial (session_id, task, within_level, trial_index, attempt, practice, status, condition_json, started_utc) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, 'running', ?7, ?8)");
  HERITAGE_TRY(ins);
  ins->get()
      .bind(1, t.session_id)
      .bind(2, t.task)
      .bind(3, t.within_level)
      .bind(4, t.trial_index)
      .bind(5, t.attempt)
      .bind(6, t.practice ? 1 : 0)
      .bind(7, t.condition_json)
      .bind(8, t.started_utc);
  HERITAGE_TRY(ins->get().run());
  const std::int64_t id = db.last_insert_rowid();
  HERITAGE_TRY(chain_row(db, "trial", {id}));
  return id;
}

Result<int> last_attempt(Database& db, std::int64_t session_id, const std::string& task, int trial_index) {
  auto q = db.prepare_cached("SELECT coalesce(max(attempt), 0) FROM trial WHERE session_id = ?1 AND task = ?2 AND trial_index = ?3");
  HERITAGE_TRY(q);
  q->get().bind(1, session_id).bind(2, task).bind(3, trial_index);
  int attempt = 0;
  HERITAGE_TRY(read_one_row(q->get(), [&](Statement& r) { attempt = static_cast<int>(r.column_int(0)); }));
  return attempt;
}

Result<bool> has_running_trial(Database& db, std::int64_t session_id) {
  auto q = db.prepare_cached("SELECT 1 FROM trial WHERE session_id = ?1 AND status = 'running' LIMIT 1");
  HERITAGE_TRY(q);
  q->get().bind(1, session_id);
  return read_one_row(q->get(), [](Statement&) {});
}

Result<std::vector<TrialRecord>> running_trials(Database& db, std::int64_t session_id) {
  auto q = db.prepare("SELECT id, task, trial_index, attempt FROM trial WHERE session_id = ?1 AND status = 'running' ORDER BY id");
  HERITAGE_TRY(q);
  q->bind(1, session_id);
  std::vector<TrialRecord> out;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) {
    TrialRecord t;
    t.id = r.column_int(0);
    t.session_id = session_id;
    t.task = r.column_text(1);
    t.trial_index = static_cast<int>(r.column_int(2));
    t.attempt = static_cast<int>(r.column_int(3));
    t.status = "running";
    out.push_back(std::move(t));
  }));
  return out;
}

Status end_trial_row(Database& db, std::int64_t trial_id, const std::string& status, const std::string& at_utc) {
  auto up = db.prepare_cached("UPDATE trial SET status = ?1, ended_utc = ?2 WHERE id = ?3 AND status = 'running'");
  HERITAGE_TRY(up);
  up->get().bind(1, status).bind(2, at_utc).bind(3, trial_id);
  HERITAGE_TRY(up->get().run());
  return db.changes() > 0 ? chain_row(db, "trial", {trial_id}) : Status{};
}

Result<int> abort_running_trials(Database& db, std::int64_t session_id, const std::string& at_utc) {
  auto running = running_trials(db, session_id);
  HERITAGE_TRY(running);
  for (const auto& t : *running) HERITAGE_TRY(end_trial_row(db, t.id, "aborted", at_utc));
  return static_cast<int>(running->size());
}

Result<std::set<int>> done_trial_indices(Database& db, std::int64_t session_id, const std::string& task, bool count_interrupted) {
  auto q = db.prepare_cached(
      "SELECT DISTINCT trial_index FROM trial WHERE session_id = ?1 AND task = ?2 AND "
      "(status = 'completed' OR (?3 AND status = 'interrupted'))");
  HERITAGE_TRY(q);
  q->get().bind(1, session_id).bind(2, task).bind(3, count_interrupted ? 1 : 0);
  std::set<int> done;
  HERITAGE_TRY(for_each_row(q->get(), [&](Statement& r) { done.insert(static_cast<int>(r.column_int(0))); }));
  return done;
}

Result<std::int64_t> completed_counted_trials(Database& db, std::int64_t session_id, const std::string& task) {
  auto q = db.prepare(
      "SELECT count(DISTINCT trial_index) FROM trial WHERE session_id = ?1 AND task = ?2 AND status = 'completed' AND practice = 0");
  HERITAGE_TRY(q);
  q->bind(1, session_id).bind(2, task);
  std::int64_t n = 0;
  HERITAGE_TRY(read_one_row(*q, [&](Statement& r) { n = r.column_int(0); }));
  return n;
}

Result<std::optional<CommitCheck>> read_commit_check(Database& db, std::int64_t session_id, std::int64_t trial_id) {
  auto q = db.prepare_cached(
      "SELECT s.state, s.step_index, t.status FROM session s LEFT JOIN trial t ON t.id = ?2 AND t.session_id = s.id "
      "WHERE s.id = ?1");
  HERITAGE_TRY(q);
  q->get().bind(1, session_id).bind(2, trial_id);
  std::optional<CommitCheck> out;
  HERITAGE_TRY(read_one_row(q->get(), [&](Statement& r) {
    out = CommitCheck{r.column_text(0), static_cast<int>(r.column_int(1)),
                      r.is_null(2) ? std::nullopt : std::optional<std::string>(r.column_text(2))};
  }));
  return out;
}

Result<std::optional<TrialRecord>> find_completed_trial(Database& db, std::int64_t session_id, const std::string& task,
                                                         int trial_index) {
  auto q = db.prepare(
      "SELECT id, practice FROM trial WHERE session_id = ?1 AND task = ?2 AND trial_index = ?3 AND status = 'completed'");
  HERITAGE_TRY(q);
  q->bind(1, session_id).bind(2, task).bind(3, trial_index);
  std::optional<TrialRecord> out;
  HERITAGE_TRY(read_one_row(*q, [&](Statement& r) {
    TrialRecord t;
    t.id = r.column_int(0);
    t.session_id = session_id;
    t.task = task;
    t.trial_index = trial_index;
    t.practice = r.column_int(1) != 0;
    t.status = "completed";
    out = std::move(t);
  }));
  return out;
}

Result<std::vector<TrialRecord>> completed_counted_trial_rows(Database& db, std::int64_t session_id) {
  auto q = db.prepare_cached(
      "SELECT id, task, trial_index, started_utc, ended_utc FROM trial WHERE session_id = ?1 AND status = 'completed' "
      "AND practice = 0 ORDER BY task, trial_index");
  HERITAGE_TRY(q);
  q->get().bind(1, session_id);
  std::vector<TrialRecord> out;
  HERITAGE_TRY(for_each_row(q->get(), [&](Statement& r) {
    TrialRecord t;
    t.id = r.column_int(0);
    t.session_id = session_id;
    t.task = r.column_text(1);
    t.trial_index = static_cast<int>(r.column_int(2));
    t.status = "completed";
    t.started_utc = r.column_text(3);
    t.ended_utc = r.column_text(4);
    out.push_back(std::move(t));
  }));
  return out;
}

Result<std::vector<UnfinishedTrial>> unfinished_trials(Database& db) {
  auto q = db.prepare(
      "SELECT p.code, t.task, t.trial_index, t.attempt, t.status, t.started_utc FROM trial t "
      "JOIN session s ON s.id = t.session_id JOIN participant p ON p.id = s.participant_id "
      "WHERE t.status IN ('running', 'interrupted') ORDER BY p.id, t.id");
  HERITAGE_TRY(q);
  std::vector<UnfinishedTrial> out;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) {
    UnfinishedTrial u;
    u.code = r.column_text(0);
    u.trial.task = r.column_text(1);
    u.trial.trial_index = static_cast<int>(r.column_int(2));
    u.trial.attempt = static_cast<int>(r.column_int(3));
    u.trial.status = r.column_text(4);
    u.trial.started_utc = r.column_text(5);
    out.push_back(std::move(u));
  }));
  return out;
}

}  // namespace heritage::study::store
