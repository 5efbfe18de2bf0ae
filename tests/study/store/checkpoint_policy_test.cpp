// The store's commit path: commits never checkpoint the WAL below the
// fallback, checkpoint_if_due() does at quiet moments (begin_trial, the
// logger), the fallback still bounds a WAL nobody checkpoints, and cached
// statements are reset when their lease ends (so no read transaction stays
// open to hold a checkpoint back).
#include "study/session/session.hpp"
#include "study/store/audit.hpp"
#include "tests/study/support/scripted_participant.hpp"
#include "tests/study/support/study_protocol_fixture.hpp"

namespace heritage::study {
namespace {

class CheckpointPolicyTest : public testing::HeritageTest {
 protected:
  void SetUp() override {
    protocol_ = testing::load_or_die(testing::write_protocol(scratch() / "p", testing::small_protocol_json()));
    db_path_ = scratch() / "s.db";
    ASSERT_TRUE(testing::create_test_study(db_path_, protocol_).ok());
  }
  store::Database open(int quiet_pages, int fallback_pages) {
    auto db = store::Database::open(db_path_, {.checkpoint_pages = quiet_pages, .checkpoint_fallback_pages = fallback_pages});
    CHECK(db.ok());
    return std::move(*db);
  }
  Protocol protocol_;
  std::filesystem::path db_path_;
};

TEST_F(CheckpointPolicyTest, TrialCommitsLeaveCheckpointsToBeginTrial) {
  // Four participants write several hundred frames; without the checkpoints
  // in begin_trial the WAL would cross the fallback inside some commit.
  auto db = open(/*quiet_pages=*/20, /*fallback_pages=*/200);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(testing::run_participant(db, protocol_, i, {}).ok());
  const store::WalStats wal = db.wal_stats();
  EXPECT_GT(wal.quiet_checkpoints, 0u);
  EXPECT_EQ(wal.commit_checkpoints, 0u);
  auto audit = store::verify_audit(db);
  ASSERT_TRUE(audit.ok());
  EXPECT_TRUE(audit->ok());
  EXPECT_TRUE(db.check_integrity().ok());
}

TEST_F(CheckpointPolicyTest, QuietCheckpointsRunOnlyWhenDueAndEmptyTheWal) {
  auto db = open(/*quiet_pages=*/50, /*fallback_pages=*/1 << 30);
  ASSERT_TRUE(db.exec("CREATE TABLE filler (x BLOB)").ok());
  auto put = [&] {
    auto ins = db.prepare_cached("INSERT INTO filler (x) VALUES (zeroblob(3000))");
    ASSERT_TRUE(ins.ok());
    ASSERT_TRUE(ins->get().run().ok());
  };
  put();
  EXPECT_GT(db.wal_stats().frames, 0);
  EXPECT_FALSE(*db.checkpoint_if_due());  // not due yet
  while (db.wal_stats().frames < 50) put();
  {
    // A finished SELECT lease must not pin the WAL: the checkpoint below has to back-fill every frame.
    auto q = db.prepare_cached("SELECT count(*) FROM filler");
    ASSERT_TRUE(q.ok());
    ASSERT_TRUE(*q->get().step());
    EXPECT_GT(q->get().column_int(0), 10);
  }
  auto done = db.checkpoint_if_due();
  ASSERT_TRUE(done.ok());
  EXPECT_TRUE(*done);
  EXPECT_EQ(db.wal_stats().frames, 0);
  EXPECT_EQ(db.wal_stats().quiet_checkpoints, 1u);
  EXPECT_EQ(db.wal_stats().commit_checkpoints, 0u);
}

TEST_F(CheckpointPolicyTest, TheFallbackBoundsAWalNobodyCheckpoints) {
  auto db = open(/*quiet_pages=*/1 << 30, /*fallback_pages=*/40);
  ASSERT_TRUE(db.exec("CREATE TABLE filler (x BLOB)").ok());
  int max_frames = 0;
  for (int i = 0; i < 200; ++i) {
    ASSERT_TRUE(db.exec("INSERT INTO filler (x) VALUES (zeroblob(3000))").ok());
    max_frames = std::max(max_frames, db.wal_stats().frames);
  }
  EXPECT_GT(db.wal_stats().commit_checkpoints, 0u);
  EXPECT_LT(max_frames, 40 + 10);  // one commit's frames past the fallback at most
}

}  // namespace
}  // namespace heritage::study
