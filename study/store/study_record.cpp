#include "study/store/study_record.hpp"

#include "study/store/row_chain.hpp"

namespace heritage::study::store {

Status insert_study(Database& db, const StudyRecord& s) {
  auto ins = db.prepare(
      "INSERT INTO study (id, protocol_id, title, seed, created_utc, tool_version) VALUES (1, ?1, ?2, ?3, ?4, ?5)");
  HERITAGE_TRY(ins);
  ins->bind(1, s.protocol_id).bind(2, s.title).bind(3, static_cast<std::int64_t>(s.seed)).bind(4, s.created_utc).bind(5, s.tool_version);
  HERITAGE_TRY(ins->run());
  return chain_row(db, "study", {std::int64_t{1}});
}

Result<StudyRecord> read_study(Database& db) {
  auto q = db.prepare("SELECT protocol_id, title, seed, created_utc, tool_version FROM study WHERE id = 1");
  HERITAGE_TRY(q);
  StudyRecord s;
  auto found = read_one_row(*q, [&](Statement& r) {
    s = {r.column_text(0), r.column_text(1), static_cast<std::uint64_t>(r.column_int(2)), r.column_text(3), r.column_text(4)};
  });
  HERITAGE_TRY(found);
  if (!*found) return common::failure(db.path(), "study", "has no study row");
  return s;
}

}  // namespace heritage::study::store
