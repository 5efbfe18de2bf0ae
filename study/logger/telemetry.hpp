// Telemetry samples and the BLOB format of a telemetry_chunk row; the byte
// layout of each format version is data_schema/telemetry.md.
//   heritage.telemetry.v2 (written): sample_count records of 108 bytes, 13
//     little-endian IEEE doubles and one little-endian uint32:
//     t_s, position_m xyz, velocity_m_per_s xyz, force_commanded_N xyz,
//     force_sent_N xyz, buttons.
//   heritage.telemetry.v1 (read only): sample_count records of 84 bytes
//     (t_s, position xyz, velocity xyz, force xyz, buttons; the force is the
//     one sent to the device) packed from the start of the blob, then
//     8 * sample_count zero bytes (the v1 writer sized the blob at 92 bytes a
//     record). v1 has no commanded force.
// Plus the direct (thread-free) writers for events and telemetry chunks that
// the logger thread uses and that a caller without threads may use too, and
// the typed reader of a trial's stored telemetry.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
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
  glm::dvec3 force_commanded_N{0.0};    // [N] what engine::step commanded
  glm::dvec3 force_sent_N{0.0};         // [N] what went to the device (after passivity and safety)
  std::uint32_t buttons = 0;
  bool operator==(const TelemetrySample&) const = default;
};

inline constexpr const char* kTelemetryFormat = "heritage.telemetry.v2";
inline constexpr std::size_t kTelemetryRecordBytes = 13 * 8 + 4;  // 108, v2
inline constexpr const char* kTelemetryFormatV1 = "heritage.telemetry.v1";
inline constexpr std::size_t kTelemetryV1RecordBytes = 10 * 8 + 4;  // 84
inline constexpr std::size_t kTelemetryV1PaddingBytes = 8;          // zero bytes per record, at the blob's end

// Decoded records of one chunk. A v1 chunk has no commanded force: its
// samples' force_commanded_N are zero and has_force_commanded is false.
struct TelemetryRecords {
  std::vector<TelemetrySample> samples;
  bool has_force_commanded = true;
};

// v2 bytes.
std::vector<std::byte> encode_telemetry(std::span<const TelemetrySample> samples);
// Decodes a chunk of the named format. Fails (naming telemetry_chunk and the
// field) on an unknown format, or when the blob is not sample_count records
// of that format (a v1 blob's padding must be zero).
common::Result<TelemetryRecords> decode_telemetry(std::string_view format, std::span<const std::byte> blob,
                                                  std::int64_t sample_count);

// Inserts events (inside the caller's transaction). Kind and fields follow
// engine::EventKind; data_json holds tick, position_m, value, index, flag.
common::Status write_events(store::Database& db, std::int64_t trial_id, std::span<const engine::Event> events);
// A count of events lost before they reached the database, stored as an
// event of kind "logger.events_dropped" so it is never hidden.
common::Status write_event_drops(store::Database& db, std::int64_t trial_id, double t_s, std::uint64_t dropped);
// Inserts one chunk (inside the caller's transaction).
common::Status write_telemetry_chunk(store::Database& db, std::int64_t trial_id, int chunk_index, double rate_Hz,
                                     std::span<const TelemetrySample> samples, std::uint64_t dropped);

// A trial's stored telemetry, decoded, in chunk order.
struct StoredTrialTelemetry {
  std::vector<TelemetrySample> samples;
  std::vector<bool> has_force_commanded;  // per sample (false for samples of v1 chunks)
  std::int64_t dropped_samples = 0;       // sum of the chunks' dropped_count
  double rate_Hz = 0;                     // of the first chunk (0 when none)
};
common::Result<StoredTrialTelemetry> read_trial_telemetry(store::Database& db, std::int64_t trial_id);

}  // namespace heritage::study
