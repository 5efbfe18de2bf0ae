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

Result<std::vector<TelemetryTrial>> telemetry_trials(Database& db, const std::optional<std::string>& participant_code,
                                                     const std::optional<std::string>& task) {
  auto q = db.prepare(
      "SELECT t.id, p.code, t.task, t.trial_index, t.attempt, t.practice, t.status, t.condition_json, "
      "(SELECT sum(c.sample_count) FROM telemetry_chunk c WHERE c.trial_id = t.id), "
      "(SELECT sum(c.dropped_count) FROM telemetry_chunk c WHERE c.trial_id = t.id) FROM trial t "
      "JOIN session s ON s.id = t.session_id JOIN participant p ON p.id = s.participant_id "
      "WHERE EXISTS (SELECT 1 FROM telemetry_chunk c WHERE c.trial_id = t.id) "
      "AND (?1 IS NULL OR p.code = ?1) AND (?2 IS NULL OR t.task = ?2) ORDER BY p.id, t.id");
  HERITAGE_TRY(q);
  q->bind(1, participant_code).bind(2, task);
  std::vector<TelemetryTrial> out;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) {
    out.push_back({r.column_int(0), r.column_text(1), r.column_text(2), static_cast<int>(r.column_int(3)),
                   static_cast<int>(r.column_int(4)), r.column_int(5) != 0, r.column_text(6), r.column_text(7),
                   r.column_int(8), r.column_int(9)});
  }));
  return out;
}

Status for_each_telemetry_chunk(Database& db, std::int64_t trial_id,
                                const std::function<Status(const StoredTelemetryChunk&)>& fn) {
  auto q = db.prepare(
      "SELECT chunk_index, t0_s, rate_Hz, sample_count, dropped_count, format, data FROM telemetry_chunk "
      "WHERE trial_id = ?1 ORDER BY chunk_index");
  HERITAGE_TRY(q);
  q->bind(1, trial_id);
  return for_each_row(*q, [&](Statement& r) {
    const StoredTelemetryChunk c{static_cast<int>(r.column_int(0)), r.column_double(1), r.column_double(2), r.column_int(3),
                                 r.column_int(4), r.column_text(5), r.column_blob(6)};
    return fn(c);
  });
}

Result<std::int64_t> stored_telemetry_samples(Database& db) {
  auto q = db.prepare("SELECT coalesce(sum(sample_count), 0) FROM telemetry_chunk");
  HERITAGE_TRY(q);
  std::int64_t n = 0;
  HERITAGE_TRY(read_one_row(*q, [&](Statement& r) { n = r.column_int(0); }));
  return n;
}

Result<std::vector<EventRecord>> trial_events(Database& db, std::int64_t trial_id) {
  auto q = db.prepare("SELECT t_s, kind, data_json FROM event WHERE trial_id = ?1 ORDER BY t_s, id");
  HERITAGE_TRY(q);
  q->bind(1, trial_id);
  std::vector<EventRecord> out;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) { out.push_back({trial_id, r.column_double(0), r.column_text(1), r.column_text(2)}); }));
  return out;
}

}  // namespace heritage::study::store
