// What the logger thread writes during a trial: events (table event) and
// telemetry in chunks (table telemetry_chunk, the blob format is
// study/logger/telemetry.hpp's). Cached statements: the logger commits
// batches of these many times a second.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "study/store/database.hpp"

namespace heritage::study::store {

struct EventRecord {
  std::int64_t trial_id = 0;
  double t_s = 0;         // [s] trial time
  std::string kind;       // contact_begin, puncture, logger.events_dropped, ...
  std::string data_json;  // a JSON object
};
// The one INSERT of an event row.
Status insert_event(Database& db, const EventRecord& event);

struct TelemetryChunkRecord {
  std::int64_t trial_id = 0;
  int chunk_index = 0;
  double t0_s = 0;       // [s] first sample's trial time
  double rate_Hz = 0;    // [Hz]
  std::int64_t sample_count = 0;
  std::int64_t dropped_count = 0;
  std::string format;
  std::span<const std::byte> data;
};
// The one INSERT of a telemetry_chunk row.
Status insert_telemetry_chunk(Database& db, const TelemetryChunkRecord& chunk);
// The chunk index after a trial's last stored chunk (0 when none).
Result<int> next_telemetry_chunk_index(Database& db, std::int64_t trial_id);

}  // namespace heritage::study::store
