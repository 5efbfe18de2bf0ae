// Telemetry samples and the BLOB format of a telemetry_chunk row
// ("heritage.telemetry.v1"): sample_count records of 11 little-endian IEEE
// doubles and one little-endian uint32, 92 bytes each:
//   t_s, position_m xyz, velocity_m_per_s xyz, force_N xyz, buttons.
// Plus the direct (thread-free) writers for events and telemetry chunks that
// the logger thread uses and that a caller without threads may use too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "common/result.hpp"
#include "engine/event.hpp"
#include "study/store/database.hpp"

namespace heritage::study {

struct TelemetrySample {
  double t_s = 0;                       // [s] trial time
  glm::dvec3 position_m{0.0};           // [m] tool tip, device frame
  glm::dvec3 velocity_m_per_s{0.0};     // [m/s]
  glm::dvec3 force_N{0.0};              // [N] commanded force
  std::uint32_t buttons = 0;
  bool operator==(const TelemetrySample&) const = default;
};

inline constexpr const char* kTelemetryFormat = "heritage.telemetry.v1";
inline constexpr std::size_t kTelemetryRecordBytes = 11 * 8 + 4;

std::vector<std::byte> encode_telemetry(std::span<const TelemetrySample> samples);
// Fails when the blob is not a whole number of records.
common::Result<std::vector<TelemetrySample>> decode_telemetry(std::span<const std::byte> blob);

// Inserts events (inside the caller's transaction). Kind and fields follow
// engine::EventKind; data_json holds tick, position_m, value, index, flag.
common::Status write_events(store::Database& db, std::int64_t trial_id, std::span<const engine::Event> events);
// A count of events lost before they reached the database, stored as an
// event of kind "logger.events_dropped" so it is never hidden.
common::Status write_event_drops(store::Database& db, std::int64_t trial_id, double t_s, std::uint64_t dropped);
// Inserts one chunk (inside the caller's transaction).
common::Status write_telemetry_chunk(store::Database& db, std::int64_t trial_id, int chunk_index, double rate_Hz,
                                     std::span<const TelemetrySample> samples, std::uint64_t dropped);

}  // namespace heritage::study
