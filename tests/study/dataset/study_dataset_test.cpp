// Datasets from a study database built here with the real schema (the
// store's migrations) and rows written behind the store's back, so each
// test controls every value.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "analysis/anova.hpp"
#include "study/dataset/study_dataset.hpp"
#include "study/store/migrations.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study {
namespace {

using analysis::mixed_anova;
using analysis::SsType;

class StudyDatasetTestBase : public testing::HeritageTest {
 protected:
  void exec(store::Database& db, const std::string& sql) {
    auto s = db.exec(sql);
    ASSERT_TRUE(s.ok()) << s.error().message() << "\n" << sql;
  }
  void exec(const std::filesystem::path& path, const std::string& sql) {
    auto db = store::Database::open(path, store::OpenOptions{});
    ASSERT_TRUE(db.ok()) << db.error().message();
    exec(*db, sql);
  }

  // n participants per arm, both materials; `complete` = false leaves the
  // trials running (not completed).
  std::filesystem::path make_db(int per_arm, bool complete) {
    const auto path = scratch() / "study.db";
    auto opened = store::Database::open(path, store::OpenOptions{.create = true});
    EXPECT_TRUE(opened.ok()) << opened.error().message();
    store::Database& db = *opened;
    EXPECT_TRUE(store::migrate(db).ok());
    exec(db, "BEGIN");
    // The study row every Heritage database has (analyze reads it for the provenance).
    exec(db, "INSERT INTO study VALUES (1, 'paper-replication', 'x', 1, 't', 't')");
    exec(db, R"(INSERT INTO protocol_snapshot VALUES (1, 'x', 'p.json', '{"id": "paper-replication", "design": {"between": [{"name": "mode", "levels": ["visual_only", "multimodal"]}], "within": [{"name": "material", "levels": ["ceramic", "embroidery"]}]}}', 't'))");
    int trial = 0;
    for (int i = 0; i < 2 * per_arm; ++i) {
      const std::string id = std::to_string(i + 1);
      const std::string mode = i < per_arm ? "visual_only" : "multimodal";
      exec(db, "INSERT INTO participant VALUES (" + id + ", 'P" + id + "', 'F', 25, 1, 't')");
      exec(db, "INSERT INTO allocation VALUES (" + id + ", 'F', " + id + ", 0, 2, '{\"mode\": \"" + mode +
                   "\"}', NULL, '[\"ceramic\", \"embroidery\"]', " + id + ", 't')");
      exec(db, "INSERT INTO session VALUES (" + id + ", " + id + ", 'complete', 0, 't', 't')");
      for (const std::string mat : {"ceramic", "embroidery"}) {
        ++trial;
        const std::string status = complete ? "completed" : "running";
        exec(db, "INSERT INTO trial VALUES (" + std::to_string(trial) + ", " + id + ", '" + mat + "', '" + mat + "', 0, 1, 0, '" +
                     status + "', '{}', 't', NULL)");
        const double tct = (mat == "ceramic" ? 45.0 : 88.0) - (i < per_arm ? 0.0 : (mat == "ceramic" ? 3.0 : 23.0)) + (i % 5);
        exec(db, "INSERT INTO trial_metric VALUES (" + std::to_string(trial) + ", 'tct_s', " + std::to_string(tct) + ", 's')");
        exec(db, "INSERT INTO trial_metric VALUES (" + std::to_string(trial) + ", 'error_rate_percent', " +
                     std::to_string(4.0 + (i % 3)) + ", '%')");
      }
      // A practice trial that must be ignored.
      ++trial;
      exec(db, "INSERT INTO trial VALUES (" + std::to_string(trial) + ", " + id +
                   ", 'glazing', 'ceramic', 1, 1, 1, 'completed', '{}', 't', NULL)");
      exec(db, "INSERT INTO trial_metric VALUES (" + std::to_string(trial) + ", 'tct_s', 9999, 's')");
    }
    exec(db, "COMMIT");
    return path;
  }
};

class StudyDatasetTest : public StudyDatasetTestBase {};

TEST_F(StudyDatasetTest, LoadsTheDesignAndCompletedNonPracticeTrials) {
  const auto path = make_db(5, true);
  auto data = load_study_data(path);
  ASSERT_TRUE(data.ok()) << data.error().message();
  EXPECT_EQ(data->design.protocol_id, "paper-replication");
  EXPECT_EQ(data->design.between, "mode");
  EXPECT_EQ(*data->design.within, "material");
  EXPECT_EQ(data->metrics, (std::vector<std::string>{"error_rate_percent", "tct_s"}));
  EXPECT_EQ(data->rows.size(), 10u * 2u * 2u);
  for (const auto& r : data->rows) EXPECT_LT(r.value, 1000.0);  // the practice trial is out
  auto ds = study_dataset(*data, "tct_s");
  ASSERT_TRUE(ds.ok());
  EXPECT_EQ(ds->rows(), 20u);
  // Levels come in the protocol's declared order, not alphabetically.
  EXPECT_EQ(ds->between[0].levels, (std::vector<std::string>{"visual_only", "multimodal"}));
  EXPECT_EQ(ds->within[0].levels, (std::vector<std::string>{"ceramic", "embroidery"}));
  auto t = mixed_anova(*ds, SsType::type3);
  ASSERT_TRUE(t.ok()) << t.error().message();
  EXPECT_EQ(t->effects[0].name, "mode");
  EXPECT_EQ(t->effects[2].name, "mode:material");
  EXPECT_EQ(t->n_subjects, 10u);
  auto missing = study_dataset(*data, "nasa_tlx");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().exit_code(), 2);
}

// `heritage study correct` appends to the correction table; the dataset takes
// the latest correction of a trial's metric (row key CODE/TASK/TRIAL_INDEX),
// as the exports do, and leaves other cells alone.
TEST_F(StudyDatasetTest, CorrectedMetricsEnterWithTheirLatestValue) {
  const auto path = make_db(2, true);
  auto before = load_study_data(path);
  ASSERT_TRUE(before.ok());
  EXPECT_EQ(before->corrected_values, 0);
  exec(path, "INSERT INTO correction VALUES (1, 'trial_metric', 'P1/ceramic/0', 'tct_s', '45', '50.25', 'typo', 't');"
             "INSERT INTO correction VALUES (2, 'trial_metric', 'P1/ceramic/0', 'tct_s', '50.25', '0.1', 'video', 't');"
             // A correction of another column or table must not leak into tct_s.
             "INSERT INTO correction VALUES (3, 'participant', 'P1', 'age_years', '25', '26', 'id card', 't')");
  auto after = load_study_data(path);
  ASSERT_TRUE(after.ok()) << after.error().message();
  EXPECT_EQ(after->corrected_values, 1);
  ASSERT_EQ(after->rows.size(), before->rows.size());
  for (size_t i = 0; i < after->rows.size(); ++i) {
    const auto& a = after->rows[i];
    const auto& b = before->rows[i];
    if (a.participant == "P1" && a.within_level == "ceramic" && a.metric == "tct_s") {
      EXPECT_EQ(a.value, 0.1);  // the latest, parsed exactly
      EXPECT_EQ(a.corrected_trials, 1);
    } else {
      EXPECT_EQ(a.value, b.value) << a.participant << " " << a.within_level << " " << a.metric;
      EXPECT_EQ(a.corrected_trials, 0);
    }
  }
}

TEST_F(StudyDatasetTest, ACorrectionThatIsNotANumberIsBadInput) {
  const auto path = make_db(2, true);
  exec(path, "INSERT INTO correction VALUES (1, 'trial_metric', 'P2/embroidery/0', 'tct_s', '88', '7x', 'bad', 't')");
  auto data = load_study_data(path);
  ASSERT_FALSE(data.ok());
  EXPECT_EQ(data.error().exit_code(), 2);
  EXPECT_NE(data.error().message().find("correction.new_value"), std::string::npos) << data.error().message();
}

TEST_F(StudyDatasetTest, NoCompletedTrialsGivesNoRows) {
  auto data = load_study_data(make_db(3, false));
  ASSERT_TRUE(data.ok());
  EXPECT_TRUE(data->rows.empty());
}

TEST_F(StudyDatasetTest, DatabaseIsNotModified) {
  const auto path = make_db(3, true);
  const auto before = std::filesystem::last_write_time(path);
  const auto size = std::filesystem::file_size(path);
  ASSERT_TRUE(load_study_data(path).ok());
  EXPECT_EQ(std::filesystem::last_write_time(path), before);
  EXPECT_EQ(std::filesystem::file_size(path), size);
}

TEST_F(StudyDatasetTest, MissingDatabaseIsAFailure) {
  auto data = load_study_data(scratch() / "nope.db");
  ASSERT_FALSE(data.ok());
  EXPECT_EQ(data.error().exit_code(), 1);
}

}  // namespace
}  // namespace heritage::study

namespace heritage::study {
namespace {

class AnalyzeCliTest : public StudyDatasetTestBase {};

TEST_F(AnalyzeCliTest, AnalyzeRunsTheProtocolDesign) {
  const auto db = make_db(5, true);
  auto r = testing::run_command(testing::heritage_bin().string() + " analyze --db " + db.string() + " --dv tct_s --format json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto all_json = nlohmann::json::parse(r.output);
  ASSERT_EQ(all_json["analyses"].size(), 1u);
  const auto& j = all_json["analyses"][0];
  EXPECT_EQ(j["dv"], "tct_s");
  EXPECT_EQ(j["scope"], "all");
  EXPECT_EQ(j["design"], "mixed");
  EXPECT_EQ(j["effects"][0]["effect"], "mode");
  EXPECT_EQ(j["effects"][1]["effect"], "material");
  EXPECT_EQ(j["n_subjects"], 10);
  auto all = testing::run_command(testing::heritage_bin().string() + " analyze --db " + db.string());
  ASSERT_EQ(all.exit_code, 0) << all.output;
  EXPECT_NE(all.output.find("Mixed ANOVA of tct_s"), std::string::npos);
  EXPECT_NE(all.output.find("Mixed ANOVA of error_rate_percent"), std::string::npos);
}

TEST_F(AnalyzeCliTest, AnalyzeWithoutCompletedTrialsSaysSoAndExitsOne) {
  const auto db = make_db(3, false);
  auto r = testing::run_command(testing::heritage_bin().string() + " analyze --db " + db.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no completed trials"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace heritage::study
