// The session state machine through its API: the full flow, the condition a
// runner reads, resume after a crash (rerun and skip), questionnaires,
// withdrawal at any point, corrections that append, SQL metacharacters kept
// literally, the logger's batching, decimation and drop counting, and two
// processes enrolling into one database at once.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <set>

#include "study/export/export.hpp"
#include "study/session/correction.hpp"
#include "study/store/audit.hpp"
#include "tests/study/support/scripted_participant.hpp"
#include "tests/study/support/study_protocol_fixture.hpp"

namespace heritage::study {
namespace {

class SessionTest : public testing::StudyDbTest {
 protected:
  void make(const std::function<void(nlohmann::json&)>& change = {}) {
    auto j = testing::small_protocol_json();
    if (change) change(j);
    make_study(j);
  }
  store::Database& db() { return *db_; }
  Session enroll_one(char gender = 'F', std::optional<std::string> code = std::nullopt) {
    EnrollRequest r;
    r.gender = gender;
    r.age_years = 25;
    r.code = code;
    return enroll_request(r);
  }
  std::string text(const std::string& sql) {
    auto q = db().prepare(sql);
    EXPECT_TRUE(q.ok()) << sql;
    EXPECT_TRUE(*q->step());
    return q->column_text(0);
  }
  void expect_audit_ok() {
    auto v = store::verify_audit(db());
    ASSERT_TRUE(v.ok());
    EXPECT_TRUE(v->ok()) << v->problem;
  }
};

TEST_F(SessionTest, FullFlowCommitsTrialsEventsTelemetryAndQuestionnaires) {
  make();
  LoggerChannels channels(1024, 4096);
  auto logger = Logger::start(db_path_, channels, {.telemetry_rate_Hz = protocol_.telemetry_rate_Hz});
  ASSERT_TRUE(logger.ok());
  testing::ScriptOptions o;
  o.channels = &channels;
  o.logger = logger->get();
  ASSERT_TRUE(testing::run_participant(db(), protocol_, 0, o).ok());
  ASSERT_TRUE((*logger)->stop().ok());
  EXPECT_EQ(text("SELECT state FROM session"), "complete");
  EXPECT_EQ(count("SELECT count(*) FROM trial WHERE status = 'completed'"), 4);
  EXPECT_EQ(count("SELECT count(*) FROM trial_metric"), 12);
  EXPECT_EQ(count("SELECT count(*) FROM event"), 4 * 3);
  // 50 samples at 1 kHz per trial, kept at the protocol's 100 Hz: 5 per trial.
  EXPECT_EQ(count("SELECT sum(sample_count) FROM telemetry_chunk"), 4 * 5);
  EXPECT_EQ(count("SELECT sum(dropped_count) FROM telemetry_chunk"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM questionnaire_response WHERE instrument = 'nasa_tlx'"), 2 * (6 + 6 + 2));
  EXPECT_EQ(count("SELECT count(*) FROM questionnaire_response WHERE instrument = 'realism_likert7'"), 2);
  // created -> task -> task (next task) -> questionnaires -> complete.
  auto q = db().prepare("SELECT from_state, to_state, step_index FROM session_transition ORDER BY id");
  ASSERT_TRUE(q.ok());
  std::vector<std::string> flow;
  while (*q->step()) flow.push_back(q->column_text(0) + ">" + q->column_text(1) + "@" + std::to_string(q->column_int(2)));
  EXPECT_EQ(flow, (std::vector<std::string>{">created@0", "created>task@0", "task>task@1", "task>questionnaires@2",
                                            "questionnaires>complete@2"}));
  expect_audit_ok();
  const auto stats = (*logger)->stats();
  EXPECT_EQ(stats.events_written, 12u);
  EXPECT_EQ(stats.samples_written, 20u);
  EXPECT_EQ(stats.samples_decimated, 4u * 45u);
}

TEST_F(SessionTest, ConditionGivesArmOrderModalityAndTheShaderOverride) {
  make();
  int with_override = 0;
  for (int i = 0; i < 8; ++i) {
    Session s = enroll_one(i % 2 ? 'M' : 'F');
    const Condition& c = s.condition();
    ASSERT_EQ(c.tasks.size(), 2u);
    EXPECT_EQ(c.tasks[0].within_level, c.within_order[0]);
    const bool multimodal = c.level_of("mode") == "multimodal";
    EXPECT_EQ(c.modality.haptics, multimodal);
    EXPECT_EQ(c.modality.display, multimodal ? "vr_stereo" : "desktop_mono");
    for (const auto& t : c.tasks) {
      EXPECT_EQ(t.trials, 2);
      if (t.shader_override) {
        EXPECT_TRUE(multimodal);
        EXPECT_EQ(t.task_id, "embroidery");
        EXPECT_EQ(*t.shader_override, "blinn_phong");
        EXPECT_EQ(c.sub_arm.value_or(""), "blinn_phong_ablation");
        ++with_override;
      }
    }
  }
  EXPECT_GE(with_override, 1);
}

TEST_F(SessionTest, ResumeMarksTheRunningTrialInterruptedAndRerunsIt) {
  make();
  Session s = enroll_one();
  auto t1 = s.begin_trial(common::virtual_utc(10));
  ASSERT_TRUE(t1.ok());
  // The process "crashes": a fresh Session finds the trial still running.
  auto again = Session::open(db(), protocol_, s.code());
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(again->next().ok());
  EXPECT_FALSE(again->begin_trial(common::virtual_utc(11)).ok());
  auto report = again->resume(common::virtual_utc(12));
  ASSERT_TRUE(report.ok());
  EXPECT_EQ(report->interrupted_trials, 1);
  ASSERT_EQ(report->next.kind, NextStep::Kind::trial);
  EXPECT_EQ(report->next.trial_index, t1->trial_index);
  EXPECT_EQ(text("SELECT status FROM trial WHERE id = " + std::to_string(t1->trial_id)), "interrupted");
  auto t2 = again->begin_trial(common::virtual_utc(13));
  ASSERT_TRUE(t2.ok());
  EXPECT_EQ(t2->attempt, 2);
  EXPECT_EQ(t2->trial_index, t1->trial_index);
  ASSERT_TRUE(again->end_trial(*t2, {{"tct_s", 40, "s"}}, common::virtual_utc(14)).ok());
  // The first attempt cannot be completed later.
  EXPECT_FALSE(again->end_trial(*t1, {{"tct_s", 41, "s"}}, common::virtual_utc(15)).ok());
  EXPECT_EQ(count("SELECT count(*) FROM trial_metric WHERE trial_id = " + std::to_string(t1->trial_id)), 0);
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE action = 'trial_interrupted'"), 1);
  expect_audit_ok();
}

TEST_F(SessionTest, SkipPolicyMovesOnAndAdvancesAfterTheTasksLastTrial) {
  make([](nlohmann::json& j) {
    j["interrupted_trial_policy"] = "skip";
    for (auto& t : j["tasks"]) t["trials"] = 1;
  });
  Session s = enroll_one();
  auto t = s.begin_trial(common::virtual_utc(10));
  ASSERT_TRUE(t.ok());
  auto again = Session::open(db(), protocol_, s.code());
  ASSERT_TRUE(again.ok());
  auto report = again->resume(common::virtual_utc(11));
  ASSERT_TRUE(report.ok());
  EXPECT_EQ(again->state(), SessionState::task);
  EXPECT_EQ(again->step_index(), 1);  // the first task's only trial was skipped
  EXPECT_EQ(report->next.task_position, 1);
}

TEST_F(SessionTest, QuestionnairesComeAfterTheTasksAndAreNeverOverwritten) {
  make([](nlohmann::json& j) {
    for (auto& t : j["tasks"]) t["trials"] = 1;
  });
  Session s = enroll_one();
  const std::string task = s.condition().tasks[0].task_id;
  auto early = s.record_realism(task, 5, common::virtual_utc(2));
  ASSERT_FALSE(early.ok());
  EXPECT_NE(early.error().message().find("after the tasks"), std::string::npos);
  for (int i = 0; i < 2; ++i) {
    auto t = s.begin_trial(common::virtual_utc(3 + i));
    ASSERT_TRUE(t.ok());
    ASSERT_TRUE(s.end_trial(*t, {{"tct_s", 50, "s"}}, common::virtual_utc(3 + i)).ok());
  }
  EXPECT_EQ(s.state(), SessionState::questionnaires);
  EXPECT_FALSE(s.complete(common::virtual_utc(5)).ok());  // nothing answered yet
  TlxResponse bad;
  bad.ratings = {50, 50, 50, 50, 50, 47};
  bad.weights = std::array<int, 6>{3, 3, 3, 3, 2, 1};
  auto refused = s.record_tlx(task, bad, common::virtual_utc(6));
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().exit_code(), 2);
  EXPECT_EQ(count("SELECT count(*) FROM questionnaire_response"), 0);  // nothing coerced, nothing stored
  EXPECT_FALSE(s.record_realism(task, 8, common::virtual_utc(6)).ok());
  EXPECT_FALSE(s.record_realism("no_such_task", 5, common::virtual_utc(6)).ok());
  ASSERT_TRUE(s.record_realism(task, 6, common::virtual_utc(7)).ok());
  auto twice = s.record_realism(task, 2, common::virtual_utc(8));
  ASSERT_FALSE(twice.ok());
  EXPECT_NE(twice.error().message().find("already answered"), std::string::npos);
  EXPECT_EQ(count("SELECT value FROM questionnaire_response WHERE item = 'realism'"), 6);
}

TEST_F(SessionTest, WithdrawalAtAnyPointKeepsTheDataAndIsAudited) {
  make();
  Session s = enroll_one();
  auto t = s.begin_trial(common::virtual_utc(2));
  ASSERT_TRUE(t.ok());
  ASSERT_TRUE(s.end_trial(*t, {{"tct_s", 50, "s"}}, common::virtual_utc(3)).ok());
  auto running = s.begin_trial(common::virtual_utc(4));
  ASSERT_TRUE(running.ok());
  ASSERT_TRUE(s.withdraw("felt dizzy in VR", common::virtual_utc(5)).ok());
  EXPECT_EQ(s.state(), SessionState::withdrawn);
  EXPECT_EQ(text("SELECT status FROM trial WHERE id = " + std::to_string(running->trial_id)), "aborted");
  EXPECT_EQ(count("SELECT count(*) FROM trial WHERE status = 'completed'"), 1);  // data stays
  EXPECT_EQ(text("SELECT reason FROM withdrawal"), "felt dizzy in VR");
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE action = 'withdraw'"), 1);
  EXPECT_FALSE(s.withdraw("again", common::virtual_utc(6)).ok());
  EXPECT_FALSE(s.begin_trial(common::virtual_utc(7)).ok());
  EXPECT_FALSE(s.withdraw("", common::virtual_utc(6)).ok());
  Session other = enroll_one('M');
  ASSERT_TRUE(other.abort("headset failure", common::virtual_utc(8)).ok());
  EXPECT_EQ(other.state(), SessionState::aborted);
  EXPECT_FALSE(other.abort("twice", common::virtual_utc(9)).ok());
  expect_audit_ok();
}

TEST_F(SessionTest, SqlMetacharactersAreStoredLiterally) {
  make();
  const std::string code = "P'; DROP TABLE participant;--";
  const std::string reason = "Robert'); DELETE FROM audit_log; -- \"quoted\" %_ \\";
  Session s = enroll_one('X', code);
  EXPECT_EQ(s.code(), code);
  ASSERT_TRUE(withdraw_participant(db(), code, reason, common::virtual_utc(3), "test").ok());
  EXPECT_EQ(text("SELECT code FROM participant"), code);
  EXPECT_EQ(text("SELECT reason FROM withdrawal"), reason);
  EXPECT_EQ(count("SELECT count(*) FROM participant"), 1);
  EXPECT_GT(count("SELECT count(*) FROM audit_log"), 4);
  auto found = find_enrollment(db(), "P' OR '1'='1");
  EXPECT_FALSE(found.ok());
  expect_audit_ok();
}

TEST_F(SessionTest, CorrectionsAppendAndAreAudited) {
  make();
  Session s = enroll_one();
  auto t = s.begin_trial(common::virtual_utc(2));
  ASSERT_TRUE(t.ok());
  ASSERT_TRUE(s.end_trial(*t, {{"tct_s", 50, "s"}}, common::virtual_utc(3)).ok());
  const std::string key = trial_row_key(s.code(), t->task_id, t->trial_index);
  auto first = append_correction(db(), {"trial_metric", key, {{"tct_s", "52.5"}}, "stopwatch misread"}, common::virtual_utc(4), "test");
  ASSERT_TRUE(first.ok()) << first.error().message();
  EXPECT_EQ(first->at(0).old_value, "50");
  ASSERT_TRUE(append_correction(db(), {"trial_metric", key, {{"tct_s", "51"}}, "second look"}, common::virtual_utc(5), "test").ok());
  EXPECT_EQ(count("SELECT count(*) FROM correction"), 2);
  EXPECT_EQ(count("SELECT value FROM trial_metric"), 50);  // never overwritten
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE action = 'correction'"), 2);
  EXPECT_FALSE(append_correction(db(), {"trial_metric", key, {{"tct_s", "50"}}, ""}, common::virtual_utc(6), "test").ok());
  expect_audit_ok();
}

TEST_F(SessionTest, BadMetricsAreRefusedAndTheTrialStaysRunning) {
  make();
  Session s = enroll_one();
  auto t = s.begin_trial(common::virtual_utc(2));
  ASSERT_TRUE(t.ok());
  EXPECT_FALSE(s.end_trial(*t, {{"tct_s", std::nan(""), "s"}}, common::virtual_utc(3)).ok());
  EXPECT_FALSE(s.end_trial(*t, {{"TCT s", 1, "s"}}, common::virtual_utc(3)).ok());
  EXPECT_FALSE(s.end_trial(*t, {{"tct_s", 1, ""}}, common::virtual_utc(3)).ok());
  EXPECT_FALSE(s.end_trial(*t, {{"tct_s", 1, "s"}, {"tct_s", 2, "s"}}, common::virtual_utc(3)).ok());
  EXPECT_EQ(text("SELECT status FROM trial"), "running");
  EXPECT_EQ(count("SELECT count(*) FROM trial_metric"), 0);
  EXPECT_TRUE(s.end_trial(*t, {{"tct_s", 1, "s"}}, common::virtual_utc(3)).ok());
}

TEST_F(SessionTest, LoggerDecimatesChunksAndRoundTripsTelemetry) {
  make();
  Session s = enroll_one();
  auto t = s.begin_trial(common::virtual_utc(2));
  ASSERT_TRUE(t.ok());
  LoggerChannels channels(16, 2048);
  auto logger = Logger::start(db_path_, channels, {.telemetry_rate_Hz = 100, .chunk_samples = 10});
  ASSERT_TRUE(logger.ok());
  std::vector<TelemetrySample> expected;
  for (int k = 0; k < 1000; ++k) {
    TelemetrySample x;
    x.t_s = 0.001 * k;
    x.position_m = {0.001 * k, -0.5, 1e-9 * k};
    x.velocity_m_per_s = {1, 2, 3};
    x.force_commanded_N = {0.5, 0.125, -4};
    x.force_sent_N = {0.25, 0, -3.3};
    x.buttons = static_cast<std::uint32_t>(k % 3);
    if (k % 10 == 0) expected.push_back(x);
    channels.offer_sample({t->trial_id, x});
  }
  ASSERT_TRUE((*logger)->flush().ok());
  EXPECT_EQ(count("SELECT count(*) FROM telemetry_chunk"), 10);
  auto q = db().prepare("SELECT data, sample_count, rate_Hz, format FROM telemetry_chunk ORDER BY chunk_index");
  ASSERT_TRUE(q.ok());
  std::vector<TelemetrySample> got;
  while (*q->step()) {
    auto blob = q->column_blob(0);
    EXPECT_EQ(blob.size(), static_cast<std::size_t>(q->column_int(1)) * kTelemetryRecordBytes);
    auto records = decode_telemetry(q->column_text(3), blob, q->column_int(1));
    ASSERT_TRUE(records.ok());
    EXPECT_TRUE(records->has_force_commanded);
    EXPECT_EQ(q->column_double(2), 100.0);
    EXPECT_EQ(q->column_text(3), kTelemetryFormat);
    got.insert(got.end(), records->samples.begin(), records->samples.end());
  }
  EXPECT_EQ(got, expected);
  ASSERT_TRUE((*logger)->stop().ok());
  EXPECT_FALSE(decode_telemetry(kTelemetryFormat, std::vector<std::byte>(kTelemetryRecordBytes + 1), 1).ok());
}

TEST_F(SessionTest, DroppedEventsAndSamplesAreCountedAndStored) {
  make();
  Session s = enroll_one();
  auto t = s.begin_trial(common::virtual_utc(2));
  ASSERT_TRUE(t.ok());
  // Full rings before the logger runs: the producer counts what does not fit.
  LoggerChannels channels(2, 8);
  for (int k = 0; k < 5; ++k) channels.offer_event({t->trial_id, engine::Event{}});
  for (int k = 0; k < 100; ++k) {
    TelemetrySample x;
    x.t_s = 0.01 * k;
    channels.offer_sample({t->trial_id, x});
  }
  EXPECT_EQ(channels.events_dropped(), 3u);
  EXPECT_EQ(channels.samples_dropped(), 92u);
  auto logger = Logger::start(db_path_, channels, {.telemetry_rate_Hz = 100});
  ASSERT_TRUE(logger.ok());
  ASSERT_TRUE(s.end_trial(*t, {{"tct_s", 1, "s"}}, common::virtual_utc(3), [&] { return (*logger)->flush(); }).ok());
  EXPECT_EQ(count("SELECT sum(dropped_count) FROM telemetry_chunk"), 92);
  EXPECT_EQ(count("SELECT sum(sample_count) FROM telemetry_chunk"), 8);
  EXPECT_EQ(text("SELECT data_json FROM event WHERE kind = 'logger.events_dropped'"), "{\"count\":3}");
  EXPECT_EQ(count("SELECT count(*) FROM event WHERE kind <> 'logger.events_dropped'"), 2);
  ASSERT_TRUE((*logger)->stop().ok());
  EXPECT_EQ((*logger)->stats().samples_dropped, 92u);
}

TEST_F(SessionTest, TwoProcessesEnrollingConcurrentlyNeverShareASlotOrCode) {
  make([](nlohmann::json& j) { j["design"]["target_n"] = 40; });  // room for 12 per stratum
  db_.reset();
  constexpr int kPerProcess = 12;
  std::vector<pid_t> children;
  for (int c = 0; c < 2; ++c) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      auto db = store::open_study(db_path_);
      if (!db.ok()) ::_exit(3);
      for (int i = 0; i < kPerProcess; ++i) {
        EnrollRequest r;
        r.gender = i % 2 ? 'M' : 'F';
        r.age_years = 30;
        auto e = enroll(*db, protocol_, r, {common::system_utc_now(), "child" + std::to_string(c), system_code_source()});
        if (!e.ok()) {
          std::fprintf(stderr, "child %d: %s\n", c, e.error().message().c_str());
          ::_exit(4);
        }
      }
      ::_exit(0);
    }
    children.push_back(pid);
  }
  for (pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  }
  auto db = store::open_study(db_path_);
  ASSERT_TRUE(db.ok());
  db_.emplace(std::move(*db));
  EXPECT_EQ(count("SELECT count(*) FROM participant"), 2 * kPerProcess);
  EXPECT_EQ(count("SELECT count(DISTINCT code) FROM participant"), 2 * kPerProcess);
  EXPECT_EQ(count("SELECT count(*) FROM allocation WHERE participant_id IS NOT NULL"), 2 * kPerProcess);
  EXPECT_EQ(count("SELECT count(DISTINCT participant_id) FROM allocation WHERE participant_id IS NOT NULL"), 2 * kPerProcess);
  // Each stratum's revealed rows are exactly its first positions: no slot skipped or taken twice.
  EXPECT_EQ(count("SELECT count(*) FROM allocation a WHERE participant_id IS NOT NULL AND stratum_position > "
                  "(SELECT count(*) FROM allocation b WHERE b.stratum = a.stratum AND b.participant_id IS NOT NULL)"),
            0);
  EXPECT_EQ(count("SELECT count(DISTINCT subject) FROM audit_log WHERE action = 'enroll'"), 2 * kPerProcess);
  expect_audit_ok();
}

}  // namespace
}  // namespace heritage::study
