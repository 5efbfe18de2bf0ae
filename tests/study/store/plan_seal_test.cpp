// The analysis plan's seal (issue 17 item 4): `study init` stores the plan's
// SHA-256 with the protocol snapshot, chained; provenance, status and verify
// show it; a plan or seal changed afterwards fails verify naming the table
// and column; a database from before the seal is sealed by its migration.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "study/protocol/analysis_plan.hpp"
#include "study/store/audit.hpp"
#include "study/store/migrations.hpp"
#include "study/store/protocol_snapshot.hpp"
#include "study/store/provenance.hpp"
#include "study/store/row_chain.hpp"
#include "tests/study/support/study_protocol_fixture.hpp"

namespace heritage::study {
namespace {

class PlanSealTest : public testing::StudyDbTest {
 protected:
  testing::CommandResult run(const std::string& args) { return testing::run_command(testing::heritage_bin().string() + " " + args); }
  std::string expected_sha() {
    return store::sha256_hex(plan_canonical_json(testing::small_protocol_json().at("analysis_plan")));
  }
  void close() { db_.reset(); }
};

TEST_F(PlanSealTest, InitSealsThePlanWithTheSnapshotAndTheChainCoversIt) {
  make_study(testing::small_protocol_json());
  auto seal = store::read_plan_seal(*db_);
  ASSERT_TRUE(seal.ok()) << seal.error().message();
  EXPECT_TRUE(seal->ok()) << *seal->problem;
  ASSERT_TRUE(seal->sealed_sha256.has_value());
  EXPECT_EQ(*seal->sealed_sha256, expected_sha());
  EXPECT_EQ(*seal->plan_sha256, expected_sha());
  EXPECT_EQ(count("SELECT count(*) FROM row_chain WHERE table_name = 'analysis_plan_seal'"), 1);
  auto p = store::read_provenance(*db_);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p->analysis_plan_sha256, expected_sha());
  EXPECT_EQ(store::provenance_json(*p)["analysis_plan_sha256"], expected_sha());
  close();
  const auto status = run("study status --db " + db_path_.string());
  EXPECT_EQ(status.exit_code, 0) << status.output;
  EXPECT_NE(status.output.find("analysis plan: sealed, sha256 " + expected_sha()), std::string::npos) << status.output;
  const auto verify = run("study verify --db " + db_path_.string());
  EXPECT_EQ(verify.exit_code, 0) << verify.output;
  EXPECT_NE(verify.output.find("analysis plan: sealed, sha256 " + expected_sha()), std::string::npos) << verify.output;
}

TEST_F(PlanSealTest, AProtocolWithoutAPlanHasNoSeal) {
  auto j = testing::small_protocol_json();
  j.erase("analysis_plan");
  make_study(j);
  EXPECT_EQ(count("SELECT count(*) FROM analysis_plan_seal"), 0);
  auto p = store::read_provenance(*db_);
  ASSERT_TRUE(p.ok());
  EXPECT_FALSE(p->analysis_plan_sha256.has_value());
  close();
  const auto verify = run("study verify --db " + db_path_.string());
  EXPECT_EQ(verify.exit_code, 0) << verify.output;
  EXPECT_NE(verify.output.find("analysis plan: none (the protocol declares no analysis plan)"), std::string::npos) << verify.output;
}

TEST_F(PlanSealTest, APlanChangedAfterInitFailsVerifyNamingTheSeal) {
  make_study(testing::small_protocol_json());
  close();
  // The plan's alpha edited inside the snapshot, guard triggers dropped first.
  auto edited = testing::small_protocol_json();
  edited["analysis_plan"]["alpha"] = 0.1;
  std::string json = edited.dump(2);
  std::string quoted;
  for (char c : json) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  testing::raw_sql(db_path_, "UPDATE protocol_snapshot SET json = '" + quoted + "'");
  const auto verify = run("study verify --db " + db_path_.string());
  EXPECT_EQ(verify.exit_code, 1) << verify.output;
  EXPECT_NE(verify.output.find("analysis plan: BROKEN: table analysis_plan_seal, key snapshot_id=1, column sha256: sealed " +
                               expected_sha() + ", but the analysis_plan in protocol_snapshot.json hashes to "),
            std::string::npos)
      << verify.output;
  // analyze refuses to run a plan that no longer matches its seal.
  const auto analyze = run("analyze --db " + db_path_.string());
  EXPECT_EQ(analyze.exit_code, 1) << analyze.output;
  EXPECT_NE(analyze.output.find("does not match its seal"), std::string::npos) << analyze.output;
}

TEST_F(PlanSealTest, ASealWithoutItsPlanOrAPlanWithoutItsSealIsNamed) {
  make_study(testing::small_protocol_json());
  close();
  testing::raw_sql(db_path_, "DROP TRIGGER analysis_plan_seal_no_delete; DELETE FROM analysis_plan_seal");
  const auto verify = run("study verify --db " + db_path_.string());
  EXPECT_EQ(verify.exit_code, 1) << verify.output;
  EXPECT_NE(verify.output.find("analysis plan: BROKEN: table analysis_plan_seal, key snapshot_id=1: missing"), std::string::npos)
      << verify.output;
}

TEST_F(PlanSealTest, TheMigrationSealsTheSnapshotsPlanAndSaysSo) {
  make_study(testing::small_protocol_json());
  close();
  // Take the study back to schema v4 (before the seal).
  testing::raw_sql(db_path_, "DROP TABLE analysis_plan_seal; DELETE FROM schema_version WHERE version >= 5");
  const auto before = run("study verify --db " + db_path_.string());
  EXPECT_NE(before.output.find("NOT sealed (the schema predates the seal"), std::string::npos) << before.output;
  {
    auto db = store::open_study(db_path_);  // read-write: migrates
    ASSERT_TRUE(db.ok()) << db.error().message();
    EXPECT_EQ(*store::schema_version(*db), store::latest_schema_version());
    auto seal = store::read_plan_seal(*db);
    ASSERT_TRUE(seal.ok());
    EXPECT_TRUE(seal->ok());
    EXPECT_EQ(seal->sealed_sha256, expected_sha());
    auto rows = store::audit_rows(*db, "analysis_plan_seal");
    ASSERT_TRUE(rows.ok());
    ASSERT_EQ(rows->size(), 1u);
    EXPECT_NE(rows->at(0).entry.details_json.find("sealed by this migration"), std::string::npos);
  }
  const auto after = run("study verify --db " + db_path_.string());
  EXPECT_EQ(after.exit_code, 0) << after.output;
  EXPECT_NE(after.output.find("analysis plan: sealed, sha256 " + expected_sha()), std::string::npos) << after.output;
}

}  // namespace
}  // namespace heritage::study
