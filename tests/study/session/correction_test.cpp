// Corrections append, never overwrite: a corrected metric, TLX item or
// participant field leaves the original row alone, is audited, chains old
// value to new, and the exports show the corrected value and say so. Bad
// corrections (unknown table, row, column; values their scale refuses; no
// reason) are refused naming the flag, with nothing written. verify finds an
// edited or deleted correction and an overwritten original.

#include "study/export/export.hpp"
#include "study/session/correction.hpp"
#include "study/store/audit.hpp"
#include "tests/study/support/scripted_participant.hpp"
#include "tests/study/support/study_protocol_fixture.hpp"

namespace heritage::study {
namespace {

class CorrectionTest : public testing::HeritageTest {
 protected:
  void SetUp() override {
    protocol_ = testing::load_or_die(testing::write_protocol(scratch() / "p", testing::small_protocol_json()));
    db_path_ = scratch() / "s.db";
    ASSERT_TRUE(testing::create_test_study(db_path_, protocol_).ok());
    auto db = store::open_study(db_path_);
    ASSERT_TRUE(db.ok());
    db_.emplace(std::move(*db));
    for (int i = 0; i < 2; ++i) ASSERT_TRUE(testing::run_participant(*db_, protocol_, i, {}).ok());
    auto codes = enrolled_codes(*db_);
    ASSERT_TRUE(codes.ok());
    code_ = codes->front();
  }
  std::int64_t count(const std::string& sql) {
    auto q = db_->prepare(sql);
    EXPECT_TRUE(q.ok());
    auto r = q->step();
    EXPECT_TRUE(r.ok() && *r) << sql;
    return q->column_int(0);
  }
  double real(const std::string& sql) {
    auto q = db_->prepare(sql);
    EXPECT_TRUE(q.ok());
    auto r = q->step();
    EXPECT_TRUE(r.ok() && *r) << sql;
    return q->column_double(0);
  }
  common::Result<std::vector<CorrectionRecord>> correct(const std::string& table, const std::string& row,
                                                std::vector<std::pair<std::string, std::string>> values,
                                                const std::string& reason = "transcription error on the paper form") {
    return append_correction(*db_, {table, row, std::move(values), reason}, common::virtual_utc(1e6 + ++clock_), "test");
  }
  void expect_verified() {
    auto a = store::verify_audit(*db_);
    ASSERT_TRUE(a.ok());
    EXPECT_TRUE(a->ok()) << a->problem;
    auto c = verify_corrections(*db_);
    ASSERT_TRUE(c.ok()) << c.error().message();
    EXPECT_TRUE(c->ok()) << *c->first_bad_id << ": " << c->problem;
  }
  void raw_sql(const std::string& sql) { heritage::testing::raw_sql(db_path_, sql); }
  std::string metric_sql(const std::string& column, const std::string& task, int index) {
    return "SELECT m." + column + " FROM trial_metric m JOIN trial t ON t.id = m.trial_id JOIN session s ON s.id = t.session_id "
           "JOIN participant p ON p.id = s.participant_id WHERE p.code = '" + code_ + "' AND t.task = '" + task +
           "' AND t.trial_index = " + std::to_string(index) + " AND t.status = 'completed' AND m.name = 'tct_s'";
  }
  const ExportTask& task_of(const ExportParticipant& p, const std::string& id) {
    for (const auto& t : p.tasks)
      if (t.task_id == id) return t;
    ADD_FAILURE() << "no task " << id;
    return p.tasks.front();
  }

  Protocol protocol_;
  std::filesystem::path db_path_;
  std::optional<store::Database> db_;
  std::string code_;
  int clock_ = 0;
};

TEST_F(CorrectionTest, AMetricCorrectionAppendsChainsAndShowsInEveryExport) {
  const double original = real(metric_sql("value", "embroidery", 1));
  const std::string row = trial_row_key(code_, "embroidery", 1);
  auto first = correct("trial_metric", row, {{"tct_s", "52.50"}}, "stopwatch misread; it's \"52.5\", not the logged value");
  ASSERT_TRUE(first.ok()) << first.error().message();
  ASSERT_EQ(first->size(), 1u);
  EXPECT_EQ((*first)[0].old_value, correction_number_text(original));
  EXPECT_EQ((*first)[0].new_value, "52.5");  // normalised
  auto second = correct("trial_metric", row, {{"tct_s", "51"}}, "second look at the video");
  ASSERT_TRUE(second.ok()) << second.error().message();
  EXPECT_EQ((*second)[0].old_value, "52.5");
  EXPECT_EQ(real(metric_sql("value", "embroidery", 1)), original);  // never overwritten
  EXPECT_EQ(count("SELECT count(*) FROM correction"), 2);
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE action = 'correction'"), 2);
  expect_verified();

  auto data = load_export_data(*db_);
  ASSERT_TRUE(data.ok()) << data.error().message();
  EXPECT_EQ(data->corrected_cells, 1);
  const auto& p = data->participants[0];
  ASSERT_EQ(p.code, code_);
  const auto& task = task_of(p, "embroidery");
  ASSERT_EQ(task.trials.size(), 2u);
  EXPECT_EQ(task.trials[1].metrics.at("tct_s").first, 51.0);
  EXPECT_EQ(task.trials[1].corrected, std::set<std::string>{"tct_s"});
  EXPECT_TRUE(task.trials[0].corrected.empty());
  EXPECT_NE(task.trials[0].metrics.at("tct_s").first, 51.0);

  // Long CSV: the value and the `corrected` column of exactly that row.
  const ExportTable t = long_table(*data);
  ASSERT_EQ(t.columns.back().name, "corrected");
  size_t tct = 0, trial_index = 0, task_col = 0;
  for (size_t i = 0; i < t.columns.size(); ++i) {
    if (t.columns[i].name == "tct_s") tct = i;
    if (t.columns[i].name == "trial_index") trial_index = i;
    if (t.columns[i].name == "task") task_col = i;
  }
  int flagged = 0;
  for (const auto& r : t.rows) {
    const auto& mark = std::get<std::string>(r.back());
    if (mark.empty()) continue;
    ++flagged;
    EXPECT_EQ(mark, "tct_s");
    EXPECT_EQ(std::get<std::string>(r[0]), code_);
    EXPECT_EQ(std::get<std::string>(r[task_col]), "embroidery");
    EXPECT_EQ(std::get<double>(r[trial_index]), 1.0);
    EXPECT_EQ(std::get<double>(r[tct]), 51.0);
  }
  EXPECT_EQ(flagged, 1);
  // Wide CSV names the wide column.
  const ExportTable w = wide_table(*data);
  ASSERT_EQ(w.columns.back().name, "corrected");
  EXPECT_EQ(std::get<std::string>(w.rows[0].back()), "embroidery_t2_tct_s");
  EXPECT_EQ(std::get<std::string>(w.rows[1].back()), "");
  // JSON keeps the whole history with the original.
  const auto j = nlohmann::json::parse(to_json(*data));
  const auto& history = j["participants"][0]["corrections"];
  ASSERT_EQ(history.size(), 2u);
  EXPECT_EQ(history[0]["old_value"], correction_number_text(original));
  EXPECT_EQ(history[0]["reason"], "stopwatch misread; it's \"52.5\", not the logged value");
  EXPECT_EQ(history[1]["new_value"], "51");
  EXPECT_TRUE(j["participants"][1]["corrections"].empty());
  // The export's audit row counts the corrected cells.
  ASSERT_TRUE(export_study(*db_, ExportFormat::csv, {scratch() / "out.csv", scratch() / "out.provenance.json", common::virtual_utc(2e6), "test"}).ok());
  auto q = db_->prepare("SELECT details_json FROM audit_log WHERE action = 'export'");
  ASSERT_TRUE(q.ok() && *q->step());
  EXPECT_EQ(nlohmann::json::parse(q->column_text(0))["corrected_cells"], 1);
  expect_verified();
}

TEST_F(CorrectionTest, ATlxRatingCorrectionRecomputesTheScores) {
  const std::string row = questionnaire_row_key(code_, "glazing", "nasa_tlx");
  auto before = load_export_data(*db_);
  ASSERT_TRUE(before.ok());
  TlxResponse r;
  const auto& stored = task_of(before->participants[0], "glazing").nasa_tlx;
  std::array<int, kTlxDimensions> weights{};
  for (size_t i = 0; i < kTlxDimensions; ++i) {
    r.ratings[i] = stored.at(std::string(kTlxNames[i]));
    weights[i] = static_cast<int>(stored.at("weight_" + std::string(kTlxNames[i])));
  }
  r.weights = weights;
  const double new_mental = r.ratings[0] == 35 ? 40 : 35;
  r.ratings[0] = new_mental;
  const TlxScores expected = score_tlx(r);

  auto c = correct("questionnaire_response", row, {{"mental", correction_number_text(new_mental)}});
  ASSERT_TRUE(c.ok()) << c.error().message();
  ASSERT_EQ(c->size(), 3u);  // the rating, then both recomputed scores
  EXPECT_EQ((*c)[1].column, "raw_0_100");
  EXPECT_EQ((*c)[2].column, "weighted_0_100");
  EXPECT_NE((*c)[1].reason.find("recomputed from the corrected mental"), std::string::npos);
  auto data = load_export_data(*db_);
  ASSERT_TRUE(data.ok());
  const auto& t = task_of(data->participants[0], "glazing");
  EXPECT_EQ(t.nasa_tlx.at("mental"), new_mental);
  EXPECT_DOUBLE_EQ(t.nasa_tlx.at("raw_0_100"), expected.raw_0_100);
  EXPECT_DOUBLE_EQ(t.nasa_tlx.at("weighted_0_100"), *expected.weighted_0_100);
  const ExportTable table = long_table(*data);
  size_t task_col = 0;
  for (size_t i = 0; i < table.columns.size(); ++i)
    if (table.columns[i].name == "task") task_col = i;
  int glazing_rows = 0;
  for (const auto& r : table.rows) {
    const bool mine = std::get<std::string>(r[0]) == code_ && std::get<std::string>(r[task_col]) == "glazing";
    EXPECT_EQ(std::get<std::string>(r.back()), mine ? "tlx_mental;tlx_raw;tlx_weighted;tlx_raw_0_10;tlx_weighted_0_10" : "");
    glazing_rows += mine;
  }
  EXPECT_EQ(glazing_rows, 2);  // the task's scores stand on each of its trial rows
  // The derived scores are not corrected directly.
  auto derived = correct("questionnaire_response", row, {{"raw_0_100", "50"}});
  ASSERT_FALSE(derived.ok());
  EXPECT_EQ(derived.error().field, "--column");
  // Weights move together: one weight alone breaks the sum of 15 and is refused; two are accepted.
  int from = -1, to = -1;
  for (int i = 0; i < kTlxDimensions; ++i) {
    if (weights[static_cast<size_t>(i)] > 0 && from < 0) from = i;
  }
  for (int i = 0; i < kTlxDimensions; ++i)
    if (i != from && weights[static_cast<size_t>(i)] < 5 && to < 0) to = i;
  ASSERT_GE(from, 0);
  ASSERT_GE(to, 0);
  const std::string wf = "weight_" + std::string(kTlxNames[static_cast<size_t>(from)]);
  const std::string wt = "weight_" + std::string(kTlxNames[static_cast<size_t>(to)]);
  const std::string vf = std::to_string(weights[static_cast<size_t>(from)] - 1), vt = std::to_string(weights[static_cast<size_t>(to)] + 1);
  auto alone = correct("questionnaire_response", row, {{wf, vf}});
  ASSERT_FALSE(alone.ok());
  EXPECT_EQ(alone.error().field, "--value");
  EXPECT_NE(alone.error().reason.find("15"), std::string::npos) << alone.error().reason;
  auto together = correct("questionnaire_response", row, {{wf, vf}, {wt, vt}});
  // A tally must also be one that 15 pairwise choices can produce; if this one is not, the refusal says so.
  if (!together.ok()) {
    EXPECT_EQ(together.error().field, "--value") << together.error().message();
  } else {
    EXPECT_GE(together->size(), 2u);
  }
  // Realism: 1..7, whole numbers.
  const std::string realism = questionnaire_row_key(code_, "glazing", "realism_likert7");
  EXPECT_FALSE(correct("questionnaire_response", realism, {{"realism", "8"}}).ok());
  EXPECT_FALSE(correct("questionnaire_response", realism, {{"realism", "3.5"}}).ok());
  const int stored_realism = static_cast<int>(*task_of(data->participants[0], "glazing").realism);
  EXPECT_TRUE(correct("questionnaire_response", realism, {{"realism", std::to_string(stored_realism % 7 + 1)}}).ok());
  expect_verified();
}

TEST_F(CorrectionTest, AParticipantCorrectionKeepsTheAllocationStratum) {
  auto before = load_export_data(*db_);
  ASSERT_TRUE(before.ok());
  const auto& p0 = before->participants[0];
  const char new_gender = p0.gender == 'X' ? 'F' : 'X';
  auto c = correct("participant", code_, {{"gender", std::string(1, new_gender)}, {"age_years", "41"}}, "self-report entered wrongly");
  ASSERT_TRUE(c.ok()) << c.error().message();
  auto data = load_export_data(*db_);
  ASSERT_TRUE(data.ok());
  EXPECT_EQ(data->participants[0].gender, new_gender);
  EXPECT_EQ(data->participants[0].age_years, 41);
  EXPECT_EQ(data->participants[0].allocation.stratum, p0.allocation.stratum);
  EXPECT_EQ(data->participants[0].corrected, (std::set<std::string>{"age_years", "gender"}));
  EXPECT_EQ(std::get<std::string>(long_table(*data).rows[0].back()).rfind("gender;age_years", 0), 0u);
  EXPECT_EQ(count("SELECT count(*) FROM participant WHERE code = '" + code_ + "' AND gender = '" + std::string(1, p0.gender) + "'"), 1);
  expect_verified();
}

TEST_F(CorrectionTest, BadCorrectionsAreRefusedNamingTheFlagAndWriteNothing) {
  const std::string row = trial_row_key(code_, "embroidery", 0);
  const std::int64_t audit_rows = count("SELECT count(*) FROM audit_log");
  struct Case {
    std::string table, row;
    std::vector<std::pair<std::string, std::string>> values;
    std::string reason, field;
  };
  const std::string why = "a reason";
  const std::vector<Case> cases = {
      {"trial", row, {{"status", "completed"}}, why, "--table"},
      {"allocation", "1", {{"arm", "{}"}}, why, "--table"},
      {"trial_metric", "P-NONE-0000/embroidery/0", {{"tct_s", "1"}}, why, "--row"},
      {"trial_metric", code_ + "/embroidery/7", {{"tct_s", "1"}}, why, "--row"},
      {"trial_metric", code_ + "/knitting/0", {{"tct_s", "1"}}, why, "--row"},
      {"trial_metric", code_ + "/embroidery/first", {{"tct_s", "1"}}, why, "--row"},
      {"trial_metric", code_, {{"tct_s", "1"}}, why, "--row"},
      {"trial_metric", "x' OR '1'='1/embroidery/0", {{"tct_s", "1"}}, why, "--row"},
      {"trial_metric", row, {{"tct", "1"}}, why, "--column"},
      {"trial_metric", row, {{"tct_s", "1"}, {"tct_s", "2"}}, why, "--column"},
      {"trial_metric", row, {}, why, "--column"},
      {"trial_metric", row, {{"tct_s", "nan"}}, why, "--value"},
      {"trial_metric", row, {{"tct_s", "inf"}}, why, "--value"},
      {"trial_metric", row, {{"tct_s", "1e400"}}, why, "--value"},
      {"trial_metric", row, {{"tct_s", "12 s"}}, why, "--value"},
      {"trial_metric", row, {{"tct_s", ""}}, why, "--value"},
      {"trial_metric", row, {{"tct_s", "12"}}, "", "--reason"},
      {"trial_metric", row, {{"tct_s", "12"}}, std::string(2001, 'r'), "--reason"},
      {"questionnaire_response", code_ + "/glazing/sus", {{"mental", "50"}}, why, "--row"},
      {"questionnaire_response", code_ + "/glazing/nasa_tlx", {{"mental", "33"}}, why, "--value"},
      {"questionnaire_response", code_ + "/glazing/nasa_tlx", {{"mental", "105"}}, why, "--value"},
      {"questionnaire_response", code_ + "/glazing/nasa_tlx", {{"weight_mental", "2.5"}}, why, "--value"},
      {"participant", code_, {{"gender", "Q"}}, why, "--value"},
      {"participant", code_, {{"age_years", "200"}}, why, "--value"},
      {"participant", code_, {{"age_years", "30.5"}}, why, "--value"},
      {"participant", code_, {{"code", "P-1"}}, why, "--column"},
  };
  for (const auto& c : cases) {
    auto r = append_correction(*db_, {c.table, c.row, c.values, c.reason}, common::virtual_utc(5e6), "test");
    ASSERT_FALSE(r.ok()) << c.table << " " << c.row;
    EXPECT_EQ(r.error().kind, common::ErrorKind::bad_input) << r.error().message();
    EXPECT_EQ(r.error().field, c.field) << r.error().message();
    EXPECT_EQ(r.error().file, db_path_.string());
    EXPECT_EQ(r.error().message().find('\n'), std::string::npos);
  }
  // Equal to the current value: nothing to correct.
  auto same = correct("trial_metric", row, {{"tct_s", correction_number_text(real(metric_sql("value", "embroidery", 0)))}});
  ASSERT_FALSE(same.ok());
  EXPECT_EQ(same.error().field, "--value");
  EXPECT_EQ(count("SELECT count(*) FROM correction"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM audit_log"), audit_rows);
  expect_verified();
}

TEST_F(CorrectionTest, VerifyFindsEditedDeletedAndOverwrittenCells) {
  const std::string row = trial_row_key(code_, "glazing", 0);
  ASSERT_TRUE(correct("trial_metric", row, {{"tct_s", "61.25"}}).ok());
  ASSERT_TRUE(correct("participant", code_, {{"age_years", "44"}}).ok());
  expect_verified();
  auto check = [&](const std::string& expect) {
    auto v = verify_corrections(*db_);
    ASSERT_TRUE(v.ok());
    ASSERT_FALSE(v->ok()) << expect;
    EXPECT_NE(v->problem.find(expect), std::string::npos) << v->problem;
  };
  // An edited correction row.
  raw_sql("UPDATE correction SET new_value = '60' WHERE id = 1");
  check("new_value differs from the audited value");
  raw_sql("UPDATE correction SET new_value = '61.25' WHERE id = 1");
  expect_verified();
  // The original overwritten in place (what a correction must never do).
  raw_sql("UPDATE trial_metric SET value = value + 1 WHERE name = 'tct_s' AND trial_id = (SELECT t.id FROM trial t JOIN session s ON "
          "s.id = t.session_id JOIN participant p ON p.id = s.participant_id WHERE p.code = '" + code_ +
          "' AND t.task = 'glazing' AND t.trial_index = 0 AND t.status = 'completed')");
  check("is not the cell's value before it");
  raw_sql("UPDATE trial_metric SET value = value - 1 WHERE name = 'tct_s' AND trial_id = (SELECT t.id FROM trial t JOIN session s ON "
          "s.id = t.session_id JOIN participant p ON p.id = s.participant_id WHERE p.code = '" + code_ +
          "' AND t.task = 'glazing' AND t.trial_index = 0 AND t.status = 'completed')");
  // A deleted correction, and one slipped in without an audit row.
  raw_sql("DELETE FROM correction WHERE id = 2");
  check("missing from the correction table");
  raw_sql("INSERT INTO correction (id, table_name, row_key, column_name, old_value, new_value, reason, at_utc) "
          "SELECT 2, table_name, row_key, column_name, old_value, new_value, reason, at_utc FROM correction WHERE id = 1");
  check("differs from the audited value");
}

}  // namespace
}  // namespace heritage::study
