#include "study/store/sessions.hpp"

#include "study/store/row_chain.hpp"

namespace heritage::study::store {

Result<std::int64_t> insert_session(Database& db, std::int64_t participant_id, const std::string& at_utc) {
  auto ins = db.prepare(
      "INSERT INTO session (participant_id, state, step_index, created_utc, updated_utc) VALUES (?1, 'created', 0, ?2, ?2)");
  HERITAGE_TRY(ins);
  ins->bind(1, participant_id).bind(2, at_utc);
  HERITAGE_TRY(ins->run());
  const std::int64_t id = db.last_insert_rowid();
  HERITAGE_TRY(chain_row(db, "session", {id}));
  return id;
}

Result<std::optional<SessionRecord>> read_session(Database& db, std::int64_t session_id) {
  auto q = db.prepare_cached("SELECT state, step_index FROM session WHERE id = ?1");
  HERITAGE_TRY(q);
  q->get().bind(1, session_id);
  std::optional<SessionRecord> out;
  HERITAGE_TRY(read_one_row(q->get(), [&](Statement& r) { out = SessionRecord{r.column_text(0), static_cast<int>(r.column_int(1))}; }));
  return out;
}

Status update_session(Database& db, std::int64_t session_id, const SessionRecord& to, const std::string& at_utc) {
  auto up = db.prepare_cached("UPDATE session SET state = ?1, step_index = ?2, updated_utc = ?3 WHERE id = ?4");
  HERITAGE_TRY(up);
  up->get().bind(1, to.state).bind(2, to.step_index).bind(3, at_utc).bind(4, session_id);
  HERITAGE_TRY(up->get().run());
  return chain_row(db, "session", {session_id});
}

Result<std::optional<std::int64_t>> session_of(Database& db, const std::string& code) {
  auto q = db.prepare("SELECT s.id FROM session s JOIN participant p ON p.id = s.participant_id WHERE p.code = ?1");
  HERITAGE_TRY(q);
  q->bind(1, code);
  std::optional<std::int64_t> out;
  HERITAGE_TRY(read_one_row(*q, [&](Statement& r) { out = r.column_int(0); }));
  return out;
}

Status insert_session_transition(Database& db, const TransitionRecord& t) {
  auto ins = db.prepare_cached(
      "INSERT INTO session_transition (session_id, from_state, to_state, step_index, at_utc, note) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  HERITAGE_TRY(ins);
  ins->get().bind(1, t.session_id).bind(2, t.from_state).bind(3, t.to_state).bind(4, t.step_index).bind(5, t.at_utc).bind(6, t.note);
  HERITAGE_TRY(ins->get().run());
  return chain_row(db, "session_transition", {db.last_insert_rowid()});
}

Status insert_withdrawal(Database& db, std::int64_t participant_id, const std::string& reason, const std::string& at_utc) {
  auto ins = db.prepare("INSERT INTO withdrawal (participant_id, reason, at_utc) VALUES (?1, ?2, ?3)");
  HERITAGE_TRY(ins);
  ins->bind(1, participant_id).bind(2, reason).bind(3, at_utc);
  HERITAGE_TRY(ins->run());
  return chain_row(db, "withdrawal", {db.last_insert_rowid()});
}

Result<std::optional<std::string>> withdrawal_reason(Database& db, std::int64_t participant_id) {
  auto q = db.prepare_cached("SELECT reason FROM withdrawal WHERE participant_id = ?1 ORDER BY id LIMIT 1");
  HERITAGE_TRY(q);
  q->get().bind(1, participant_id);
  std::optional<std::string> out;
  HERITAGE_TRY(read_one_row(q->get(), [&](Statement& r) { out = r.column_text(0); }));
  return out;
}

Status insert_practice_skip(Database& db, std::int64_t session_id, const std::string& task, const std::string& at_utc) {
  auto ins = db.prepare_cached("INSERT INTO practice_skip (session_id, task, at_utc) VALUES (?1, ?2, ?3)");
  HERITAGE_TRY(ins);
  ins->get().bind(1, session_id).bind(2, task).bind(3, at_utc);
  HERITAGE_TRY(ins->get().run());
  return chain_row(db, "practice_skip", {session_id, task});
}

Result<bool> practice_skipped(Database& db, std::int64_t session_id, const std::string& task) {
  auto q = db.prepare_cached("SELECT 1 FROM practice_skip WHERE session_id = ?1 AND task = ?2");
  HERITAGE_TRY(q);
  q->get().bind(1, session_id).bind(2, task);
  return read_one_row(q->get(), [](Statement&) {});
}

Result<std::vector<PracticeSkipRecord>> practice_skips(Database& db) {
  auto q = db.prepare(
      "SELECT p.code, k.task, k.at_utc FROM practice_skip k JOIN session s ON s.id = k.session_id "
      "JOIN participant p ON p.id = s.participant_id ORDER BY p.code, k.task");
  HERITAGE_TRY(q);
  std::vector<PracticeSkipRecord> out;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) { out.push_back({r.column_text(0), r.column_text(1), r.column_text(2)}); }));
  return out;
}

Status insert_task_abort(Database& db, const TaskAbortRecord& a) {
  auto ins = db.prepare(
      "INSERT INTO task_abort (session_id, task, reason, aborted_trial_id, at_utc) VALUES (?1, ?2, ?3, ?4, ?5)");
  HERITAGE_TRY(ins);
  ins->bind(1, a.session_id).bind(2, a.task).bind(3, a.reason).bind(4, a.aborted_trial_id).bind(5, a.at_utc);
  HERITAGE_TRY(ins->run());
  return chain_row(db, "task_abort", {a.session_id, a.task});
}

Result<bool> task_aborted(Database& db, std::int64_t session_id, const std::string& task) {
  auto q = db.prepare_cached("SELECT 1 FROM task_abort WHERE session_id = ?1 AND task = ?2");
  HERITAGE_TRY(q);
  q->get().bind(1, session_id).bind(2, task);
  return read_one_row(q->get(), [](Statement&) {});
}

Result<std::vector<TaskAbortRecord>> task_aborts(Database& db) {
  auto q = db.prepare(
      "SELECT k.session_id, p.code, k.task, k.reason, k.aborted_trial_id, k.at_utc FROM task_abort k "
      "JOIN session s ON s.id = k.session_id JOIN participant p ON p.id = s.participant_id ORDER BY p.code, k.task");
  HERITAGE_TRY(q);
  std::vector<TaskAbortRecord> out;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) {
    out.push_back({r.column_int(0), r.column_text(1), r.column_text(2), r.column_text(3),
                   r.is_null(4) ? std::nullopt : std::optional<std::int64_t>(r.column_int(4)), r.column_text(5)});
  }));
  return out;
}

}  // namespace heritage::study::store
