// The telemetry-csv export: one row per stored sample of a simulated study
// (its row count is the stored sample count), v1 chunks' rows with an empty
// commanded force, the dropped-sample counts, an audit row with the file's
// SHA-256, and no file replaced. And the trial trace the plots draw.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "study/export/telemetry_export.hpp"
#include "study/export/trial_trace.hpp"
#include "study/logger/telemetry.hpp"
#include "study/store/audit.hpp"
#include "study/store/recordings.hpp"
#include "study/store/study_store.hpp"
#include "tests/study/support/simulated_pilot.hpp"

namespace heritage::study {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

class TelemetryExportTest : public testing::HeritageTest {
 protected:
  void SetUp() override {
    db_path_ = scratch() / "s.db";
    ASSERT_NO_FATAL_FAILURE(testing::simulate_pilot(db_path_, 2, 5, log()));
    auto db = store::open_study(db_path_);
    ASSERT_TRUE(db.ok());
    db_.emplace(std::move(*db));
  }
  std::int64_t scalar(const std::string& sql) {
    auto q = db_->prepare(sql);
    EXPECT_TRUE(q.ok());
    std::int64_t v = -1;
    EXPECT_TRUE(store::read_one_row(*q, [&](store::Statement& r) { v = r.column_int(0); }).ok());
    return v;
  }
  std::filesystem::path db_path_;
  std::optional<store::Database> db_;
};

TEST_F(TelemetryExportTest, OneRowPerStoredSampleWithV1ChunksReadable) {
  // A chunk in the v1 layout (2 samples, 8 zero bytes each at the end) with 3 dropped samples before it.
  auto trials = store::telemetry_trials(*db_);
  ASSERT_TRUE(trials.ok());
  ASSERT_EQ(trials->size(), 4u) << "2 participants x 2 tasks";
  const auto& first = trials->front();
  std::vector<std::byte> v1(2 * (kTelemetryV1RecordBytes + kTelemetryV1PaddingBytes), std::byte{0});
  auto next = store::next_telemetry_chunk_index(*db_, first.trial_id);
  ASSERT_TRUE(next.ok());
  ASSERT_TRUE(store::insert_telemetry_chunk(*db_, {first.trial_id, *next, 1e3, 100, 2, 3, kTelemetryFormatV1, v1}).ok());

  const std::int64_t stored = scalar("SELECT sum(sample_count) FROM telemetry_chunk");
  EXPECT_GT(stored, 1000);
  const auto out = scratch() / "telemetry.csv";
  auto summary = export_telemetry_csv(*db_, {out, scratch() / "telemetry.provenance.json", "2026-01-01T00:00:00Z", "test"});
  ASSERT_TRUE(summary.ok()) << summary.error().message();
  EXPECT_EQ(summary->rows, stored);
  EXPECT_EQ(summary->trials, 4);

  std::ifstream in(out, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(summary->bytes, text.size());
  EXPECT_EQ(summary->sha256, store::sha256_hex(text));
  std::istringstream lines(text);
  std::string header;
  std::getline(lines, header);
  const auto cols = split(header);
  std::map<std::string, std::size_t> at;
  for (std::size_t i = 0; i < cols.size(); ++i) at[cols[i]] = i;
  for (const char* c : {"participant", "task", "trial_index", "t_s", "position_x_m", "force_commanded_y_N", "force_sent_y_N",
                        "chunk_dropped_samples", "trial_dropped_samples"})
    EXPECT_TRUE(at.count(c)) << c;
  std::int64_t rows = 0, v1_rows = 0, commanded_nonzero = 0;
  for (std::string line; std::getline(lines, line);) {
    const auto cells = split(line);
    ASSERT_EQ(cells.size(), cols.size()) << line;
    ++rows;
    if (cells[at["force_commanded_x_N"]].empty()) {
      ++v1_rows;
      EXPECT_EQ(cells[at["participant"]], first.participant_code);
      EXPECT_EQ(cells[at["chunk_dropped_samples"]], "3");
      EXPECT_EQ(cells[at["trial_dropped_samples"]], "3");
      EXPECT_EQ(cells[at["force_sent_x_N"]], "0");
    } else if (cells[at["force_commanded_y_N"]] != "0") {
      ++commanded_nonzero;
    }
  }
  EXPECT_EQ(rows, stored) << "one row per stored sample";
  EXPECT_EQ(v1_rows, 2);
  EXPECT_GT(commanded_nonzero, 0) << "v2 chunks carry the commanded force";
  EXPECT_EQ(scalar("SELECT count(*) FROM audit_log WHERE action = 'export' AND details_json LIKE '%telemetry-csv%'"), 1);

  // An existing file is bad input and stays as it was.
  auto again = export_telemetry_csv(*db_, {out, scratch() / "again.provenance.json", "2026-01-01T00:00:01Z", "test"});
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error().exit_code(), 2);
  EXPECT_EQ(std::filesystem::file_size(out), text.size());
}

TEST_F(TelemetryExportTest, TrialTraceHasPuncturePhasesInOrderAndAReplayedGlazeMap) {
  auto trials = store::telemetry_trials(*db_);
  ASSERT_TRUE(trials.ok());
  const std::string code = trials->front().participant_code;
  auto embroidery = load_trial_trace(*db_, code, "embroidery", std::nullopt);
  ASSERT_TRUE(embroidery.ok()) << embroidery.error().message();
  ASSERT_TRUE(embroidery->hoop.has_value());
  ASSERT_FALSE(embroidery->punctures.empty());
  EXPECT_EQ(static_cast<std::int64_t>(embroidery->telemetry.samples.size()), embroidery->trial.sample_count);
  for (const auto& p : embroidery->punctures) {
    EXPECT_LE(p.deformation_s, p.yield_s);
    EXPECT_LE(p.yield_s, p.friction_s);
    EXPECT_LE(p.friction_s, p.exit_s);
    if (!p.reentry) {
      EXPECT_LT(p.deformation_s, p.yield_s) << "a first puncture presses the fabric first";
    }
  }
  auto glazing = load_trial_trace(*db_, code, "glazing", std::nullopt);
  ASSERT_TRUE(glazing.ok()) << glazing.error().message();
  ASSERT_TRUE(glazing->glaze.has_value());
  const auto& g = *glazing->glaze;
  EXPECT_EQ(g.thickness_m.size(), static_cast<std::size_t>(g.width * g.height));
  ASSERT_TRUE(g.stored_cv.has_value());
  // The replay from 100 Hz telemetry approximates the session's map.
  EXPECT_NEAR(g.replay_cv, *g.stored_cv, 0.25 * *g.stored_cv + 0.01);

  auto none = load_trial_trace(*db_, "P-NOPE-NOPE", "glazing", std::nullopt);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().exit_code(), 2);
}

}  // namespace
}  // namespace heritage::study
