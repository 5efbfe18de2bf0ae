// `heritage study enroll|status|withdraw|verify|export` end to end through the
// real executable: output, exit codes, one-line errors, tamper detection and
// the refusal of a database from a newer schema.

#include <fstream>
#include <regex>

#include "study/session/session.hpp"
#include "tests/study/support/study_protocol_fixture.hpp"

namespace heritage {
namespace {

class CliStudyTest : public testing::HeritageTest {
 protected:
  void SetUp() override {
    protocol_path_ = testing::write_protocol(scratch() / "p", testing::small_protocol_json());
    db_ = (scratch() / "s.db").string();
    auto r = run("study init --protocol " + protocol_path_.string() + " --db " + db_);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(std::regex_search(r.output, std::regex("sealed allocation sequence: [0-9]+ slots in 3 strata \\(F [0-9]+, M [0-9]+, X [0-9]+\\)"))) << r.output;
  }
  testing::CommandResult run(const std::string& args) { return testing::run_command(testing::heritage_bin().string() + " " + args); }
  std::string enroll(const std::string& gender, int age) {
    auto r = run("study enroll --db " + db_ + " --gender " + gender + " --age " + std::to_string(age));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    std::smatch m;
    EXPECT_TRUE(std::regex_search(r.output, m, std::regex("participant (P-[0-9A-Z]{4}-[0-9A-Z]{4})"))) << r.output;
    EXPECT_NE(r.output.find("arm: mode="), std::string::npos) << r.output;
    return m.size() > 1 ? m[1].str() : std::string();
  }
  // Enrolls through the API (no process start), for tests about other commands.
  std::string api_enroll(char gender) {
    auto db = study::store::open_study(db_);
    EXPECT_TRUE(db.ok());
    auto protocol = study::study_protocol(*db);
    EXPECT_TRUE(protocol.ok()) << protocol.error().message();
    auto e = study::enroll(*db, *protocol, {gender, 22, false, std::nullopt}, {common::virtual_utc(1), "test", study::system_code_source()});
    EXPECT_TRUE(e.ok());
    return e.ok() ? e->code : std::string();
  }
  std::int64_t participants() {
    auto db = study::store::open_study(db_, true);
    EXPECT_TRUE(db.ok());
    auto q = db->prepare("SELECT count(*) FROM participant");
    EXPECT_TRUE(q.ok() && *q->step());
    return q->column_int(0);
  }
  void raw_sql(const std::string& sql) { heritage::testing::raw_sql(db_, sql); }
  std::filesystem::path protocol_path_;
  std::string db_;
};

TEST_F(CliStudyTest, EnrollStatusWithdrawVerifyExport) {
  const std::string a = enroll("F", 24), b = enroll("M", 31);
  EXPECT_NE(a, b);
  auto w = run("study withdraw --db " + db_ + " --participant " + b + " --reason 'moved away'");
  EXPECT_EQ(w.exit_code, 0) << w.output;
  auto s = run("study status --db " + db_);
  EXPECT_EQ(s.exit_code, 0) << s.output;
  EXPECT_NE(s.output.find("2 enrolled of target N = 8"), std::string::npos) << s.output;
  EXPECT_NE(s.output.find("CONSORT flow per arm"), std::string::npos);
  EXPECT_NE(s.output.find(b + " (mode="), std::string::npos) << s.output;
  EXPECT_NE(s.output.find("moved away"), std::string::npos);
  EXPECT_NE(s.output.find("no interrupted sessions"), std::string::npos);
  auto v = run("study verify --db " + db_);
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("integrity: ok"), std::string::npos);
  EXPECT_NE(v.output.find("audit chain: ok"), std::string::npos);
  for (const char* f : {"csv", "sav"}) {  // the other formats: export_test.cpp
    const auto out = scratch() / (std::string("out.") + f);
    auto e = run("study export --db " + db_ + " --format " + f + " --out " + out.string() + " --provenance " + out.string() + ".provenance.json");
    EXPECT_EQ(e.exit_code, 0) << e.output;
    EXPECT_TRUE(std::filesystem::exists(out)) << f;
  }
  EXPECT_FALSE(std::filesystem::exists(scratch() / "analysis.R"));  // written only with --r-script
  auto bad = run("study export --db " + db_ + " --format xlsx --out " + (scratch() / "x").string() + " --provenance " +
                 (scratch() / "p.json").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--format"), std::string::npos);
  // Without --provenance: one line naming the flag, exit 2, nothing written.
  const auto unnamed = scratch() / "unnamed.csv";
  auto no_provenance = run("study export --db " + db_ + " --format csv --out " + unnamed.string());
  EXPECT_EQ(no_provenance.exit_code, 2) << no_provenance.output;
  EXPECT_NE(no_provenance.output.find("--provenance"), std::string::npos) << no_provenance.output;
  EXPECT_FALSE(std::filesystem::exists(unnamed));
}

TEST_F(CliStudyTest, BadEnrollmentInputExits2AndEnrollsNobody) {
  auto r = run("study enroll --db " + db_ + " --gender Q --age 20");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  auto missing = run("study enroll --db " + (scratch() / "none.db").string() + " --gender F --age 20");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(scratch() / "none.db"));
  EXPECT_EQ(participants(), 0);
}

TEST_F(CliStudyTest, WithdrawingAnUnknownCodeWithSqlInItChangesNothing) {
  api_enroll('F');
  auto r = run("study withdraw --db " + db_ + " --participant \"x' OR '1'='1\" --reason \"'; DROP TABLE participant; --\"");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no enrolled participant"), std::string::npos) << r.output;
  EXPECT_EQ(participants(), 1);
}

TEST_F(CliStudyTest, VerifyReportsTheFirstBrokenLink) {
  api_enroll('F');
  api_enroll('M');
  raw_sql("DROP TRIGGER audit_log_no_update; UPDATE audit_log SET details_json = '{\"gender\":\"M\"}' WHERE seq = 2;");
  auto v = run("study verify --db " + db_);
  EXPECT_EQ(v.exit_code, 1) << v.output;
  EXPECT_NE(v.output.find("audit chain: BROKEN at row 2"), std::string::npos) << v.output;
}

TEST_F(CliStudyTest, ADatabaseFromANewerSchemaIsRefused) {
  raw_sql("INSERT INTO schema_version (version, name) VALUES (99, 'from_the_future')");
  for (const std::string cmd : {"status", "verify"}) {
    auto r = run("study " + cmd + " --db " + db_);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("newer"), std::string::npos) << r.output;
  }
}

TEST_F(CliStudyTest, StatusListsInterruptedSessions) {
  const std::string code = api_enroll('F');
  {
    auto db = study::store::open_study(db_);
    ASSERT_TRUE(db.ok());
    auto protocol = study::study_protocol(*db);
    ASSERT_TRUE(protocol.ok()) << protocol.error().message();
    auto s = study::Session::open(*db, *protocol, code);
    ASSERT_TRUE(s.ok());
    ASSERT_TRUE(s->begin_trial(common::virtual_utc(3)).ok());
  }  // "crash": the trial stays running
  auto r = run("study status --db " + db_);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("interrupted sessions"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(code + ": "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("running"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace heritage
