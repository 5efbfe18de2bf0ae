// The telemetry chunk formats (data_schema/telemetry.md): v2 round-trips
// every field in 108-byte records; a v1 chunk, as the v1 writer laid it out
// byte for byte (84-byte records, then 8 zero bytes per record), still reads;
// malformed chunks fail naming the field.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <string>
#include <vector>

#include "study/logger/telemetry.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study {
namespace {

std::vector<std::byte> from_hex(const std::string& hex) {
  std::vector<std::byte> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) out.push_back(static_cast<std::byte>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return out;
}

// Two samples written by the v1 writer (heritage.telemetry.v1), byte for byte:
//   t 0.5, position (1, 2, -1), velocity 0, force (0.25, 0, -4), buttons 3;
//   t 0.51, position (1.5, 2, -1), velocity (0.1, 0, 0), force (0.5, 0, -4), buttons 1;
// then the 2 x 8 zero bytes the v1 writer left at the end (it sized the blob at 92 bytes a record).
const std::string kV1Chunk =
    "000000000000e03f000000000000f03f0000000000000040000000000000f0bf"
    "000000000000000000000000000000000000000000000000000000000000d03f"
    "000000000000000000000000000010c00300000052b81e85eb51e03f00000000"
    "0000f83f0000000000000040000000000000f0bf9a9999999999b93f00000000"
    "000000000000000000000000000000000000e03f000000000000000000000000"
    "000010c00100000000000000000000000000000000000000";

// The v1 writer as it was (study/logger/telemetry.cpp before v2), on a little-endian host.
struct V1Sample {
  double t_s;
  glm::dvec3 position_m, velocity_m_per_s, force_N;
  std::uint32_t buttons;
};
std::vector<std::byte> v1_writer(const std::vector<V1Sample>& samples) {
  std::vector<std::byte> out(samples.size() * (11 * 8 + 4));
  std::byte* p = out.data();
  auto put = [&](auto v) {
    std::memcpy(p, &v, sizeof v);
    p += sizeof v;
  };
  for (const auto& s : samples) {
    put(s.t_s);
    for (const auto* v : {&s.position_m, &s.velocity_m_per_s, &s.force_N})
      for (int i = 0; i < 3; ++i) put((*v)[i]);
    put(s.buttons);
  }
  return out;
}

class TelemetryFormatTest : public testing::HeritageTest {};

TEST_F(TelemetryFormatTest, V1ChunkReadsRecordByRecord) {
  const auto blob = from_hex(kV1Chunk);
  ASSERT_EQ(blob.size(), 2 * (kTelemetryV1RecordBytes + kTelemetryV1PaddingBytes));
  if constexpr (std::endian::native == std::endian::little) {
    EXPECT_EQ(v1_writer({{0.5, {1, 2, -1}, {0, 0, 0}, {0.25, 0, -4}, 3}, {0.51, {1.5, 2, -1}, {0.1, 0, 0}, {0.5, 0, -4}, 1}}), blob)
        << "the fixture is what the v1 writer wrote";
  }
  auto r = decode_telemetry(kTelemetryFormatV1, blob, 2);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_FALSE(r->has_force_commanded);
  ASSERT_EQ(r->samples.size(), 2u);
  const TelemetrySample& a = r->samples[0];
  EXPECT_EQ(a.t_s, 0.5);
  EXPECT_EQ(a.position_m, glm::dvec3(1, 2, -1));
  EXPECT_EQ(a.velocity_m_per_s, glm::dvec3(0, 0, 0));
  EXPECT_EQ(a.force_sent_N, glm::dvec3(0.25, 0, -4));
  EXPECT_EQ(a.force_commanded_N, glm::dvec3(0.0));
  EXPECT_EQ(a.buttons, 3u);
  // The second record starts at byte 84, not 92: a reader striding by 92 would read it shifted.
  const TelemetrySample& b = r->samples[1];
  EXPECT_EQ(b.t_s, 0.51);
  EXPECT_EQ(b.position_m, glm::dvec3(1.5, 2, -1));
  EXPECT_EQ(b.velocity_m_per_s, glm::dvec3(0.1, 0, 0));
  EXPECT_EQ(b.force_sent_N, glm::dvec3(0.5, 0, -4));
  EXPECT_EQ(b.buttons, 1u);
}

TEST_F(TelemetryFormatTest, V1ChunkWithNonZeroPaddingOrWrongSizeFails) {
  auto blob = from_hex(kV1Chunk);
  EXPECT_FALSE(decode_telemetry(kTelemetryFormatV1, blob, 1).ok());
  EXPECT_FALSE(decode_telemetry(kTelemetryFormatV1, blob, 3).ok());
  blob.back() = std::byte{1};
  auto r = decode_telemetry(kTelemetryFormatV1, blob, 2);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message().find("padding"), std::string::npos) << r.error().message();
  // The same bytes are not a v2 chunk of two records.
  EXPECT_FALSE(decode_telemetry(kTelemetryFormat, from_hex(kV1Chunk), 2).ok());
}

TEST_F(TelemetryFormatTest, V2RoundTripsEveryFieldIn108ByteRecords) {
  std::vector<TelemetrySample> in(3);
  for (int k = 0; k < 3; ++k) {
    in[k].t_s = 0.01 * k;
    in[k].position_m = {0.1 * k, -0.2, 1e-9 * k};
    in[k].velocity_m_per_s = {1, -2, 3.5 * k};
    in[k].force_commanded_N = {0.5 * k, 1.25, -4};
    in[k].force_sent_N = {0.25 * k, 1.0, -3.3};
    in[k].buttons = static_cast<std::uint32_t>(k + 1);
  }
  const auto blob = encode_telemetry(in);
  EXPECT_EQ(kTelemetryRecordBytes, 108u);
  ASSERT_EQ(blob.size(), 3 * kTelemetryRecordBytes) << "no trailing bytes";
  // Record 1 starts at byte 108 with its t_s.
  double t1 = 0;
  std::memcpy(&t1, blob.data() + kTelemetryRecordBytes, 8);
  if constexpr (std::endian::native == std::endian::little) {
    EXPECT_EQ(t1, 0.01);
  }
  auto r = decode_telemetry(kTelemetryFormat, blob, 3);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_TRUE(r->has_force_commanded);
  EXPECT_EQ(r->samples, in);
}

TEST_F(TelemetryFormatTest, UnknownFormatAndShortBlobFailNamingTheField) {
  auto r = decode_telemetry("heritage.telemetry.v9", {}, 0);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message().find("telemetry_chunk"), std::string::npos);
  EXPECT_NE(r.error().message().find("format"), std::string::npos);
  auto s = decode_telemetry(kTelemetryFormat, std::vector<std::byte>(kTelemetryRecordBytes + 1), 1);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message().find("data"), std::string::npos);
  EXPECT_TRUE(decode_telemetry(kTelemetryFormat, {}, 0).ok());
}

}  // namespace
}  // namespace heritage::study
