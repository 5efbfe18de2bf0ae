#include "study/store/questionnaires.hpp"

#include "study/store/row_chain.hpp"

#include "study/store/migrations.hpp"

namespace heritage::study::store {

namespace {

constexpr const char* kPresentationColumns =
    "SELECT p.code, x.task, x.position, x.pair_index, x.left_item, x.right_item, x.chosen, x.order_seed "
    "FROM tlx_presentation x JOIN session s ON s.id = x.session_id JOIN participant p ON p.id = s.participant_id ";

TlxPresentationRow read_presentation(Statement& r) {
  return {r.column_text(0), r.column_text(1), static_cast<int>(r.column_int(2)), static_cast<int>(r.column_int(3)),
          r.column_text(4), r.column_text(5), r.column_text(6), r.column_text(7)};
}

}  // namespace

Status insert_questionnaire_item(Database& db, std::int64_t session_id, const QuestionnaireItem& i, const std::string& recorded_utc) {
  auto ins = db.prepare_cached(
      "INSERT INTO questionnaire_response (session_id, instrument, task, item, value, recorded_utc) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  HERITAGE_TRY(ins);
  ins->get().bind(1, session_id).bind(2, i.instrument).bind(3, i.task).bind(4, i.item).bind(5, i.value).bind(6, recorded_utc);
  HERITAGE_TRY(ins->get().run());
  return chain_row(db, "questionnaire_response", {db.last_insert_rowid()});
}

Result<bool> has_questionnaire_response(Database& db, std::int64_t session_id, const std::string& instrument,
                                        const std::string& task) {
  auto q = db.prepare_cached("SELECT 1 FROM questionnaire_response WHERE session_id = ?1 AND instrument = ?2 AND task = ?3 LIMIT 1");
  HERITAGE_TRY(q);
  q->get().bind(1, session_id).bind(2, instrument).bind(3, task);
  return read_one_row(q->get(), [](Statement&) {});
}

Result<std::vector<QuestionnaireItem>> questionnaire_items(Database& db, std::int64_t session_id) {
  auto q = db.prepare_cached("SELECT instrument, task, item, value FROM questionnaire_response WHERE session_id = ?1 ORDER BY id");
  HERITAGE_TRY(q);
  q->get().bind(1, session_id);
  std::vector<QuestionnaireItem> out;
  HERITAGE_TRY(for_each_row(q->get(), [&](Statement& r) {
    out.push_back({r.column_text(0), r.column_text(1), r.column_text(2), r.column_double(3)});
  }));
  return out;
}

Status insert_tlx_presentation(Database& db, std::int64_t session_id, const TlxPresentationRow& x) {
  auto ins = db.prepare_cached(
      "INSERT INTO tlx_presentation (session_id, task, position, pair_index, left_item, right_item, chosen, order_seed) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  HERITAGE_TRY(ins);
  ins->get()
      .bind(1, session_id)
      .bind(2, x.task)
      .bind(3, x.position)
      .bind(4, x.pair_index)
      .bind(5, x.left_item)
      .bind(6, x.right_item)
      .bind(7, x.chosen)
      .bind(8, x.order_seed);
  HERITAGE_TRY(ins->get().run());
  return chain_row(db, "tlx_presentation", {session_id, x.task, std::int64_t{x.position}});
}

Result<std::vector<TlxPresentationRow>> tlx_presentation(Database& db, std::int64_t session_id) {
  std::vector<TlxPresentationRow> out;
  auto has = has_table(db, "tlx_presentation");
  HERITAGE_TRY(has);
  if (!*has) return out;
  auto q = db.prepare_cached(std::string(kPresentationColumns) + "WHERE x.session_id = ?1 ORDER BY x.task, x.position");
  HERITAGE_TRY(q);
  q->get().bind(1, session_id);
  HERITAGE_TRY(for_each_row(q->get(), [&](Statement& r) { out.push_back(read_presentation(r)); }));
  return out;
}

Result<std::vector<TlxPresentationRow>> all_tlx_presentations(Database& db) {
  auto q = db.prepare(std::string(kPresentationColumns) + "ORDER BY p.code, x.task, x.position");
  HERITAGE_TRY(q);
  std::vector<TlxPresentationRow> out;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) { out.push_back(read_presentation(r)); }));
  return out;
}

}  // namespace heritage::study::store
