// Crash safety: a forked writer runs the whole study through the session API
// (with the logger thread) and is killed with SIGKILL at random points, some
// chosen by wall-clock delay and some from inside SQLite's VM (a progress
// handler), which lands mid-statement inside open transactions. After every
// kill the database must pass integrity_check, hold no partial trial, keep a
// valid audit chain, and resume; the finished study must export exactly what
// an uninterrupted run with the same seed exports.
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <limits>
#include <thread>

#include "study/export/export.hpp"
#include "study/store/audit.hpp"
#include "tests/study/support/scripted_participant.hpp"
#include "tests/study/support/study_protocol_fixture.hpp"

namespace heritage::study {
namespace {

constexpr int kParticipants = 8;
constexpr std::uint64_t kSeed = 424242;

struct Shared {  // written by the child just before it kills itself (or exits)
  int self_kills = 0;
  int self_kills_in_transaction = 0;
  long callbacks = 0;  // progress callbacks of the last run that exited normally
};

struct KillPlan {
  long vm_callbacks = 0;  // > 0: the child kills itself after this many progress callbacks
  Shared* shared = nullptr;
  sqlite3* db = nullptr;
  long seen = 0;
};

int progress_kill(void* ctx) {
  auto* plan = static_cast<KillPlan*>(ctx);
  if (++plan->seen >= plan->vm_callbacks) {
    ++plan->shared->self_kills;
    if (sqlite3_get_autocommit(plan->db) == 0) ++plan->shared->self_kills_in_transaction;
    ::raise(SIGKILL);
  }
  return 0;
}

// The writer: resume and finish every participant. Runs in a child process.
[[noreturn]] void writer(const std::filesystem::path& db_path, const Protocol& protocol, long vm_callbacks, Shared* shared) {
  auto db = store::open_study(db_path);
  if (!db.ok()) {
    std::fprintf(stderr, "writer: %s\n", db.error().message().c_str());
    ::_exit(2);
  }
  KillPlan plan{vm_callbacks, shared, db->handle(), 0};
  LoggerChannels channels(256, 1024);
  auto logger = Logger::start(db_path, channels, {.telemetry_rate_Hz = protocol.telemetry_rate_Hz});
  if (!logger.ok()) ::_exit(3);
  if (vm_callbacks > 0) sqlite3_progress_handler(db->handle(), 20, progress_kill, &plan);
  testing::ScriptOptions o;
  o.seed = kSeed;
  o.channels = &channels;
  o.logger = logger->get();
  for (int i = 0; i < kParticipants; ++i)
    if (auto s = testing::run_participant(*db, protocol, i, o); !s.ok()) {
      std::fprintf(stderr, "writer: participant %d: %s\n", i, s.error().message().c_str());
      ::_exit(4);
    }
  if (!(*logger)->stop().ok()) ::_exit(5);
  shared->callbacks = plan.seen;
  ::_exit(0);
}

class CrashSafetyTest : public testing::HeritageTest {
 protected:
  std::int64_t count(store::Database& db, const std::string& sql) {
    auto q = db.prepare(sql);
    EXPECT_TRUE(q.ok()) << sql;
    EXPECT_TRUE(*q->step());
    return q->column_int(0);
  }

  // The invariants that must hold after any crash.
  void check_after_crash(const std::filesystem::path& path, int run) {
    SCOPED_TRACE("after run " + std::to_string(run));
    auto db = store::open_study(path);  // integrity_check runs on open
    ASSERT_TRUE(db.ok()) << db.error().message();
    ASSERT_TRUE(db->check_integrity().ok());
    auto audit = store::verify_audit(*db);
    ASSERT_TRUE(audit.ok());
    EXPECT_TRUE(audit->ok()) << "row " << audit->first_broken_seq.value_or(0) << ": " << audit->problem;
    // No partial trial: a completed trial has all its metrics, events and
    // telemetry, and its audit row; nothing else has metrics.
    EXPECT_EQ(count(*db, "SELECT count(*) FROM trial t WHERE status = 'completed' AND "
                         "(SELECT count(*) FROM trial_metric m WHERE m.trial_id = t.id) <> 3"), 0);
    EXPECT_EQ(count(*db, "SELECT count(*) FROM trial_metric m JOIN trial t ON t.id = m.trial_id WHERE t.status <> 'completed'"), 0);
    EXPECT_EQ(count(*db, "SELECT count(*) FROM trial t WHERE status = 'completed' AND "
                         "(SELECT count(*) FROM event e WHERE e.trial_id = t.id) <> 3"), 0);
    EXPECT_EQ(count(*db, "SELECT count(*) FROM trial t WHERE status = 'completed' AND "
                         "(SELECT coalesce(sum(sample_count), 0) FROM telemetry_chunk c WHERE c.trial_id = t.id) <> 5"), 0);
    EXPECT_EQ(count(*db, "SELECT count(*) FROM trial WHERE status = 'completed'"),
              count(*db, "SELECT count(*) FROM audit_log WHERE action = 'trial_end'"));
    EXPECT_EQ(count(*db, "SELECT count(*) FROM (SELECT session_id FROM trial WHERE status = 'running' GROUP BY session_id HAVING count(*) > 1)"), 0);
    // A questionnaire is all of its items or none.
    EXPECT_EQ(count(*db, "SELECT count(*) FROM (SELECT session_id, task, count(*) AS n FROM questionnaire_response "
                         "WHERE instrument = 'nasa_tlx' GROUP BY session_id, task HAVING n <> 14)"), 0);
    // Every session row has its allocation revealed and its enrollment audited.
    EXPECT_EQ(count(*db, "SELECT count(*) FROM participant"), count(*db, "SELECT count(*) FROM audit_log WHERE action = 'reveal'"));
  }
};

TEST_F(CrashSafetyTest, SigkillAtRandomPointsLosesNothingCommittedAndResumesToTheSameExport) {
  const Protocol protocol = testing::load_or_die(testing::write_protocol(scratch() / "p", testing::small_protocol_json()));
  const auto crash_db = scratch() / "crash.db";
  const auto reference_db = scratch() / "reference.db";
  ASSERT_TRUE(testing::create_test_study(crash_db, protocol).ok());
  ASSERT_TRUE(testing::create_test_study(reference_db, protocol).ok());

  auto* shared = static_cast<Shared*>(::mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  ASSERT_NE(shared, MAP_FAILED);
  *shared = Shared{};

  auto run_child = [&](const std::filesystem::path& path, long vm_callbacks, int delay_ms) {
    const pid_t pid = ::fork();
    if (pid == 0) writer(path, protocol, vm_callbacks, shared);
    if (delay_ms > 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      ::kill(pid, SIGKILL);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    return status;
  };

  // The reference: one uninterrupted run, which also measures the work (in
  // SQLite VM progress callbacks and in wall time) so kill points can be
  // spread over it without letting a run finish the study early.
  const auto ref_t0 = std::chrono::steady_clock::now();
  const int ref_status = run_child(reference_db, std::numeric_limits<long>::max(), 0);
  const double ref_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - ref_t0).count();
  ASSERT_TRUE(WIFEXITED(ref_status) && WEXITSTATUS(ref_status) == 0) << ref_status;
  const long total_callbacks = shared->callbacks;
  ASSERT_GT(total_callbacks, 100);

  RandomStream rng(20261212, "crash-test");
  int kills = 0, runs = 0;
  bool finished = false;
  while (kills < 24 && runs < 60 && !finished) {
    ++runs;
    const bool from_inside = runs % 2 == 0;
    // Each run gets at most 1/30 of the work, so 24 kills leave the study unfinished.
    const long vm_callbacks = from_inside ? 1 + static_cast<long>(rng.below(static_cast<std::uint64_t>(total_callbacks / 30))) : 0;
    const int delay_ms = from_inside ? 0 : 1 + static_cast<int>(rng.below(static_cast<std::uint64_t>(std::max(2.0, ref_ms / 30))));
    const int status = run_child(crash_db, vm_callbacks, delay_ms);
    if (WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) {
      ++kills;
      check_after_crash(crash_db, runs);
      if (HasFatalFailure()) return;
    } else {
      ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "writer failed, status " << status;
      finished = true;
    }
  }
  EXPECT_GE(kills, 20);
  EXPECT_GE(shared->self_kills_in_transaction, 3) << "of " << shared->self_kills << " kills from inside SQLite";
  if (!finished) {
    const int status = run_child(crash_db, 0, 0);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  }
  check_after_crash(crash_db, runs + 1);
  auto crashed = store::open_study(crash_db);
  auto reference = store::open_study(reference_db);
  ASSERT_TRUE(crashed.ok() && reference.ok());
  EXPECT_EQ(count(*crashed, "SELECT count(*) FROM session WHERE state = 'complete'"), kParticipants);
  EXPECT_GT(count(*crashed, "SELECT count(*) FROM trial WHERE status = 'interrupted'"), 0);  // resume did real work
  auto a = load_export_data(*crashed), b = load_export_data(*reference);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(to_json(*a), to_json(*b));
  EXPECT_EQ(to_csv(long_table(*a)), to_csv(long_table(*b)));
  EXPECT_EQ(to_csv(wide_table(*a)), to_csv(wide_table(*b)));
  std::printf("[ crash    ] %d runs, %d SIGKILLs (%d from inside SQLite, %d of them mid-transaction), %lld interrupted trials\n",
              runs, kills, shared->self_kills, shared->self_kills_in_transaction,
              static_cast<long long>(count(*crashed, "SELECT count(*) FROM trial WHERE status = 'interrupted'")));
  ::munmap(shared, sizeof(Shared));
}

}  // namespace
}  // namespace heritage::study
