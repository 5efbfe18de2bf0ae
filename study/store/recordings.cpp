#include "study/store/recordings.hpp"

#include "study/store/row_chain.hpp"

namespace heritage::study::store {

Status insert_event(Database& db, const EventRecord& e) {
  auto ins = db.prepare_cached("INSERT INTO event (trial_id, t_s, kind, data_json) VALUES (?1, ?2, ?3, ?4)");
  HERITAGE_TRY(ins);
  ins->get().bind(1, e.trial_id).bind(2, e.t_s).bind(3, e.kind).bind(4, e.data_json);
  HERITAGE_TRY(ins->get().run());
  return chain_row(db, "event", {db.last_insert_rowid()});
}

Status insert_telemetry_chunk(Database& db, const TelemetryChunkRecord& c) {
  auto ins = db.prepare_cached(
      "INSERT INTO telemetry_chunk (trial_id, chunk_index, t0_s, rate_Hz, sample_count, dropped_count, format, data) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  HERITAGE_TRY(ins);
  ins->get()
      .bind(1, c.trial_id)
      .bind(2, c.chunk_index)
      .bind(3, c.t0_s)
      .bind(4, c.rate_Hz)
      .bind(5, c.sample_count)
      .bind(6, c.dropped_count)
      .bind(7, c.format)
      .bind_blob(8, c.data);
  HERITAGE_TRY(ins->get().run());
  return chain_row(db, "telemetry_chunk", {db.last_insert_rowid()});
}

Result<int> next_telemetry_chunk_index(Database& db, std::int64_t trial_id) {
  auto q = db.prepare("SELECT coalesce(max(chunk_index) + 1, 0) FROM telemetry_chunk WHERE trial_id = ?1");
  HERITAGE_TRY(q);
  q->bind(1, trial_id);
  int next = 0;
  HERITAGE_TRY(read_one_row(*q, [&](Statement& r) { next = static_cast<int>(r.column_int(0)); }));
  return next;
}

}  // namespace heritage::study::store
