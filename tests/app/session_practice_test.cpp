// The practice trial and the NASA-TLX presentation record in `heritage
// session run`, end to end: with protocols/session-test-practice.json (a
// practice trial before each task, glazing first, each trial ending by its
// 3 s time limit) the participant, driven by xdotool keys in a private Xvfb,
// takes the glazing practice and declines the embroidery one, then answers
// the questionnaires. The database must then hold the practice trial as
// practice (trial.practice = 1, its session_flag event), the declined one as
// a practice_skip row and no trial, the counted trials as trial_index 1, the
// 15 comparisons of each TLX in the order and sides shown with the keys'
// choices, their audit rows; `study verify` passes and the export has only
// the counted trials.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "study/app/ui/tlx_pair_order.hpp"
#include "study/store/database.hpp"
#include "study/store/study_store.hpp"
#include "tests/app/x_session_driver.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::testing {
namespace {

void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }


class SessionPracticeE2E : public XSessionTest {
 protected:
  void SetUp() override {
    XSessionTest::SetUp();
    if (set_up_failed()) return;
    std::string failure;  // one block of the gender stratum: one of each arm
    for (const auto& e : init_and_enroll(source_dir() / "protocols/session-test-practice.json", db_, 2, failure))
      if (e.arm == "visual_only") code_ = e.code;
    ASSERT_TRUE(failure.empty()) << failure;
    ASSERT_FALSE(code_.empty());
  }

  // The instructions screen: Left/Right choose practice/start, Enter confirms.
  void choose(Process& app, const std::string& line, const char* side) {
    ASSERT_TRUE(app.wait_line(line, 60)) << app.output();
    sleep_s(0.3);
    xdo_->tap(side);
    xdo_->tap("Return");
  }

  std::string code_;
};

TEST_F(SessionPracticeE2E, PracticeTakenForOneTaskAndDeclinedForTheOther) {
  auto app = std::make_unique<Process>(
      std::vector<std::string>{heritage_bin().string(), "session", "run", "--db", db_.string(), "--participant", code_,
                               "--size", "480x320", "--no-console"},
      x_->display());
  ASSERT_TRUE(app->wait_line("instructions glazing 0 (practice offered)", 60)) << app->output();
  const std::string window = xdo_->find_window("Heritage - participant", 10);
  ASSERT_FALSE(window.empty());
  xdo_->run("windowfocus --sync " + window);
  ASSERT_TRUE(xdo_->move(window, 240, 160));

  // Glazing: the practice first, then the instructions again for the counted trial.
  choose(*app, "instructions glazing 0 (practice offered)", "Left");
  ASSERT_TRUE(app->wait_line("trial glazing 0 started", 30)) << app->output();
  ASSERT_TRUE(app->wait_line("trial glazing 0 committed", 30)) << app->output();
  ASSERT_TRUE(app->wait_line("instructions glazing 1", 30)) << app->output();
  sleep_s(0.3);
  xdo_->tap("Return");
  ASSERT_TRUE(app->wait_line("trial glazing 1 started", 30)) << app->output();
  ASSERT_TRUE(app->wait_line("trial glazing 1 committed", 30)) << app->output();
  // Embroidery: "Start the task" declines the practice and starts the counted trial at once.
  choose(*app, "instructions embroidery 0 (practice offered)", "Right");
  ASSERT_TRUE(app->wait_line("practice declined embroidery", 30)) << app->output();
  ASSERT_TRUE(app->wait_line("trial embroidery 1 started", 30)) << app->output();
  ASSERT_TRUE(app->wait_line("trial embroidery 1 committed", 30)) << app->output();

  // NASA-TLX and realism per task (glazing first), by keyboard. In the
  // comparisons, position k (0-based) is answered Right when k % 3 == 0, else Left.
  for (int q = 0; q < 4; ++q) {
    ASSERT_TRUE(app->wait_line("heritage session: questionnaire", 30, q)) << app->output();
    sleep_s(0.3);
    if (q % 2 == 0) {
      for (int s = 0; s < 6; ++s) {
        xdo_->tap(s % 2 ? "Right" : "Left");
        xdo_->tap("Return");
      }
      xdo_->tap("Return");
      for (int k = 0; k < 15; ++k) xdo_->tap(k % 3 ? "Left" : "Right");
      xdo_->tap("Return");
    } else {
      xdo_->tap("Right");
      xdo_->tap("Return");
    }
    ASSERT_TRUE(app->wait_line("heritage session: recorded", 30, q)) << app->output();
  }
  ASSERT_TRUE(app->wait_line("heritage session: complete", 30)) << app->output();
  ASSERT_EQ(app->wait_exit(30), 0) << app->output();

  // The trials: the glazing practice (logged as practice), no embroidery practice, the counted trials as index 1.
  EXPECT_EQ(count("SELECT count(*) FROM trial"), 3);
  EXPECT_EQ(count("SELECT count(*) FROM trial WHERE task = 'glazing' AND trial_index = 0 AND practice = 1 AND status = 'completed'"), 1);
  EXPECT_EQ(count("SELECT count(*) FROM trial WHERE trial_index = 1 AND practice = 0 AND status = 'completed'"), 2);
  EXPECT_EQ(count("SELECT count(*) FROM trial WHERE task = 'embroidery' AND trial_index = 0"), 0);
  EXPECT_EQ(count("SELECT count(*) FROM practice_skip WHERE task = 'embroidery'"), 1);
  EXPECT_EQ(count("SELECT count(*) FROM practice_skip"), 1);
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE action = 'practice_skipped' AND subject = '" + code_ + "'"), 1);
  const std::string practice_flag =
      "SELECT count(*) FROM event e JOIN trial t ON t.id = e.trial_id WHERE e.kind = 'session_flag' AND "
      "json_extract(e.data_json, '$.index') = 2 AND t.practice = ";
  EXPECT_GT(count(practice_flag + "1"), 0) << "the practice trial carries the practice flag";
  EXPECT_EQ(count(practice_flag + "0"), 0) << "no counted trial carries it";
  EXPECT_EQ(count("SELECT count(*) FROM trial_metric m JOIN trial t ON t.id = m.trial_id WHERE m.name = 'tct_s'"), 3);

  // The TLX presentation: 15 comparisons per task in the order and sides the
  // screen derived from the seed, with the choices the keys made.
  EXPECT_EQ(count("SELECT count(*) FROM tlx_presentation"), 30);
  EXPECT_EQ(count("SELECT count(*) FROM audit_log WHERE action = 'tlx_presentation'"), 2);
  EXPECT_EQ(count("SELECT count(*) FROM tlx_presentation WHERE (position - 1) % 3 = 0 AND chosen = right_item"), 10);
  EXPECT_EQ(count("SELECT count(*) FROM tlx_presentation WHERE (position - 1) % 3 <> 0 AND chosen = left_item"), 20);
  {
    auto db = study::store::open_study(db_, true);
    ASSERT_TRUE(db.ok());
    auto seed_q = db->prepare("SELECT seed FROM study");
    ASSERT_TRUE(seed_q.ok());
    ASSERT_TRUE(*seed_q->step());
    const auto protocol_seed = static_cast<std::uint64_t>(seed_q->column_int(0));
    for (const std::string task : {"glazing", "embroidery"}) {
      const std::uint64_t seed = study::ui::tlx_order_seed(protocol_seed, code_, task);
      const study::ui::TlxPresentation shown = study::ui::tlx_presentation(seed);
      auto q = db->prepare("SELECT position, pair_index, left_item, right_item, order_seed FROM tlx_presentation "
                           "WHERE task = ?1 ORDER BY position");
      ASSERT_TRUE(q.ok());
      q->bind(1, task);
      int k = 0;
      for (; *q->step(); ++k) {
        ASSERT_LT(k, 15);
        const auto& p = shown[static_cast<std::size_t>(k)];
        EXPECT_EQ(q->column_int(0), k + 1);
        EXPECT_EQ(q->column_int(1), p.pair_index) << task << " position " << k + 1;
        EXPECT_EQ(q->column_text(2), study::kTlxNames[static_cast<std::size_t>(p.left)]);
        EXPECT_EQ(q->column_text(3), study::kTlxNames[static_cast<std::size_t>(p.right)]);
        EXPECT_EQ(q->column_text(4), std::to_string(seed));
      }
      EXPECT_EQ(k, 15) << task;
    }
  }

  const auto verify = run_command(heritage_bin().string() + " study verify --db " + db_.string() + " 2>&1");
  EXPECT_EQ(verify.exit_code, 0) << verify.output;
  // The export has the two counted trials of this participant, not the practice.
  const auto csv = scratch() / "long.csv";
  const auto exported = run_command(heritage_bin().string() + " study export --format csv --db " + db_.string() +
                                    " --out " + csv.string() + " --provenance " + csv.string() + ".provenance.json 2>&1");
  ASSERT_EQ(exported.exit_code, 0) << exported.output;
  std::ifstream in(csv);
  std::stringstream text;
  text << in.rdbuf();
  auto cells = [](const std::string& line) {  // these rows quote nothing
    std::vector<std::string> out;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
    return out;
  };
  std::string line;
  ASSERT_TRUE(std::getline(text, line));
  const auto header = cells(line);
  const auto column = std::find(header.begin(), header.end(), "trial_index") - header.begin();
  ASSERT_LT(column, static_cast<std::ptrdiff_t>(header.size())) << line;
  int rows = 0;
  while (std::getline(text, line)) {
    if (line.rfind(code_ + ",", 0) != 0) continue;
    ++rows;
    const auto row = cells(line);
    ASSERT_GT(static_cast<std::ptrdiff_t>(row.size()), column) << line;
    EXPECT_EQ(row[static_cast<std::size_t>(column)], "1") << line;
  }
  EXPECT_EQ(rows, 2);
}

}  // namespace
}  // namespace heritage::testing
