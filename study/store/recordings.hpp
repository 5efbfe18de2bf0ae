// What the logger thread writes during a trial: events (table event) and
// telemetry in chunks (table telemetry_chunk, the blob format is
// study/logger/telemetry.hpp's). Cached statements: the logger commits
// batches of these many times a second. And the read side the telemetry
// export and plots use: the trials that have telemetry, their chunks (blobs
// undecoded) and their events.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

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

// A trial that has telemetry, with whose it is.
struct TelemetryTrial {
  std::int64_t trial_id = 0;
  std::string participant_code;
  std::string task;
  int trial_index = 0;
  int attempt = 1;
  bool practice = false;
  std::string status;  // running | completed | interrupted | aborted
  std::string condition_json;
  std::int64_t sample_count = 0;     // over its chunks
  std::int64_t dropped_samples = 0;  // over its chunks' dropped_count
};
// Every trial with at least one telemetry chunk, by participant enrollment
// then trial id; only `participant_code`'s (and `task`'s) when given.
Result<std::vector<TelemetryTrial>> telemetry_trials(Database& db, const std::optional<std::string>& participant_code = {},
                                                     const std::optional<std::string>& task = {});

struct StoredTelemetryChunk {
  int chunk_index = 0;
  double t0_s = 0;
  double rate_Hz = 0;
  std::int64_t sample_count = 0;
  std::int64_t dropped_count = 0;
  std::string format;
  std::vector<std::byte> data;
};
// A trial's chunks in chunk order, one at a time (a study's telemetry need not fit in memory).
Status for_each_telemetry_chunk(Database& db, std::int64_t trial_id,
                                const std::function<Status(const StoredTelemetryChunk&)>& fn);
// The total sample_count of every stored chunk.
Result<std::int64_t> stored_telemetry_samples(Database& db);

// A trial's events in time order (ties by id).
Result<std::vector<EventRecord>> trial_events(Database& db, std::int64_t trial_id);

}  // namespace heritage::study::store
