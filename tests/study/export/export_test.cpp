// Exports: the long CSV has one row per participant x task (x counted
// trial) with every metric and the questionnaire scores; the wide CSV one row
// per participant; JSON the whole record; SAV carries variable and value
// labels; practice and interrupted attempts are left out; the sealed part
// of the allocation never appears; each export is audited.
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/output_file.hpp"
#include "study/export/export.hpp"
#include "study/store/audit.hpp"
#include "tests/study/support/scripted_participant.hpp"
#include "tests/study/support/study_protocol_fixture.hpp"

namespace heritage::study {
namespace {

class ExportTest : public testing::HeritageTest {
 protected:
  void SetUp() override {
    auto j = testing::small_protocol_json();
    j["tasks"][0]["practice_trial"] = true;
    protocol_ = testing::load_or_die(testing::write_protocol(scratch() / "p", j));
    db_path_ = scratch() / "s.db";
    ASSERT_TRUE(testing::create_test_study(db_path_, protocol_).ok());
    auto db = store::open_study(db_path_);
    ASSERT_TRUE(db.ok());
    db_.emplace(std::move(*db));
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(testing::run_participant(*db_, protocol_, i, {}).ok());
    // A fourth participant withdraws after one trial, with a comma and quotes in the reason.
    auto s = Session::enroll(*db_, protocol_, {'F', 30, false, std::nullopt}, {common::virtual_utc(5), "test", seeded_code_source(9)});
    ASSERT_TRUE(s.ok());
    auto t = s->begin_trial(common::virtual_utc(6));
    ASSERT_TRUE(t.ok());
    ASSERT_TRUE(s->end_trial(*t, {{"tct_s", 12.5, "s"}}, common::virtual_utc(7)).ok());
    ASSERT_TRUE(s->withdraw("said \"no more\", left", common::virtual_utc(8)).ok());
  }
  static std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }
  Protocol protocol_;
  std::filesystem::path db_path_;
  std::optional<store::Database> db_;
};

TEST_F(ExportTest, LongCsvHasOneRowPerParticipantTaskAndCountedTrial) {
  auto data = load_export_data(*db_);
  ASSERT_TRUE(data.ok()) << data.error().message();
  ASSERT_EQ(data->participants.size(), 4u);
  const ExportTable t = long_table(*data);
  // 3 complete participants x (2 + 2 counted trials), plus the withdrawn one: 1 trial row + 1 empty task row.
  EXPECT_EQ(t.rows.size(), 3u * 4u + 2u);
  const std::string csv = to_csv(t);
  const auto ls = lines(csv);
  EXPECT_EQ(ls.size(), t.rows.size() + 1);
  EXPECT_EQ(ls[0].rfind("participant,gender,age_years,stratum,mode,sub_arm,session_state,withdrawal_reason,analysable,task,material,"
                        "task_position,trial_index,shader_override,error_rate_percent,tct_s,uniformity_percent,tlx_mental,", 0),
            0u)
      << ls[0];
  EXPECT_NE(csv.find("\"said \"\"no more\"\", left\""), std::string::npos);
  // Practice trials (glazing has one) are not exported: trial indices are 1 and 2 for glazing.
  for (const auto& p : data->participants)
    for (const auto& task : p.tasks)
      for (const auto& trial : task.trials) {
        if (task.task_id == "glazing") {
          EXPECT_GE(trial.trial_index, 1);
        }
      }
  // The TLX 0-10 scale is the 0-100 score over 10.
  const auto& task = data->participants[0].tasks[0];
  EXPECT_DOUBLE_EQ(task.nasa_tlx.at("raw_0_100"), score_tlx(testing::scripted_tlx(1, data->participants[0].code, task.task_id)).raw_0_100);
}

TEST_F(ExportTest, WideCsvHasOneRowPerParticipant) {
  auto data = load_export_data(*db_);
  ASSERT_TRUE(data.ok());
  const ExportTable t = wide_table(*data);
  EXPECT_EQ(t.rows.size(), 4u);
  std::set<std::string> names;
  for (const auto& c : t.columns) EXPECT_TRUE(names.insert(c.name).second) << "duplicate column " << c.name;
  EXPECT_TRUE(names.count("glazing_t2_tct_s"));
  EXPECT_TRUE(names.count("embroidery_tlx_weighted_0_10"));
  EXPECT_TRUE(names.count("embroidery_realism"));
}

TEST_F(ExportTest, OnlyRevealedAllocationsAppear) {
  auto data = load_export_data(*db_);
  ASSERT_TRUE(data.ok());
  const std::string json = to_json(*data);
  const auto j = nlohmann::json::parse(json);
  EXPECT_EQ(j["participants"].size(), 4u);
  EXPECT_EQ(j["participants"][3]["withdrawal_reason"], "said \"no more\", left");
  EXPECT_FALSE(j["participants"][3]["analysable"].get<bool>());
  EXPECT_TRUE(j["participants"][0]["analysable"].get<bool>());
  // The sealed table has 30 rows per stratum; only the 4 revealed ones leave.
  EXPECT_EQ(json.find("\"slot\": 5,"), std::string::npos);
}

TEST_F(ExportTest, SavHasVariableAndValueLabels) {
  auto data = load_export_data(*db_);
  ASSERT_TRUE(data.ok());
  auto sav = to_sav(long_table(*data), data->title);
  ASSERT_TRUE(sav.ok()) << sav.error().message();
  EXPECT_EQ(sav->substr(0, 4), "$FL2");
  for (const char* s : {"Participant code", "tct_s [s]", "NASA-TLX raw score (0-10)", "visual_only", "multimodal",
                        "blinn_phong_ablation", "Realism (7-point Likert, 1-7)"})
    EXPECT_NE(sav->find(s), std::string::npos) << s;
  // Deterministic bytes for the same data.
  EXPECT_EQ(*sav, *to_sav(long_table(*data), data->title));
}

TEST_F(ExportTest, WritingAnExportIsAtomicAndAudited) {
  const auto out = scratch() / "out.csv";
  auto bytes = export_study(*db_, ExportFormat::csv, {out, scratch() / "out.provenance.json", common::virtual_utc(100), "test"});
  ASSERT_TRUE(bytes.ok()) << bytes.error().message();
  std::ifstream in(out, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), *bytes);
  auto q = db_->prepare("SELECT details_json FROM audit_log WHERE action = 'export'");
  ASSERT_TRUE(q.ok());
  ASSERT_TRUE(*q->step());
  const auto details = nlohmann::json::parse(q->column_text(0));
  EXPECT_EQ(details["sha256"], store::sha256_hex(*bytes));
  EXPECT_EQ(details["format"], "csv");
  for (auto f : {ExportFormat::csv_wide, ExportFormat::json, ExportFormat::sav})
    EXPECT_TRUE(export_study(*db_, f, {scratch() / ("out." + std::string(to_string(f))), scratch() / ("out." + std::string(to_string(f)) + ".provenance.json"), common::virtual_utc(101), "test"}).ok());
  EXPECT_FALSE(export_study(*db_, ExportFormat::csv, {scratch() / "missing" / "x.csv", scratch() / "x.provenance.json", common::virtual_utc(102), "test"}).ok());
  EXPECT_FALSE(parse_export_format("xlsx").ok());
  auto v = store::verify_audit(*db_);
  ASSERT_TRUE(v.ok());
  EXPECT_TRUE(v->ok());
}

// Issue 15 item 5: an export writes exactly the two files it is given, and a
// bad target (no provenance file, the same file twice, an existing file)
// writes nothing at all.
TEST_F(ExportTest, WritesOnlyTheTwoNamedFilesAndNothingOnBadTarget) {
  const auto dir = scratch() / "only";
  std::filesystem::create_directories(dir);
  auto files = [&] {
    std::set<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
  };
  auto audit_rows = [&] {
    auto q = db_->prepare("SELECT count(*) FROM audit_log WHERE action = 'export'");
    return q.ok() && *q->step() ? q->column_int(0) : -1;
  };
  auto no_provenance = export_study(*db_, ExportFormat::csv, {dir / "a.csv", {}, common::virtual_utc(1), "test"});
  ASSERT_FALSE(no_provenance.ok());
  EXPECT_EQ(no_provenance.error().exit_code(), 2);
  EXPECT_EQ(no_provenance.error().file, "--provenance");
  auto same = export_study(*db_, ExportFormat::csv, {dir / "a.csv", dir / "." / "a.csv", common::virtual_utc(1), "test"});
  ASSERT_FALSE(same.ok());
  EXPECT_EQ(same.error().exit_code(), 2);
  EXPECT_TRUE(files().empty());
  EXPECT_EQ(audit_rows(), 0);

  ASSERT_TRUE(export_study(*db_, ExportFormat::json, {dir / "a.json", dir / "p.json", common::virtual_utc(2), "test"}).ok());
  EXPECT_EQ(files(), (std::set<std::string>{"a.json", "p.json"}));
  std::ifstream in(dir / "p.json");
  const auto provenance = nlohmann::json::parse(in);
  EXPECT_EQ(provenance["export"]["file"], "a.json");
  EXPECT_TRUE(provenance["provenance"].contains("chain_head"));

  // An existing provenance file is not replaced, and the new data file is not written either.
  const auto before = files();
  auto clash = export_study(*db_, ExportFormat::csv, {dir / "b.csv", dir / "p.json", common::virtual_utc(3), "test"});
  ASSERT_FALSE(clash.ok());
  EXPECT_EQ(clash.error().exit_code(), 2);
  EXPECT_EQ(files(), before);
  EXPECT_EQ(audit_rows(), 1);
  // With replace_existing both are rewritten.
  EXPECT_TRUE(export_study(*db_, ExportFormat::csv, {dir / "b.csv", dir / "p.json", common::virtual_utc(4), "test", true}).ok());
  EXPECT_EQ(files(), (std::set<std::string>{"a.json", "b.csv", "p.json"}));
}

// When the provenance cannot be moved into place (here a non-empty folder is
// in its way, after the target was checked), the data file already moved is
// removed again: no file, no temporary and no audit row is left.
TEST_F(ExportTest, AFailedCommitLeavesNoFileBehind) {
  const auto dir = scratch() / "fail";
  std::filesystem::create_directories(dir / "p.json" / "inside");
  const ExportTarget target{dir / "a.csv", dir / "p.json", common::virtual_utc(1), "test"};
  ASSERT_TRUE(common::write_temporary(common::temporary_sibling(target.out), "x,y\n", target.out).ok());
  auto c = commit_export(*db_, target, "csv", store::sha256_hex("x,y\n"), 4, {{"format", "csv"}});
  ASSERT_FALSE(c.ok());
  std::set<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(dir)) left.insert(e.path().filename().string());
  EXPECT_EQ(left, (std::set<std::string>{"p.json"}));
  auto q = db_->prepare("SELECT count(*) FROM audit_log WHERE action = 'export'");
  ASSERT_TRUE(q.ok());
  ASSERT_TRUE(*q->step());
  EXPECT_EQ(q->column_int(0), 0);
}

}  // namespace
}  // namespace heritage::study
