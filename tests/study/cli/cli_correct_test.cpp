// `heritage study correct` end to end through the real executable: an
// audited, append-only correction that the export then shows and flags and
// `study verify` accepts; bad input exits 2 with one line naming the flag and
// writes nothing (the full matrix of refusals is in correction_test.cpp); a correction row edited behind heritage's back fails verify.

#include <fstream>
#include <sstream>

#include "study/session/correction.hpp"
#include "tests/study/support/scripted_participant.hpp"
#include "tests/study/support/study_protocol_fixture.hpp"

namespace heritage {
namespace {

class CliCorrectTest : public testing::HeritageTest {
 protected:
  void SetUp() override {
    const auto protocol_path = testing::write_protocol(scratch() / "p", testing::small_protocol_json());
    db_ = (scratch() / "s.db").string();
    auto r = run("study init --protocol " + protocol_path.string() + " --db " + db_);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto db = study::store::open_study(db_);
    ASSERT_TRUE(db.ok());
    auto protocol = study::study_protocol(*db);
    ASSERT_TRUE(protocol.ok()) << protocol.error().message();
    ASSERT_TRUE(testing::run_participant(*db, *protocol, 0, {}).ok());
    auto codes = study::enrolled_codes(*db);
    ASSERT_TRUE(codes.ok());
    code_ = codes->front();
  }
  testing::CommandResult run(const std::string& args) { return testing::run_command(testing::heritage_bin().string() + " " + args); }
  std::int64_t scalar(const std::string& sql) {
    auto db = study::store::open_study(db_, true);
    EXPECT_TRUE(db.ok());
    auto q = db->prepare(sql);
    EXPECT_TRUE(q.ok());
    auto r = q->step();
    EXPECT_TRUE(r.ok() && *r);
    return q->column_int(0);
  }
  void raw_sql(const std::string& sql) { heritage::testing::raw_sql(db_, sql); }
  static std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  std::string db_, code_;
};

TEST_F(CliCorrectTest, ACorrectionIsAppendedExportedFlaggedAndVerified) {
  const std::string row = study::trial_row_key(code_, "embroidery", 1);
  auto c = run("study correct --db " + db_ + " --table trial_metric --row " + row +
               " --column tct_s --value 47.25 --reason 'stopwatch misread, see the video'");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_NE(c.output.find("correction 1: trial_metric " + row + " tct_s: "), std::string::npos) << c.output;
  EXPECT_NE(c.output.find(" -> 47.25"), std::string::npos) << c.output;
  // Two TLX ratings of one response in one command; the scores are recomputed.
  auto t = run("study correct --db " + db_ + " --table questionnaire_response --row " + code_ +
               "/glazing/nasa_tlx --column mental --value 100 --column effort --value 0 --reason 'form read upside down'");
  ASSERT_EQ(t.exit_code, 0) << t.output;
  EXPECT_NE(t.output.find(" raw_0_100: "), std::string::npos) << t.output;
  EXPECT_EQ(scalar("SELECT count(*) FROM audit_log WHERE action = 'correction'"), scalar("SELECT count(*) FROM correction"));

  const auto out = scratch() / "out.csv";
  auto e = run("study export --db " + db_ + " --format csv --out " + out.string() + " --provenance " + out.string() + ".p.json");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const std::string csv = slurp(out);
  EXPECT_NE(csv.substr(0, csv.find('\n')).find(",corrected"), std::string::npos);
  EXPECT_NE(csv.find(",47.25,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",tct_s\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",tlx_mental;tlx_effort;tlx_raw;tlx_weighted;tlx_raw_0_10;tlx_weighted_0_10\n"), std::string::npos) << csv;
  const auto json = scratch() / "out.json";
  ASSERT_EQ(run("study export --db " + db_ + " --format json --out " + json.string() + " --provenance " + json.string() + ".p.json").exit_code, 0);
  EXPECT_NE(slurp(json).find("stopwatch misread, see the video"), std::string::npos);

  auto v = run("study verify --db " + db_);
  EXPECT_EQ(v.exit_code, 0) << v.output;
  EXPECT_NE(v.output.find("audit chain: ok"), std::string::npos) << v.output;
  EXPECT_NE(v.output.find("corrections: ok (" + std::to_string(scalar("SELECT count(*) FROM correction")) + ","), std::string::npos)
      << v.output;

  raw_sql("UPDATE correction SET reason = 'nothing to see' WHERE id = 1");
  auto broken = run("study verify --db " + db_);
  EXPECT_EQ(broken.exit_code, 1) << broken.output;
  EXPECT_NE(broken.output.find("corrections: BROKEN at correction 1: its reason differs"), std::string::npos) << broken.output;
}

TEST_F(CliCorrectTest, BadCorrectionsExit2WithOneLineNamingTheFlagAndWriteNothing) {
  const std::int64_t audit_rows = scalar("SELECT count(*) FROM audit_log");
  const std::string base = "study correct --db " + db_ + " ";
  const std::string row = study::trial_row_key(code_, "embroidery", 1);
  struct Case {
    std::string args, flag;
  };
  const std::vector<Case> cases = {
      {"--table trial --row " + row + " --column status --value x --reason r", "--table"},
      {"--table trial_metric --row " + code_ + "/embroidery/9 --column tct_s --value 1 --reason r", "--row"},
      {"--table trial_metric --row \"P'; DROP TABLE trial;--/embroidery/1\" --column tct_s --value 1 --reason r", "--row"},
      {"--table trial_metric --row " + row + " --column tct --value 1 --reason r", "--column"},
      {"--table trial_metric --row " + row + " --column tct_s --value fast --reason r", "--value"},
      {"--table trial_metric --row " + row + " --column tct_s --value 1 --reason ''", "--reason"},
      {"--table trial_metric --row " + row + " --column tct_s --column error_rate_percent --value 1 --reason r", "--value"},
  };
  for (const auto& c : cases) {
    auto r = run(base + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_NE(r.output.find(c.flag + ":"), std::string::npos) << c.args << "\n" << r.output;
  }
  auto missing = run(base + "--table trial_metric --row " + row + " --column tct_s --value 1");  // no --reason at all
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_EQ(scalar("SELECT count(*) FROM correction"), 0);
  EXPECT_EQ(scalar("SELECT count(*) FROM audit_log"), audit_rows);
  EXPECT_EQ(scalar("SELECT count(*) FROM trial"), scalar("SELECT count(*) FROM trial WHERE status = 'completed'"));
}

}  // namespace
}  // namespace heritage
