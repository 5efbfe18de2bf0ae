#include "study/store/trial_metrics.hpp"

#include "study/store/row_chain.hpp"

namespace heritage::study::store {

Status insert_trial_metric(Database& db, std::int64_t trial_id, const MetricRecord& m) {
  auto ins = db.prepare_cached("INSERT INTO trial_metric (trial_id, name, value, unit) VALUES (?1, ?2, ?3, ?4)");
  HERITAGE_TRY(ins);
  ins->get().bind(1, trial_id).bind(2, m.name).bind(3, m.value).bind(4, m.unit);
  HERITAGE_TRY(ins->get().run());
  return chain_row(db, "trial_metric", {trial_id, m.name});
}

Result<std::vector<MetricRecord>> trial_metrics(Database& db, std::int64_t trial_id) {
  auto q = db.prepare_cached("SELECT name, value, unit FROM trial_metric WHERE trial_id = ?1 ORDER BY name");
  HERITAGE_TRY(q);
  q->get().bind(1, trial_id);
  std::vector<MetricRecord> out;
  HERITAGE_TRY(for_each_row(q->get(), [&](Statement& r) { out.push_back({r.column_text(0), r.column_double(1), r.column_text(2)}); }));
  return out;
}

Result<std::vector<TrialMetricRow>> counted_trial_metrics(Database& db) {
  auto q = db.prepare(
      "SELECT p.code, a.arm, t.task, t.within_level, t.trial_index, m.name, m.value, m.unit "
      "FROM trial t "
      "JOIN session s ON s.id = t.session_id "
      "JOIN participant p ON p.id = s.participant_id "
      "JOIN allocation a ON a.participant_id = p.id "
      "JOIN trial_metric m ON m.trial_id = t.id "
      "WHERE t.status = 'completed' AND t.practice = 0 "
      "ORDER BY p.code, t.within_level, m.name, t.trial_index");
  HERITAGE_TRY(q);
  std::vector<TrialMetricRow> out;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) {
    out.push_back({r.column_text(0), r.column_text(1), r.column_text(2), r.column_text(3), static_cast<int>(r.column_int(4)),
                   {r.column_text(5), r.column_double(6), r.column_text(7)}});
  }));
  return out;
}

}  // namespace heritage::study::store
