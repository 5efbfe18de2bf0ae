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
    for (const auto* v : {&s.position_m, &s.velocity_m_per_s, &s.force_N})
      for (int i = 0; i < 3; ++i) put_le(p, (*v)[i]);
    put_le(p, s.buttons);
  }
  return out;
}

common::Result<std::vector<TelemetrySample>> decode_telemetry(std::span<const std::byte> blob) {
  if (blob.size() % kTelemetryRecordBytes != 0)
    return common::failure("telemetry_chunk", "data", "blob of " + std::to_string(blob.size()) +
                                                          " bytes is not a whole number of " +
                                                          std::to_string(kTelemetryRecordBytes) + "-byte records");
  std::vector<TelemetrySample> out(blob.size() / kTelemetryRecordBytes);
  const std::byte* p = blob.data();
  for (auto& s : out) {
    s.t_s = get_le<double>(p);
    for (auto* v : {&s.position_m, &s.velocity_m_per_s, &s.force_N})
      for (int i = 0; i < 3; ++i) (*v)[i] = get_le<double>(p);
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

}  // namespace heritage::study
