#include "study/store/trial_quality.hpp"

#include <cmath>

namespace heritage::study::store {

bool is_quality_metric(std::string_view name) { return name == kServoOverrunsName || name == kEndedByExperimenterName; }

Result<std::vector<TrialQuality>> completed_trial_quality(Database& db) {
  auto q = db.prepare(
      "SELECT p.code, t.task, t.trial_index, t.practice, "
      "(SELECT m.value FROM trial_metric m WHERE m.trial_id = t.id AND m.name = ?1), "
      "EXISTS (SELECT 1 FROM trial_metric m WHERE m.trial_id = t.id AND m.name = ?2 AND m.value <> 0), "
      "(SELECT count(*) FROM event e WHERE e.trial_id = t.id AND e.kind = 'device_lost'), "
      "(SELECT coalesce(sum(c.sample_count), 0) FROM telemetry_chunk c WHERE c.trial_id = t.id), "
      "(SELECT coalesce(sum(c.dropped_count), 0) FROM telemetry_chunk c WHERE c.trial_id = t.id) "
      "FROM trial t "
      "JOIN session s ON s.id = t.session_id "
      "JOIN participant p ON p.id = s.participant_id "
      "WHERE t.status = 'completed' "
      "ORDER BY p.code, t.task, t.trial_index, t.attempt");
  HERITAGE_TRY(q);
  q->bind(1, kServoOverrunsName).bind(2, kEndedByExperimenterName);
  std::vector<TrialQuality> out;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) {
    TrialQuality t;
    t.code = r.column_text(0);
    t.task = r.column_text(1);
    t.trial_index = static_cast<int>(r.column_int(2));
    t.practice = r.column_int(3) != 0;
    if (r.column_type(4) != SQLITE_NULL) t.servo_overruns = static_cast<std::int64_t>(std::llround(r.column_double(4)));
    t.ended_by_experimenter = r.column_int(5) != 0;
    t.device_lost_events = r.column_int(6);
    t.telemetry_samples = r.column_int(7);
    t.telemetry_dropped = r.column_int(8);
    out.push_back(std::move(t));
  }));
  return out;
}

}  // namespace heritage::study::store
