#include "study/logger/telemetry.hpp"

#include <nlohmann/json.hpp>

#include <bit>
#include <cstring>

#include "study/store/recordings.hpp"

namespace heritage::study {

namespace {

template <typename T>
void put_le(std::byte*& p, T v) {
  static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big);
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  std::memcpy(p, b, sizeof(T));
  p += sizeof(T);
}

template <typename T>
T get_le(const std::byte*& p) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  T v;
  std::memcpy(&v, b, sizeof(T));
  p += sizeof(T);
  return v;
}

}  // namespace

std::vector<std::byte> encode_telemetry(std::span<const TelemetrySample> samples) {
  std::vector<std::byte> out(samples.size() * kTelemetryRecordBytes);
  std::byte* p = out.data();
  for (const auto& s : samples) {
    put_le(p, s.t_s);
    for (const auto* v : {&s.position_m, &s.velocity_m_per_s, &s.force_commanded_N, &s.force_sent_N})
      for (int i = 0; i < 3; ++i) put_le(p, (*v)[i]);
    put_le(p, s.buttons);
  }
  return out;
}

common::Result<TelemetryRecords> decode_telemetry(std::string_view format, std::span<const std::byte> blob,
                                                  std::int64_t sample_count) {
  const bool v1 = format == kTelemetryFormatV1;
  if (!v1 && format != kTelemetryFormat)
    return common::failure("telemetry_chunk", "format",
                           std::string("'").append(format).append("' is not one of ") + kTelemetryFormatV1 + ", " +
                               kTelemetryFormat);
  if (sample_count < 0) return common::failure("telemetry_chunk", "sample_count", "is negative");
  const std::size_t n = static_cast<std::size_t>(sample_count);
  const std::size_t record = v1 ? kTelemetryV1RecordBytes : kTelemetryRecordBytes;
  const std::size_t expected = n * (v1 ? kTelemetryV1RecordBytes + kTelemetryV1PaddingBytes : kTelemetryRecordBytes);
  if (blob.size() != expected)
    return common::failure("telemetry_chunk", "data",
                           "blob of " + std::to_string(blob.size()) + " bytes is not " + std::to_string(n) + " " +
                               std::string(format) + " records (" + std::to_string(expected) + " bytes)");
  for (std::size_t i = n * record; i < blob.size(); ++i)
    if (blob[i] != std::byte{0})
      return common::failure("telemetry_chunk", "data", "byte " + std::to_string(i) + " of the v1 padding is not zero");
  TelemetryRecords out;
  out.has_force_commanded = !v1;
  out.samples.resize(n);
  const std::byte* p = blob.data();
  for (auto& s : out.samples) {
    s.t_s = get_le<double>(p);
    for (auto* v : {&s.position_m, &s.velocity_m_per_s})
      for (int i = 0; i < 3; ++i) (*v)[i] = get_le<double>(p);
    if (!v1)
      for (int i = 0; i < 3; ++i) s.force_commanded_N[i] = get_le<double>(p);
    for (int i = 0; i < 3; ++i) s.force_sent_N[i] = get_le<double>(p);
    s.buttons = get_le<std::uint32_t>(p);
  }
  return out;
}

common::Status write_events(store::Database& db, std::int64_t trial_id, std::span<const engine::Event> events) {
  if (events.empty()) return {};
  for (const auto& e : events) {
    nlohmann::ordered_json data = {{"tick", e.tick},
                                   {"position_m", {e.position_m.x, e.position_m.y, e.position_m.z}},
                                   {"value", e.value},
                                   {"index", e.index},
                                   {"flag", e.flag}};
    HERITAGE_TRY(store::insert_event(db, {trial_id, e.time_s, std::string(engine::event_kind_name(e.kind)), data.dump()}));
  }
  return {};
}

common::Status write_event_drops(store::Database& db, std::int64_t trial_id, double t_s, std::uint64_t dropped) {
  return store::insert_event(db, {trial_id, t_s, "logger.events_dropped", nlohmann::json({{"count", dropped}}).dump()});
}

common::Status write_telemetry_chunk(store::Database& db, std::int64_t trial_id, int chunk_index, double rate_Hz,
                                     std::span<const TelemetrySample> samples, std::uint64_t dropped) {
  const auto blob = encode_telemetry(samples);
  return store::insert_telemetry_chunk(db, {trial_id, chunk_index, samples.empty() ? 0.0 : samples.front().t_s, rate_Hz,
                                            static_cast<std::int64_t>(samples.size()), static_cast<std::int64_t>(dropped),
                                            kTelemetryFormat, blob});
}

common::Result<StoredTrialTelemetry> read_trial_telemetry(store::Database& db, std::int64_t trial_id) {
  StoredTrialTelemetry out;
  HERITAGE_TRY(store::for_each_telemetry_chunk(db, trial_id, [&](const store::StoredTelemetryChunk& c) -> common::Status {
    auto records = decode_telemetry(c.format, c.data, c.sample_count);
    HERITAGE_TRY(records);
    if (out.rate_Hz == 0) out.rate_Hz = c.rate_Hz;
    out.dropped_samples += c.dropped_count;
    out.samples.insert(out.samples.end(), records->samples.begin(), records->samples.end());
    out.has_force_commanded.insert(out.has_force_commanded.end(), records->samples.size(), records->has_force_commanded);
    return {};
  }));
  return out;
}

}  // namespace heritage::study
