#include "study/store/session_environment.hpp"

#include "study/store/migrations.hpp"
#include "study/store/row_chain.hpp"

namespace heritage::study::store {

Status insert_session_environment(Database& db, std::int64_t session_id, const SessionEnvironment& e) {
  auto ins = db.prepare(
      "INSERT INTO session_environment (session_id, recorded_utc, heritage_version, git_commit, haptic_device, "
      "openhaptics_version, xr_runtime, gl_renderer, gl_version) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  HERITAGE_TRY(ins);
  ins->bind(1, session_id)
      .bind(2, e.recorded_utc)
      .bind(3, e.heritage_version)
      .bind(4, e.git_commit)
      .bind(5, e.haptic_device)
      .bind(6, e.openhaptics_version)
      .bind(7, e.xr_runtime)
      .bind(8, e.gl_renderer)
      .bind(9, e.gl_version);
  HERITAGE_TRY(ins->run());
  return chain_row(db, "session_environment", {db.last_insert_rowid()});
}

Result<std::vector<SessionEnvironmentRow>> session_environments(Database& db) {
  std::vector<SessionEnvironmentRow> out;
  auto has = has_table(db, "session_environment");
  HERITAGE_TRY(has);
  if (!*has) return out;
  auto q = db.prepare(
      "SELECT p.code, e.recorded_utc, e.heritage_version, e.git_commit, e.haptic_device, e.openhaptics_version, e.xr_runtime, "
      "e.gl_renderer, e.gl_version FROM session_environment e JOIN session s ON s.id = e.session_id "
      "JOIN participant p ON p.id = s.participant_id ORDER BY p.code, e.id");
  HERITAGE_TRY(q);
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) {
    out.push_back({r.column_text(0),
                   {r.column_text(1), r.column_text(2), r.column_text(3), r.column_text(4), r.column_text(5), r.column_text(6),
                    r.column_text(7), r.column_text(8)}});
  }));
  return out;
}

}  // namespace heritage::study::store
