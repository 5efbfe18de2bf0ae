// Checks the session records whose only witness is an audit row written in
// the same transaction: each NASA-TLX presentation (table tlx_presentation,
// Session::record_tlx) and each declined practice trial (table
// practice_skip, Session::skip_practice) and each aborted task (table
// task_abort, Session::abort_task: reason, time and aborted trial) must equal
// its audit row (actions tlx_presentation, practice_skipped and
// task_aborted), and each such audit row must still
// have its rows. `heritage study verify` reports the first mismatch; the
// audit chain itself is store::verify_audit's.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/result.hpp"
#include "study/store/database.hpp"

namespace heritage::study {

struct SessionRecordVerification {
  std::int64_t tlx_presentations = 0;  // (participant, task) presentations checked
  std::int64_t practice_skips = 0;
  std::int64_t task_aborts = 0;
  std::optional<std::string> problem;  // the first mismatch, naming participant and task
  bool ok() const { return !problem.has_value(); }
};

common::Result<SessionRecordVerification> verify_session_records(store::Database& db);

}  // namespace heritage::study
