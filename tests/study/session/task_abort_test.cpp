// Aborting one task through the session API (Session::abort_task, the
// console's "Abort task"): the running trial becomes `aborted`, the task's
// other trials are never run, the reason is stored (task_abort, schema v3)
// and audited, the session goes on with the next task, the aborted task's
// questionnaires are not asked, a resume does not run it again, `study
// verify` checks the row against its audit row, and the export and the
// analysis leave the task's cell missing (never zero).
#include "study/dataset/study_dataset.hpp"
#include "study/export/export.hpp"
#include "study/session/record_check.hpp"
#include "study/session/session.hpp"
#include "study/store/audit.hpp"
#include "tests/study/support/study_protocol_fixture.hpp"

namespace heritage::study {
namespace {

class TaskAbortTest : public testing::StudyDbTest {
 protected:
  void make(int trials = 1) {
    auto j = testing::small_protocol_json();
    for (auto& t : j["tasks"]) t["trials"] = trials;
    make_study(j);
  }
  std::string text(const std::string& sql) {
    auto q = db_->prepare(sql);
    EXPECT_TRUE(q.ok()) << sql;
    EXPECT_TRUE(*q->step());
    return q->column_text(0);
  }
  void run_trial(Session& s, double at_s) {
    auto t = s.begin_trial(common::virtual_utc(at_s));
    ASSERT_TRUE(t.ok()) << t.error().message();
    ASSERT_TRUE(s.end_trial(*t, {{"tct_s", 40.0 + at_s, "s"}, {"error_rate_percent", 5, "percent"}}, common::virtual_utc(at_s + 1)).ok());
  }
  TlxResponse tlx() {
    TlxResponse r;
    r.ratings = {50, 35, 70, 20, 55, 10};
    r.weights = {{5, 4, 3, 2, 1, 0}};
    return r;
  }
};

TEST_F(TaskAbortTest, AbortMidTrialMarksItAbortedAndGoesOnWithTheNextTask) {
  make();
  Session s = enroll_one();
  const std::string a = s.condition().tasks[0].task_id, b = s.condition().tasks[1].task_id;
  auto t = s.begin_trial(common::virtual_utc(10));
  ASSERT_TRUE(t.ok()) << t.error().message();
  ASSERT_EQ(t->task_id, a);

  // Refusals write nothing: no reason, a task that is not the current one.
  auto no_reason = s.abort_task(a, "", common::virtual_utc(11));
  ASSERT_FALSE(no_reason.ok());
  EXPECT_EQ(no_reason.error().exit_code(), 2);
  auto wrong = s.abort_task(b, "too hard", common::virtual_utc(11));
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message().find("current task"), std::string::npos) << wrong.error().message();
  EXPECT_EQ(count("SELECT count(*) FROM task_abort"), 0);
  EXPECT_EQ(text("SELECT status FROM trial WHERE id = " + std::to_string(t->trial_id)), "running");

  ASSERT_TRUE(s.abort_task(a, "participant felt dizzy", common::virtual_utc(12)).ok());
  EXPECT_EQ(text("SELECT status FROM trial WHERE id = " + std::to_string(t->trial_id)), "aborted");
  EXPECT_EQ(count("SELECT count(*) FROM trial_metric"), 0);
  EXPECT_EQ(text("SELECT reason FROM task_abort WHERE task = '" + a + "'"), "participant felt dizzy");
  EXPECT_EQ(count("SELECT aborted_trial_id FROM task_abort"), t->trial_id);
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE action = 'task_aborted' AND subject = '" + s.code() + "'"), 1);
  EXPECT_EQ(s.state(), SessionState::task);
  EXPECT_EQ(s.step_index(), 1);
  auto next = s.next();
  ASSERT_TRUE(next.ok());
  ASSERT_EQ(next->kind, NextStep::Kind::trial);
  EXPECT_EQ(next->task_position, 1);
  // Once aborted, it cannot be aborted again (it is no longer the current task).
  EXPECT_FALSE(s.abort_task(a, "again", common::virtual_utc(13)).ok());

  run_trial(s, 20);
  ASSERT_EQ(s.state(), SessionState::questionnaires);
  next = s.next();
  ASSERT_TRUE(next.ok());
  for (const auto& [task, instrument] : next->pending) EXPECT_EQ(task, b) << "a questionnaire of the aborted task is asked";
  EXPECT_EQ(next->pending.size(), protocol_.questionnaires.size());
  auto refused = s.record_realism(a, 5, common::virtual_utc(30));
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message().find("aborted"), std::string::npos) << refused.error().message();
  ASSERT_TRUE(s.record_tlx(b, tlx(), common::virtual_utc(31)).ok());
  ASSERT_TRUE(s.record_realism(b, 5, common::virtual_utc(32)).ok());
  ASSERT_TRUE(s.complete(common::virtual_utc(33)).ok());
  EXPECT_EQ(count("SELECT count(*) FROM questionnaire_response WHERE task = '" + a + "'"), 0);

  auto audit = store::verify_audit(*db_);
  ASSERT_TRUE(audit.ok());
  EXPECT_TRUE(audit->ok()) << audit->problem;
  auto v = verify_session_records(*db_);
  ASSERT_TRUE(v.ok()) << v.error().message();
  EXPECT_TRUE(v->ok()) << *v->problem;
  EXPECT_EQ(v->task_aborts, 1);
  auto cli = testing::run_command(testing::heritage_bin().string() + " study verify --db " + db_path_.string() + " 2>&1");
  EXPECT_EQ(cli.exit_code, 0) << cli.output;
  EXPECT_NE(cli.output.find("1 aborted tasks, each matching its audit row"), std::string::npos) << cli.output;

  // The row is append-only; with the guard removed, an edited reason and a removed row are found.
  EXPECT_FALSE(db_->exec("UPDATE task_abort SET reason = 'other'").ok());
  EXPECT_FALSE(db_->exec("DELETE FROM task_abort").ok());
  ASSERT_TRUE(db_->exec("DROP TRIGGER task_abort_no_update; DROP TRIGGER task_abort_no_delete").ok());
  ASSERT_TRUE(db_->exec("UPDATE task_abort SET reason = 'other'").ok());
  v = verify_session_records(*db_);
  ASSERT_TRUE(v.ok());
  ASSERT_FALSE(v->ok());
  EXPECT_NE(v->problem->find("the aborted task " + s.code() + "/" + a + " differs from its audit row"), std::string::npos) << *v->problem;
  cli = testing::run_command(testing::heritage_bin().string() + " study verify --db " + db_path_.string() + " 2>&1");
  EXPECT_EQ(cli.exit_code, 1) << cli.output;
  ASSERT_TRUE(db_->exec("DELETE FROM task_abort").ok());
  v = verify_session_records(*db_);
  ASSERT_TRUE(v.ok());
  ASSERT_FALSE(v->ok());
  EXPECT_NE(v->problem->find("is audited (seq"), std::string::npos) << *v->problem;
}

TEST_F(TaskAbortTest, AbortAtTheInstructionsOfTheFirstTaskAndOfTheLastTask) {
  make(2);
  Session s = enroll_one();
  const std::string a = s.condition().tasks[0].task_id, b = s.condition().tasks[1].task_id;
  // Before any trial (state created): the first task is the current one.
  ASSERT_TRUE(s.abort_task(a, "scene did not load", common::virtual_utc(5)).ok());
  EXPECT_EQ(count("SELECT count(*) FROM task_abort WHERE aborted_trial_id IS NULL"), 1);
  EXPECT_EQ(s.state(), SessionState::task);
  EXPECT_EQ(s.step_index(), 1);
  // The last task after one of its two trials: the session goes to the questionnaires.
  run_trial(s, 10);
  ASSERT_TRUE(s.abort_task(b, "time is up", common::virtual_utc(20)).ok());
  EXPECT_EQ(s.state(), SessionState::questionnaires);
  auto next = s.next();
  ASSERT_TRUE(next.ok());
  EXPECT_TRUE(next->pending.empty());
  EXPECT_FALSE(s.abort_task(b, "again", common::virtual_utc(21)).ok());
  ASSERT_TRUE(s.complete(common::virtual_utc(22)).ok());
  EXPECT_EQ(count("SELECT count(*) FROM trial WHERE status = 'completed'"), 1);
  // The completed trial stays (and is exported); the task's second trial was never run.
  auto data = load_export_data(*db_);
  ASSERT_TRUE(data.ok()) << data.error().message();
  ASSERT_EQ(data->participants.size(), 1u);
  for (const auto& task : data->participants[0].tasks)
    EXPECT_EQ(task.trials.size(), task.task_id == b ? 1u : 0u) << task.task_id;
}

TEST_F(TaskAbortTest, ResumeAfterACrashDoesNotRunTheAbortedTaskAgain) {
  make();
  std::string code;
  {
    Session s = enroll_one();
    code = s.code();
    auto t = s.begin_trial(common::virtual_utc(10));
    ASSERT_TRUE(t.ok());
    ASSERT_TRUE(s.abort_task(s.condition().tasks[0].task_id, "device slipped", common::virtual_utc(11)).ok());
    ASSERT_TRUE(s.begin_trial(common::virtual_utc(12)).ok());  // the next task's trial, then a crash
  }
  auto s = Session::open(*db_, protocol_, code);
  ASSERT_TRUE(s.ok()) << s.error().message();
  auto r = s->resume(common::virtual_utc(100));
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r->interrupted_trials, 1);
  ASSERT_EQ(r->next.kind, NextStep::Kind::trial);
  EXPECT_EQ(r->next.task_position, 1);  // protocol policy rerun: the second task again, never the first
  run_trial(*s, 110);
  EXPECT_EQ(s->state(), SessionState::questionnaires);
  EXPECT_EQ(count("SELECT count(*) FROM trial WHERE task = '" + s->condition().tasks[0].task_id + "'"), 1);
}

TEST_F(TaskAbortTest, ExportAndAnalysisLeaveTheAbortedCellMissing) {
  make();
  Session aborter = enroll_one(5);
  const std::string a = aborter.condition().tasks[0].task_id;
  ASSERT_TRUE(aborter.begin_trial(common::virtual_utc(10)).ok());
  ASSERT_TRUE(aborter.abort_task(a, "participant asked to stop this task", common::virtual_utc(11)).ok());
  run_trial(aborter, 20);
  Session full = enroll_one(6);
  run_trial(full, 30);
  run_trial(full, 40);

  auto data = load_export_data(*db_);
  ASSERT_TRUE(data.ok()) << data.error().message();
  ASSERT_EQ(data->participants.size(), 2u);
  for (const auto& p : data->participants)
    for (const auto& t : p.tasks)
      EXPECT_EQ(t.trials.size(), p.code == aborter.code() && t.task_id == a ? 0u : 1u) << p.code << " " << t.task_id;
  // The long table keeps the aborted cell's row, with no trial and every metric empty (missing, never 0).
  const std::string csv = to_csv(long_table(*data));
  const std::string prefix = aborter.code() + ",";
  int aborted_rows = 0;
  for (std::size_t at = 0; at < csv.size();) {
    const std::size_t end = csv.find('\n', at);
    const std::string line = csv.substr(at, end - at);
    at = end == std::string::npos ? csv.size() : end + 1;
    if (line.rfind(prefix, 0) != 0 || line.find("," + a + ",") == std::string::npos) continue;
    ++aborted_rows;
    const std::string after = line.substr(line.find("," + a + ",") + a.size() + 2);  // material, task_position, then the rest
    const std::string rest = after.substr(after.find(',', after.find(',') + 1) + 1);
    EXPECT_EQ(rest.find_first_not_of(','), std::string::npos) << "the aborted cell has values: " << line;
  }
  EXPECT_EQ(aborted_rows, 1) << csv;

  auto study = load_study_data(db_path_);
  ASSERT_TRUE(study.ok()) << study.error().message();
  const std::string aborted_level = aborter.condition().tasks[0].within_level;
  int aborter_cells = 0;
  for (const auto& row : study->rows) {
    if (row.participant != aborter.code()) continue;
    ++aborter_cells;
    EXPECT_NE(row.within_level, aborted_level) << "the aborted task has a cell (" << row.metric << " = " << row.value << ")";
  }
  EXPECT_GT(aborter_cells, 0);
}

}  // namespace
}  // namespace heritage::study
