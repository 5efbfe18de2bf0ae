// Session rows and the facts of a run that hang off a session: its state
// transitions, a withdrawal, a declined practice trial and an aborted task.
// The state machine itself is study/session/session.hpp's; states are the
// text the schema's CHECK lists.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "study/store/database.hpp"

namespace heritage::study::store {

struct SessionRecord {
  std::string state;
  int step_index = 0;
};

// The one INSERT of a session row (state 'created'); returns its id.
Result<std::int64_t> insert_session(Database& db, std::int64_t participant_id, const std::string& at_utc);
Result<std::optional<SessionRecord>> read_session(Database& db, std::int64_t session_id);
Status update_session(Database& db, std::int64_t session_id, const SessionRecord& to, const std::string& at_utc);
// The session of a participant code (empty when no such participant).
Result<std::optional<std::int64_t>> session_of(Database& db, const std::string& code);

struct TransitionRecord {
  std::int64_t session_id = 0;
  std::string from_state;  // "" for the enrollment's first transition
  std::string to_state;
  int step_index = 0;
  std::string at_utc;
  std::string note;
};
Status insert_session_transition(Database& db, const TransitionRecord& transition);

Status insert_withdrawal(Database& db, std::int64_t participant_id, const std::string& reason, const std::string& at_utc);
// The first withdrawal's reason; empty when the participant has not withdrawn.
Result<std::optional<std::string>> withdrawal_reason(Database& db, std::int64_t participant_id);

// A declined practice trial (table practice_skip).
struct PracticeSkipRecord {
  std::string code;  // the participant's (read only)
  std::string task;
  std::string at_utc;
};
Status insert_practice_skip(Database& db, std::int64_t session_id, const std::string& task, const std::string& at_utc);
Result<bool> practice_skipped(Database& db, std::int64_t session_id, const std::string& task);
// Every declined practice trial, by participant code and task.
Result<std::vector<PracticeSkipRecord>> practice_skips(Database& db);

// An aborted task (table task_abort).
struct TaskAbortRecord {
  std::int64_t session_id = 0;
  std::string code;  // the participant's (read only)
  std::string task;
  std::string reason;
  std::optional<std::int64_t> aborted_trial_id;
  std::string at_utc;
};
Status insert_task_abort(Database& db, const TaskAbortRecord& abort);
Result<bool> task_aborted(Database& db, std::int64_t session_id, const std::string& task);
// Every aborted task, by participant code and task.
Result<std::vector<TaskAbortRecord>> task_aborts(Database& db);

}  // namespace heritage::study::store
