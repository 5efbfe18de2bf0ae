// The session app's controller, headless (no window, no GL, no display):
// a participant's trials, questionnaires, a declined practice, an aborted
// task, an aborted session and a withdrawal, run through SessionController
// with the real servo thread on the mouse device (or the simulated Touch),
// and what they leave in the study database.
#include "study/app/session_controller.hpp"

#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "study/session/trial_metrics.hpp"
#include "tests/study/support/study_protocol_fixture.hpp"

namespace heritage::testing {
namespace {

using study::app::DeviceChoice;
using study::app::DeviceLink;
using study::app::Phase;
using study::app::SessionController;

// Records the controller's calls, and names a display flag for every trial.
class RecordingHooks final : public study::app::SessionHooks {
 public:
  common::Status task_ahead(std::size_t position) override {
    calls.push_back("task_ahead " + std::to_string(position));
    return {};
  }
  void trial_starting(std::size_t position) override { calls.push_back("trial_starting " + std::to_string(position)); }
  std::vector<study::app::SessionFlag> display_flags() const override { return {study::app::SessionFlag::stereo_preview}; }
  void step_changed() override { calls.push_back("step_changed"); }
  std::vector<std::string> calls;
};

class SessionControllerTest : public HeritageTest {
 protected:
  // A study of `protocol_file` (under protocols/) with two participants: one per arm.
  void make_study(const std::string& protocol_file) {
    protocol_ = load_or_die(source_dir() / "protocols" / protocol_file);
    db_path_ = scratch() / "study.db";
    ASSERT_TRUE(create_test_study(db_path_, protocol_).ok());
    auto db = study::store::open_study(db_path_);
    ASSERT_TRUE(db.ok()) << db.error().message();
    for (int i = 0; i < 2; ++i) {
      study::EnrollRequest r;
      r.gender = 'F';
      auto e = study::enroll(*db, protocol_, r, {common::virtual_utc(1 + i), "test", study::seeded_code_source(7)});
      ASSERT_TRUE(e.ok()) << e.error().message();
      codes_.push_back(e->code);
    }
  }

  // Opens the session of the participant in the visual-only (or multimodal)
  // arm, starts its servo thread and goes to the first step.
  void start(bool haptics, study::app::SessionHooks* hooks = nullptr) {
    for (const std::string& code : codes_) {
      auto c = SessionController::open(db_path_, code, progress_);
      ASSERT_TRUE(c.ok()) << c.error().message();
      if ((*c)->haptics() == haptics) controller_ = std::move(c).value();
    }
    ASSERT_TRUE(controller_) << "no participant in that arm";
    ASSERT_TRUE(controller_->resume().ok());
    DeviceChoice choice;
    choice.haptics = haptics;
    choice.libhd = (scratch() / "no-libHD.so").string();  // no OpenHaptics runtime: the simulated Touch
    choice.allow_simulated = controller_->protocol().haptics.allow_simulated_device;
    choice.protocol_id = controller_->protocol().id;
    choice.first_scene = &controller_->tasks().front().scene;
    auto link = DeviceLink::choose(choice, log_);
    ASSERT_TRUE(link.ok()) << link.error().message();
    link_ = std::move(link).value();
    const study::app::ServoOptions servo{db_path_, controller_->protocol().telemetry_rate_Hz, true};
    ASSERT_TRUE(link_->start(servo).ok());
    controller_->attach(*link_, hooks);
    ASSERT_TRUE(controller_->advance().ok());
  }

  void TearDown() override {
    if (link_) {
      EXPECT_TRUE(link_->shutdown().ok());
    }
    HeritageTest::TearDown();
  }

  std::string query_text(const std::string& sql) {
    auto db = study::store::open_study(db_path_);
    EXPECT_TRUE(db.ok());
    auto q = db->prepare(sql);
    EXPECT_TRUE(q.ok()) << sql;
    auto row = q->step();
    EXPECT_TRUE(row.ok() && *row) << sql;
    return q->column_text(0);
  }
  std::int64_t query_int(const std::string& sql) { return std::stoll(query_text(sql)); }

  // Answers the questionnaires the controller asks for, as a participant would.
  void answer_questionnaires() {
    while (controller_->phase() == Phase::questionnaire) {
      const auto instrument = controller_->next().pending.front().second;
      if (instrument == study::Questionnaire::nasa_tlx) {
        study::TlxResponse t;
        for (auto& v : t.ratings) v = 50;
        std::array<study::TlxDimension, 15> choices{};
        const auto pairs = study::tlx_pairs();
        for (std::size_t k = 0; k < 15; ++k) choices[k] = pairs[k].first;
        t.weights = *study::tlx_weights_from_choices(choices);
        ASSERT_TRUE(controller_->record_tlx(t, std::nullopt).ok());
      } else {
        ASSERT_TRUE(controller_->record_realism(5).ok());
      }
    }
  }

  common::Log log_ = common::Log::to_stderr();
  std::ostringstream out_;
  study::app::Progress progress_{out_};
  study::Protocol protocol_;
  std::filesystem::path db_path_;
  std::vector<std::string> codes_;
  std::unique_ptr<SessionController> controller_;
  std::unique_ptr<DeviceLink> link_;
};

TEST_F(SessionControllerTest, RunsEveryTrialAndQuestionnaireToComplete) {
  make_study("session-test.json");
  start(false);
  ASSERT_EQ(controller_->trials_total(), 2);
  for (int task = 0; task < 2; ++task) {
    ASSERT_EQ(controller_->phase(), Phase::instructions) << out_.str();
    ASSERT_EQ(controller_->task_position(), task);
    ASSERT_TRUE(controller_->start_from_instructions(false).ok());
    ASSERT_EQ(controller_->phase(), Phase::trial);
    ASSERT_TRUE(controller_->trial().has_value());
    ASSERT_NE(controller_->world(), nullptr);
    EXPECT_EQ(query_text("SELECT status FROM trial WHERE id = " + std::to_string(controller_->trial()->trial_id)),
              "running");
    controller_->camera_check();
    ASSERT_TRUE(controller_->finish_trial(true).ok());
    EXPECT_FALSE(controller_->trial().has_value());
    EXPECT_EQ(controller_->world(), nullptr);
  }
  EXPECT_EQ(controller_->trials_done(), 2);
  ASSERT_EQ(controller_->phase(), Phase::questionnaire);
  answer_questionnaires();
  EXPECT_EQ(controller_->phase(), Phase::done);
  EXPECT_EQ(controller_->session().state(), study::SessionState::complete);
  EXPECT_EQ(query_int("SELECT count(*) FROM trial WHERE status = 'completed'"), 2);
  EXPECT_EQ(query_int("SELECT count(*) FROM questionnaire_response WHERE instrument = 'realism_likert7'"), 2);
  // Each committed metric carries the unit its task's table declares.
  for (const auto& [task, table] : {std::pair{std::string("glazing"), std::vector<study::MetricSpec>(
                                                                         study::kGlazingMetrics.begin(),
                                                                         study::kGlazingMetrics.end())},
                                    std::pair{std::string("embroidery"), std::vector<study::MetricSpec>(
                                                                            study::kEmbroideryMetrics.begin(),
                                                                            study::kEmbroideryMetrics.end())}}) {
    const std::string trial = "(SELECT id FROM trial WHERE task = '" + task + "')";
    for (const study::MetricSpec& m : table)
      EXPECT_EQ(query_text("SELECT unit FROM trial_metric WHERE trial_id = " + trial + " AND name = '" +
                           std::string(m.name) + "'"),
                m.unit)
          << task << " " << m.name;
    // The table's metrics, ended_by_experimenter and servo_overruns (the servo ticks of the trial that overran).
    EXPECT_EQ(query_int("SELECT count(*) FROM trial_metric WHERE trial_id = " + trial), table.size() + 2);
    EXPECT_EQ(query_text("SELECT unit FROM trial_metric WHERE trial_id = " + trial + " AND name = 'servo_overruns'"), "1");
    EXPECT_EQ(query_text("SELECT value FROM trial_metric WHERE trial_id = " + trial +
                         " AND name = 'ended_by_experimenter'"),
              "1.0");
  }
  EXPECT_EQ(query_int("SELECT count(*) FROM event WHERE kind = 'camera_check'"), 2);
  EXPECT_EQ(query_int("SELECT count(*) FROM event WHERE kind = 'session_flag'"), 0) << "visual-only, no hooks";
  EXPECT_NE(out_.str().find("heritage session: complete\n"), std::string::npos) << out_.str();
}

TEST_F(SessionControllerTest, TheHooksRunAtEachStepAndTheirFlagsAreLogged) {
  make_study("session-test.json");
  RecordingHooks hooks;
  start(true, &hooks);
  EXPECT_TRUE(link_->simulated());
  ASSERT_TRUE(controller_->start_from_instructions(false).ok());
  ASSERT_TRUE(controller_->finish_trial(true).ok());
  EXPECT_EQ(hooks.calls, (std::vector<std::string>{"task_ahead 0", "step_changed", "trial_starting 0", "step_changed",
                                                   "task_ahead 1", "step_changed"}));
  // The display's flag, then the simulated Touch's.
  EXPECT_EQ(query_int("SELECT count(*) FROM event WHERE kind = 'session_flag'"), 2);
}

TEST_F(SessionControllerTest, AbortTaskEndsTheTrialAndGoesOnWithTheNextTask) {
  make_study("session-test.json");
  start(false);
  ASSERT_TRUE(controller_->start_from_instructions(false).ok());
  const std::string task = controller_->task().condition.task_id;
  const std::int64_t trial = controller_->trial()->trial_id;
  ASSERT_TRUE(controller_->abort_task("the participant asked to skip it").ok());
  EXPECT_EQ(controller_->phase(), Phase::instructions);
  EXPECT_EQ(controller_->task_position(), 1);
  EXPECT_EQ(controller_->trials_total(), 1) << "the aborted task's trial no longer counts";
  EXPECT_EQ(query_text("SELECT status FROM trial WHERE id = " + std::to_string(trial)), "aborted");
  EXPECT_EQ(query_text("SELECT reason FROM task_abort WHERE task = '" + task + "'"), "the participant asked to skip it");
  // The other task still runs, and only its questionnaires are asked.
  ASSERT_TRUE(controller_->start_from_instructions(false).ok());
  ASSERT_TRUE(controller_->finish_trial(false).ok());
  answer_questionnaires();
  EXPECT_EQ(controller_->session().state(), study::SessionState::complete);
  EXPECT_EQ(query_int("SELECT count(*) FROM questionnaire_response WHERE task = '" + task + "'"), 0);
}

TEST_F(SessionControllerTest, WithdrawDuringATrialEndsTheSessionForGood) {
  make_study("session-test.json");
  start(false);
  ASSERT_TRUE(controller_->start_from_instructions(false).ok());
  const std::int64_t trial = controller_->trial()->trial_id;
  ASSERT_TRUE(controller_->end_session(SessionController::End::withdraw, "felt unwell").ok());
  EXPECT_EQ(controller_->phase(), Phase::done);
  EXPECT_EQ(controller_->session().state(), study::SessionState::withdrawn);
  EXPECT_FALSE(controller_->trial().has_value());
  EXPECT_EQ(query_text("SELECT status FROM trial WHERE id = " + std::to_string(trial)), "aborted");
  EXPECT_EQ(query_text("SELECT reason FROM withdrawal"), "felt unwell");
  const std::string code = controller_->session().code();
  auto again = SessionController::open(db_path_, code, progress_);
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.error().message().find("already withdrawn"), std::string::npos) << again.error().message();
}

TEST_F(SessionControllerTest, AbortFromTheInstructionsEndsTheSessionAborted) {
  make_study("session-test.json");
  start(true);
  ASSERT_EQ(controller_->phase(), Phase::instructions);
  ASSERT_TRUE(controller_->end_session(SessionController::End::abort, "the device failed").ok());
  EXPECT_EQ(controller_->phase(), Phase::done);
  EXPECT_EQ(controller_->session().state(), study::SessionState::aborted);
  EXPECT_EQ(query_int("SELECT count(*) FROM trial"), 0);
}

TEST_F(SessionControllerTest, ADeclinedPracticeIsRecordedAndTheCountedTrialStarts) {
  make_study("session-test-practice.json");
  start(false);
  ASSERT_EQ(controller_->phase(), Phase::instructions);
  ASSERT_TRUE(controller_->next().practice);
  const int total = controller_->trials_total();
  const std::string task = controller_->task().condition.task_id;
  ASSERT_TRUE(controller_->start_from_instructions(true).ok());
  ASSERT_EQ(controller_->phase(), Phase::trial);
  EXPECT_FALSE(controller_->trial()->practice);
  EXPECT_EQ(controller_->trials_total(), total - 1);
  EXPECT_EQ(query_int("SELECT count(*) FROM practice_skip WHERE task = '" + task + "'"), 1);
  ASSERT_TRUE(controller_->finish_trial(true).ok());
  // The next task's practice, taken this time, is flagged.
  ASSERT_TRUE(controller_->next().practice);
  ASSERT_TRUE(controller_->start_from_instructions(false).ok());
  EXPECT_TRUE(controller_->trial()->practice);
  ASSERT_TRUE(controller_->finish_trial(true).ok());
  EXPECT_EQ(query_int("SELECT count(*) FROM event WHERE kind = 'session_flag'"), 1);
}

}  // namespace
}  // namespace heritage::testing
