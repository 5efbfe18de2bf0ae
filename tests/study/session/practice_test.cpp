// Practice trials through the session API: the practice is offered first,
// run as trial_index 0 with trial.practice = 1, or declined once
// (Session::skip_practice, stored and audited) so that a resume does not
// offer it again; the counted trials are trial_index 1.. either way; exports
// and corrections never see a practice trial. Also the NASA-TLX presentation
// record stored with the response (table tlx_presentation, schema v2) and the
// v1 -> v2 migration of an existing study.
#include "study/export/export.hpp"
#include "study/session/correction.hpp"
#include "study/session/record_check.hpp"
#include "study/session/session.hpp"
#include "study/store/audit.hpp"
#include "study/store/migrations.hpp"
#include "tests/study/support/study_protocol_fixture.hpp"
#include "tests/study/support/tlx_test_data.hpp"

namespace heritage::study {
namespace {

class PracticeTest : public testing::StudyDbTest {
 protected:
  // Both tasks with a practice trial and one counted trial.
  void make(int trials = 1) {
    auto j = testing::small_protocol_json();
    for (auto& t : j["tasks"]) {
      t["trials"] = trials;
      t["practice_trial"] = true;
    }
    make_study(j);
  }
  void expect_audit_ok() {
    auto v = store::verify_audit(*db_);
    ASSERT_TRUE(v.ok());
    EXPECT_TRUE(v->ok()) << v->problem;
  }
  // Runs the next trial with a metric value that marks practice trials.
  TrialRef run_trial(Session& s, double at_s) {
    auto t = s.begin_trial(common::virtual_utc(at_s));
    EXPECT_TRUE(t.ok()) << t.error().message();
    const double tct = t->practice ? 9999.0 : 40.0 + t->trial_index;
    EXPECT_TRUE(s.end_trial(*t, {{"tct_s", tct, "s"}, {"error_rate_percent", 5, "percent"}}, common::virtual_utc(at_s + 1)).ok());
    return *t;
  }
  // Takes the first task's practice and declines the second's, then answers everything.
  void take_then_decline(Session& s) {
    const std::string a = s.condition().tasks[0].task_id, b = s.condition().tasks[1].task_id;
    EXPECT_TRUE(run_trial(s, 10).practice);
    EXPECT_FALSE(run_trial(s, 20).practice);
    ASSERT_TRUE(s.skip_practice(b, common::virtual_utc(30)).ok());
    EXPECT_FALSE(run_trial(s, 40).practice);
    ASSERT_EQ(s.state(), SessionState::questionnaires);
    for (const auto& task : {a, b}) {
      const auto p = presentation_for_test();
      ASSERT_TRUE(s.record_tlx(task, response_for(p), common::virtual_utc(50), p).ok());
      ASSERT_TRUE(s.record_realism(task, 5, common::virtual_utc(51)).ok());
    }
    ASSERT_TRUE(s.complete(common::virtual_utc(52)).ok());
  }
};

TEST_F(PracticeTest, PracticeIsOfferedFirstRunAsPracticeOrDeclinedOnce) {
  make();
  Session s = enroll_one();
  const std::string a = s.condition().tasks[0].task_id, b = s.condition().tasks[1].task_id;
  auto next = s.next();
  ASSERT_TRUE(next.ok());
  EXPECT_EQ(next->kind, NextStep::Kind::trial);
  EXPECT_EQ(next->trial_index, 0);
  EXPECT_TRUE(next->practice);

  // Declining another task's practice, or one that is not next, is refused and writes nothing.
  auto wrong = s.skip_practice(b, common::virtual_utc(2));
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.error().exit_code(), 2);
  EXPECT_EQ(s.state(), SessionState::created);

  // Task a: the practice is run; it is logged as practice.
  const TrialRef practice = run_trial(s, 10);
  EXPECT_TRUE(practice.practice);
  EXPECT_EQ(practice.trial_index, 0);
  EXPECT_EQ(count("SELECT practice FROM trial WHERE id = " + std::to_string(practice.trial_id)), 1);
  next = s.next();
  ASSERT_TRUE(next.ok());
  EXPECT_EQ(next->trial_index, 1);
  EXPECT_FALSE(next->practice);
  auto late = s.skip_practice(a, common::virtual_utc(15));
  ASSERT_FALSE(late.ok());
  EXPECT_NE(late.error().message().find("already done or declined"), std::string::npos) << late.error().message();
  EXPECT_EQ(run_trial(s, 20).trial_index, 1);

  // Task b: declined. Stored and audited; the next trial is the counted one.
  next = s.next();
  ASSERT_TRUE(next.ok());
  EXPECT_EQ(next->task_position, 1);
  EXPECT_TRUE(next->practice);
  ASSERT_TRUE(s.skip_practice(b, common::virtual_utc(30)).ok());
  EXPECT_EQ(count("SELECT count(*) FROM practice_skip"), 1);
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE action = 'practice_skipped'"), 1);
  EXPECT_FALSE(s.skip_practice(b, common::virtual_utc(31)).ok());
  EXPECT_EQ(count("SELECT count(*) FROM practice_skip"), 1);

  // A fresh process resumes: the declined practice is not offered again.
  auto again = Session::open(*db_, protocol_, s.code(), "test");
  ASSERT_TRUE(again.ok());
  auto report = again->resume(common::virtual_utc(32));
  ASSERT_TRUE(report.ok());
  EXPECT_EQ(report->next.task_position, 1);
  EXPECT_EQ(report->next.trial_index, 1);
  EXPECT_FALSE(report->next.practice);
  const TrialRef counted = run_trial(*again, 40);
  EXPECT_EQ(counted.task_id, b);
  EXPECT_EQ(counted.trial_index, 1);
  EXPECT_FALSE(counted.practice);
  EXPECT_EQ(again->state(), SessionState::questionnaires);
  EXPECT_EQ(count("SELECT count(*) FROM trial WHERE task = '" + b + "' AND trial_index = 0"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM trial WHERE practice = 1"), 1);
  expect_audit_ok();
}

TEST_F(PracticeTest, DecliningTheFirstTasksPracticeStartsTheSession) {
  make(2);
  Session s = enroll_one();
  const std::string a = s.condition().tasks[0].task_id;
  ASSERT_TRUE(s.skip_practice(a, common::virtual_utc(2)).ok());
  EXPECT_EQ(s.state(), SessionState::task);
  EXPECT_EQ(s.step_index(), 0);
  auto next = s.next();
  ASSERT_TRUE(next.ok());
  EXPECT_EQ(next->trial_index, 1);
  EXPECT_EQ(run_trial(s, 3).trial_index, 1);
  EXPECT_EQ(run_trial(s, 5).trial_index, 2);  // the task's two counted trials are 1 and 2
  EXPECT_EQ(s.step_index(), 1);
  // A protocol without practice has nothing to decline.
  auto j = testing::small_protocol_json();
  const Protocol plain = testing::load_or_die(testing::write_protocol(scratch() / "plain", j));
  auto db = store::open_study(scratch() / "plain.db");
  EXPECT_FALSE(db.ok());  // no such study: created next
  ASSERT_TRUE(testing::create_test_study(scratch() / "plain.db", plain).ok());
  auto pdb = store::open_study(scratch() / "plain.db");
  ASSERT_TRUE(pdb.ok());
  auto p = Session::enroll(*pdb, plain, {'M', 30, false, std::nullopt}, {common::virtual_utc(1), "test", seeded_code_source(3)});
  ASSERT_TRUE(p.ok());
  auto refused = p->skip_practice(p->condition().tasks[0].task_id, common::virtual_utc(2));
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message().find("no practice trial"), std::string::npos) << refused.error().message();
  EXPECT_EQ(p->state(), SessionState::created);
}

TEST_F(PracticeTest, ExportsAndCorrectionsNeverCountAPracticeTrial) {
  make();
  Session taker = enroll_one(5);
  take_then_decline(taker);
  // A second participant declines both practices.
  Session decliner = enroll_one(6);
  for (int k = 0; k < 2; ++k) {
    ASSERT_TRUE(decliner.skip_practice(decliner.condition().tasks[static_cast<std::size_t>(k)].task_id, common::virtual_utc(60 + 2 * k)).ok());
    EXPECT_FALSE(run_trial(decliner, 61 + 2 * k).practice);
  }
  EXPECT_EQ(count("SELECT count(*) FROM trial WHERE practice = 1 AND status = 'completed'"), 1);

  auto data = load_export_data(*db_);
  ASSERT_TRUE(data.ok()) << data.error().message();
  ASSERT_EQ(data->participants.size(), 2u);
  for (const auto& p : data->participants)
    for (const auto& t : p.tasks) {
      ASSERT_EQ(t.trials.size(), 1u) << p.code << " " << t.task_id;
      EXPECT_EQ(t.trials[0].trial_index, 1);
      EXPECT_LT(t.trials[0].metrics.at("tct_s").first, 1000.0) << "the practice trial's metrics were exported";
    }
  const std::string csv = to_csv(long_table(*data));
  EXPECT_EQ(csv.find("9999"), std::string::npos);
  EXPECT_EQ(to_json(*data).find("9999"), std::string::npos);

  // The practice trial is not a correctable cell.
  auto c = append_correction(*db_, {"trial_metric", taker.code() + "/" + taker.condition().tasks[0].task_id + "/0", {{"tct_s", "12"}}, "typo"},
                             common::virtual_utc(100), "test");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().exit_code(), 2);
  EXPECT_NE(c.error().message().find("practice trial"), std::string::npos) << c.error().message();
  EXPECT_EQ(count("SELECT count(*) FROM correction"), 0);
  expect_audit_ok();
}

TEST_F(PracticeTest, TlxPresentationIsStoredAndAuditedWithTheResponse) {
  make();
  Session s = enroll_one();
  take_then_decline(s);
  const std::string a = s.condition().tasks[0].task_id;
  EXPECT_EQ(count("SELECT count(*) FROM tlx_presentation"), 30);
  EXPECT_EQ(count("SELECT count(DISTINCT pair_index) FROM tlx_presentation WHERE task = '" + a + "'"), 15);
  const auto p = presentation_for_test();
  for (int k = 0; k < kTlxPairs; ++k) {
    const auto& pair = p.pairs[static_cast<std::size_t>(k)];
    auto q = db_->prepare("SELECT pair_index, left_item, right_item, chosen, order_seed FROM tlx_presentation "
                          "WHERE task = ?1 AND position = ?2");
    ASSERT_TRUE(q.ok());
    q->bind(1, a).bind(2, k + 1);
    ASSERT_TRUE(*q->step());
    EXPECT_EQ(q->column_int(0), pair.pair_index);
    EXPECT_EQ(q->column_text(1), kTlxNames[static_cast<std::size_t>(pair.left)]);
    EXPECT_EQ(q->column_text(2), kTlxNames[static_cast<std::size_t>(pair.right)]);
    EXPECT_EQ(q->column_text(3), kTlxNames[static_cast<std::size_t>(p.chosen[static_cast<std::size_t>(k)])]);
    EXPECT_EQ(q->column_text(4), "18364758544493064720");
  }
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE action = 'tlx_presentation'"), 2);
  auto q = db_->prepare("SELECT details_json FROM audit_log WHERE action = 'tlx_presentation' ORDER BY seq LIMIT 1");
  ASSERT_TRUE(q.ok());
  ASSERT_TRUE(*q->step());
  const auto details = nlohmann::json::parse(q->column_text(0));
  EXPECT_EQ(details["task"], a);
  ASSERT_EQ(details["pairs"].size(), 15u);
  EXPECT_EQ(details["pairs"][1][0], p.pairs[1].pair_index);
  EXPECT_EQ(details["pairs"][1][1], kTlxNames[static_cast<std::size_t>(p.pairs[1].left)]);
  // The JSON export carries the comparisons as shown; a protocol's order is what an analysis of side bias needs.
  auto data = load_export_data(*db_);
  ASSERT_TRUE(data.ok()) << data.error().message();
  const auto j = nlohmann::json::parse(to_json(*data));
  for (const auto& task : j["participants"][0]["tasks"]) {
    const auto& shown = task["nasa_tlx_presentation"];
    ASSERT_TRUE(shown.is_object()) << task.dump();
    EXPECT_EQ(shown["order_seed"], "18364758544493064720");
    ASSERT_EQ(shown["comparisons"].size(), 15u);
    for (int k = 0; k < kTlxPairs; ++k) {
      const auto& c = shown["comparisons"][static_cast<std::size_t>(k)];
      EXPECT_EQ(c["position"], k + 1);
      EXPECT_EQ(c["pair"], p.pairs[static_cast<std::size_t>(k)].pair_index);
      EXPECT_EQ(c["left"], kTlxNames[static_cast<std::size_t>(p.pairs[static_cast<std::size_t>(k)].left)]);
      EXPECT_EQ(c["chosen"], kTlxNames[static_cast<std::size_t>(p.chosen[static_cast<std::size_t>(k)])]);
    }
  }
  expect_audit_ok();
}

TEST_F(PracticeTest, BadTlxPresentationIsRefusedAndNothingIsStored) {
  make();
  Session s = enroll_one();
  for (int k = 0; k < 2; ++k) {
    ASSERT_TRUE(s.skip_practice(s.condition().tasks[static_cast<std::size_t>(k)].task_id, common::virtual_utc(2 + 2 * k)).ok());
    run_trial(s, 3 + 2 * k);
  }
  ASSERT_EQ(s.state(), SessionState::questionnaires);
  const std::string task = s.condition().tasks[0].task_id;
  const auto good = presentation_for_test();
  const TlxResponse response = response_for(good);
  struct Case {
    const char* why;
    std::function<void(TlxPresentationRecord&, TlxResponse&)> change;
    const char* says;
  };
  const std::vector<Case> cases = {
      {"a pair twice", [](TlxPresentationRecord& p, TlxResponse&) { p.pairs[3] = p.pairs[2]; p.chosen[3] = p.chosen[2]; }, "shown twice"},
      {"pair index out of range", [](TlxPresentationRecord& p, TlxResponse&) { p.pairs[0].pair_index = 15; }, "outside 0..14"},
      {"sides of another pair", [](TlxPresentationRecord& p, TlxResponse&) { p.pairs[4].left = p.pairs[4].right; }, "are not the pair"},
      {"a choice not shown", [](TlxPresentationRecord& p, TlxResponse&) {
         for (int d = 0; d < kTlxDimensions; ++d)
           if (static_cast<TlxDimension>(d) != p.pairs[5].left && static_cast<TlxDimension>(d) != p.pairs[5].right) {
             p.chosen[5] = static_cast<TlxDimension>(d);
             break;
           }
       }, "not one of the sides"},
      {"choices that give other weights", [](TlxPresentationRecord& p, TlxResponse&) {
         p.chosen[6] = p.chosen[6] == p.pairs[6].left ? p.pairs[6].right : p.pairs[6].left;
       }, "do not give the response's weights"},
      {"a raw TLX with comparisons", [](TlxPresentationRecord&, TlxResponse& r) { r.weights.reset(); }, ""},
  };
  for (const auto& c : cases) {
    TlxPresentationRecord p = good;
    TlxResponse r = response;
    c.change(p, r);
    auto st = s.record_tlx(task, r, common::virtual_utc(10), p);
    ASSERT_FALSE(st.ok()) << c.why;
    EXPECT_EQ(st.error().exit_code(), 2) << c.why;
    EXPECT_NE(st.error().message().find(c.says), std::string::npos) << c.why << ": " << st.error().message();
    EXPECT_EQ(count("SELECT count(*) FROM questionnaire_response"), 0) << c.why;
    EXPECT_EQ(count("SELECT count(*) FROM tlx_presentation"), 0) << c.why;
  }
  // If storing the presentation fails, the response is not stored either (one transaction).
  ASSERT_TRUE(db_->exec("CREATE TEMP TRIGGER refuse BEFORE INSERT ON tlx_presentation WHEN NEW.position = 15 "
                        "BEGIN SELECT RAISE(ABORT, 'refused by the test'); END").ok());
  auto failed = s.record_tlx(task, response, common::virtual_utc(11), good);
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(count("SELECT count(*) FROM questionnaire_response"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM tlx_presentation"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE action = 'tlx_presentation'"), 0);
  ASSERT_TRUE(db_->exec("DROP TRIGGER temp.refuse").ok());
  ASSERT_TRUE(s.record_tlx(task, response, common::virtual_utc(12), good).ok());
  EXPECT_EQ(count("SELECT count(*) FROM tlx_presentation"), 15);
  expect_audit_ok();
}

TEST_F(PracticeTest, VerifyChecksThePresentationsAndDeclinedPracticesAgainstTheirAuditRows) {
  make();
  Session s = enroll_one();
  take_then_decline(s);
  const std::string a = s.condition().tasks[0].task_id, b = s.condition().tasks[1].task_id;
  auto v = verify_session_records(*db_);
  ASSERT_TRUE(v.ok()) << v.error().message();
  EXPECT_TRUE(v->ok()) << *v->problem;
  EXPECT_EQ(v->tlx_presentations, 2);
  EXPECT_EQ(v->practice_skips, 1);
  const std::string verify = testing::heritage_bin().string() + " study verify --db " + db_path_.string() + " 2>&1";
  auto cli = testing::run_command(verify);
  EXPECT_EQ(cli.exit_code, 0) << cli.output;
  EXPECT_NE(cli.output.find("session records: ok (2 NASA-TLX presentations, 1 declined practice trials"), std::string::npos) << cli.output;

  // The rows are append-only; with the guard removed, an edited choice or a removed skip is found.
  EXPECT_FALSE(db_->exec("UPDATE tlx_presentation SET chosen = left_item WHERE position = 1").ok());
  EXPECT_FALSE(db_->exec("DELETE FROM practice_skip").ok());
  auto problem = [&] {
    auto r = verify_session_records(*db_);
    EXPECT_TRUE(r.ok());
    return r.ok() && r->problem ? *r->problem : std::string();
  };
  ASSERT_TRUE(db_->exec("DROP TRIGGER tlx_presentation_no_update; DROP TRIGGER practice_skip_no_delete").ok());
  ASSERT_TRUE(db_->exec("UPDATE tlx_presentation SET chosen = CASE WHEN chosen = left_item THEN right_item ELSE left_item END "
                        "WHERE position = 4 AND task = '" + b + "'").ok());
  EXPECT_NE(problem().find("presentation of " + s.code() + "/" + b + " differs from its audit row"), std::string::npos) << problem();
  cli = testing::run_command(verify);
  EXPECT_EQ(cli.exit_code, 1) << cli.output;
  EXPECT_NE(cli.output.find("session records: BROKEN"), std::string::npos) << cli.output;
  ASSERT_TRUE(db_->exec("UPDATE tlx_presentation SET chosen = CASE WHEN chosen = left_item THEN right_item ELSE left_item END "
                        "WHERE position = 4 AND task = '" + b + "'").ok());
  EXPECT_EQ(problem(), "");
  ASSERT_TRUE(db_->exec("DELETE FROM practice_skip").ok());
  EXPECT_NE(problem().find("declined practice of " + s.code() + "/" + b + " is audited"), std::string::npos) << problem();
  ASSERT_TRUE(db_->exec("INSERT INTO practice_skip (session_id, task, at_utc) SELECT id, '" + a + "', '2026-01-01T00:00:00Z' FROM session").ok());
  EXPECT_NE(problem().find("declined practice of " + s.code() + "/" + a + " has no audit row"), std::string::npos) << problem();
}

TEST_F(PracticeTest, AVersion1StudyIsMigratedOnOpenAndKeepsItsData) {
  make();
  Session s = enroll_one();
  run_trial(s, 10);
  const std::string code = s.code();
  db_.reset();
  {
    // Take the study back to schema v1 (as written by the previous release).
    auto raw = store::Database::open(db_path_, store::OpenOptions{});
    ASSERT_TRUE(raw.ok()) << raw.error().message();
    ASSERT_TRUE(raw->exec("DROP TABLE analysis_plan_seal; DROP TABLE row_chain; DROP TABLE session_environment; DROP TABLE task_abort; "
                          "DROP TABLE practice_skip; "
                          "DROP TABLE tlx_presentation; DELETE FROM schema_version WHERE version >= 2").ok());
    EXPECT_EQ(*store::schema_version(*raw), 1);
  }
  auto db = store::open_study(db_path_);
  ASSERT_TRUE(db.ok()) << db.error().message();
  db_.emplace(std::move(*db));
  EXPECT_EQ(*store::schema_version(*db_), store::latest_schema_version());
  EXPECT_GE(store::latest_schema_version(), 2);
  EXPECT_EQ(count("SELECT count(*) FROM trial WHERE practice = 1"), 1);
  auto again = Session::open(*db_, protocol_, code, "test");
  ASSERT_TRUE(again.ok());
  ASSERT_TRUE(again->resume(common::virtual_utc(20)).ok());
  EXPECT_EQ(run_trial(*again, 21).trial_index, 1);
  ASSERT_TRUE(again->skip_practice(again->condition().tasks[1].task_id, common::virtual_utc(30)).ok());
  expect_audit_ok();
}

}  // namespace
}  // namespace heritage::study
