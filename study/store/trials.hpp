// Trial rows: one per attempt of a trial, `running` from begin to end, then
// completed, interrupted (found running on resume) or aborted. The trial
// commit path (Session::begin_trial / end_trial) uses these with cached
// statements, so a commit compiles no SQL.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "study/store/database.hpp"

namespace heritage::study::store {

struct TrialRecord {
  std::int64_t id = 0;
  std::int64_t session_id = 0;
  std::string task;
  std::string within_level;
  int trial_index = 0;
  int attempt = 1;
  bool practice = false;
  std::string status;  // running | completed | interrupted | aborted
  std::string condition_json;
  std::string started_utc;
  std::string ended_utc;
};

// The one INSERT of a trial row, status 'running'; returns its id.
Result<std::int64_t> insert_trial(Database& db, const TrialRecord& trial);
// The highest attempt of (session, task, trial_index) so far (0 when none).
Result<int> last_attempt(Database& db, std::int64_t session_id, const std::string& task, int trial_index);
Result<bool> has_running_trial(Database& db, std::int64_t session_id);
// The running trials of a session (id, task, trial_index, attempt), in id order.
Result<std::vector<TrialRecord>> running_trials(Database& db, std::int64_t session_id);
// Ends one running trial as `status` (interrupted | aborted | completed).
Status end_trial_row(Database& db, std::int64_t trial_id, const std::string& status, const std::string& at_utc);
// Aborts every running trial of a session; returns how many.
Result<int> abort_running_trials(Database& db, std::int64_t session_id, const std::string& at_utc);
// The trial indices of a task that are done: completed, or interrupted too when `count_interrupted`.
Result<std::set<int>> done_trial_indices(Database& db, std::int64_t session_id, const std::string& task, bool count_interrupted);
// How many distinct counted (non-practice) trials of a task were completed.
Result<std::int64_t> completed_counted_trials(Database& db, std::int64_t session_id, const std::string& task);

// What the commit of a trial checks in one read: the session's state and the trial's status.
struct CommitCheck {
  std::string session_state;
  int step_index = 0;
  std::optional<std::string> trial_status;  // empty when the trial is not this session's
};
// Empty when the session does not exist.
Result<std::optional<CommitCheck>> read_commit_check(Database& db, std::int64_t session_id, std::int64_t trial_id);

// The completed trial (id, practice) of (session, task, trial_index), if any.
Result<std::optional<TrialRecord>> find_completed_trial(Database& db, std::int64_t session_id, const std::string& task,
                                                         int trial_index);
// A session's completed counted trials, by task and trial_index (the exports).
Result<std::vector<TrialRecord>> completed_counted_trial_rows(Database& db, std::int64_t session_id);

// Trials left running or marked interrupted, with their participant's code (study status).
struct UnfinishedTrial {
  std::string code;
  TrialRecord trial;
};
Result<std::vector<UnfinishedTrial>> unfinished_trials(Database& db);

}  // namespace heritage::study::store
