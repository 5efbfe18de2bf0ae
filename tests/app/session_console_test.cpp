// The experimenter console's controls and the device-loss fault, end to end:
// `heritage session run` in a private Xvfb, its console's buttons clicked
// with xdotool where console_layout.hpp puts them.
//   - Start, Pause, Resume, Next (end trial now), then Withdraw with a typed
//     reason: the paused span does not count, the first trial is committed
//     as ended by the experimenter, the second is aborted, the session is
//     withdrawn with the reason, `study verify` passes and `session run`
//     refuses to run it again.
//   - Abort mid-trial: the trial and the session end `aborted`, audited with
//     the reason.
//   - Abort task: refused without a reason (a visible message, nothing
//     written); with one, mid-trial, the trial ends `aborted`, the reason is
//     stored and audited and the session goes on with the next task's
//     instructions; aborting that one there too skips both tasks'
//     questionnaires and completes the session.
//   - The fake libHD loses the device mid-trial (FAKE_HD_FAULT_FILE): the
//     runtime is sent no nonzero force while it is lost, the trial pauses
//     (its clock stops), the console, the participant's window and the
//     progress lines say so, a resume
//     is refused until the device answers again; then it is lost again and
//     the participant is withdrawn.
//   - The vendor scheduler stalls: the console notices, and the withdrawal
//     completes without the servo thread.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "engine/model.hpp"
#include "engine/render/png_writer.hpp"
#include "study/app/console_layout.hpp"
#include "study/protocol/loader.hpp"
#include "study/protocol/scene_overrides.hpp"
#include "study/store/database.hpp"
#include "study/store/study_store.hpp"
#include "tests/app/x_session_driver.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::testing {
namespace {

namespace cl = study::app::console_layout;

constexpr int kWidth = 480, kHeight = 320;

void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }


class SessionConsole : public XSessionTest {
 protected:
  void SetUp() override {
    XSessionTest::SetUp();
    if (set_up_failed()) return;
    // session-test with glazing always first; the device-loss test also
    // refuses the simulated device (the multimodal arm must use libHD).
    const bool device_test =
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()).find("Device") != std::string::npos;
    protocol_path_ = write_protocol_variant(source_dir() / "protocols/session-test.json", "session-test-console",
                                            scratch() / "session-test-console.json", [&](auto& j) {
                                              j["design"]["within"][0]["order"] = "fixed";
                                              if (device_test) j["haptics"]["allow_simulated_device"] = false;
                                            });
    std::string failure;  // one block of the gender stratum: one of each arm
    for (const auto& e : init_and_enroll(protocol_path_, db_, 2, failure)) codes_[e.arm] = e.code;
    ASSERT_TRUE(failure.empty()) << failure;
    ASSERT_EQ(codes_.size(), 2u);
  }
  void TearDown() override {
    for (const char* v : {"FAKE_HD_FAULT_FILE", "FAKE_HD_FAULT_MODE", "FAKE_HD_HAND_MM", "FAKE_HD_REPORT"}) ::unsetenv(v);
    HeritageTest::TearDown();
  }

  std::unique_ptr<Process> start_app(const std::string& code, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv = {heritage_bin().string(), "session", "run", "--db", db_.string(), "--participant",
                                     code, "--size", std::to_string(kWidth) + "x" + std::to_string(kHeight)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    auto app = std::make_unique<Process>(argv, x_->display());
    EXPECT_TRUE(app->wait_line("instructions", 60)) << app->output();
    console_ = xdo_->find_window("Heritage - experimenter console", 10);
    EXPECT_FALSE(console_.empty());
    xdo_->run("windowfocus --sync " + console_);
    return app;
  }

  // A click held across a few console frames (it is drawn every third frame).
  void click(const cl::Rect& r) {
    ASSERT_TRUE(xdo_->move(console_, r.center_x_px(), r.center_y_px()));
    sleep_s(0.15);
    xdo_->run("mousedown 1");
    sleep_s(0.2);
    xdo_->run("mouseup 1");
    sleep_s(0.2);
  }
  // The console draws every third frame of the app's loop, which under load
  // (llvmpipe, sanitizers, parallel tests) can be a second apart: keystrokes
  // that land in the frame of the next click would be lost, so wait.
  void type_reason(const std::string& text) {
    click(cl::reason);
    sleep_s(1.0);
    xdo_->run("type --delay 80 '" + text + "'");
    sleep_s(2.5);
  }

  double real(const std::string& sql) { return query<double>(sql); }
  std::string text(const std::string& sql) { return query<std::string>(sql); }

  void expect_verified_and_not_run_again(const std::string& code, const std::string& state) {
    const auto verify = run_command(heritage_bin().string() + " study verify --db " + db_.string() + " 2>&1");
    EXPECT_EQ(verify.exit_code, 0) << verify.output;
    Process again({heritage_bin().string(), "session", "run", "--db", db_.string(), "--participant", code},
                  x_->display());
    EXPECT_EQ(again.wait_exit(60), 2) << again.output();
    EXPECT_NE(again.output().find("is already " + state + "; nothing to run"), std::string::npos) << again.output();
    EXPECT_EQ(again.output().find("participant window open"), std::string::npos) << "refused before any window";
  }

  std::filesystem::path protocol_path_;
  std::map<std::string, std::string> codes_;  // arm -> participant code
  std::string console_;
};

TEST_F(SessionConsole, StartPauseResumeNextThenWithdrawWithAReason) {
  const std::string code = codes_.at("visual_only");
  auto app = start_app(code);
  click(cl::start);
  ASSERT_TRUE(app->wait_line("trial glazing 0 started", 30)) << app->output();
  sleep_s(1.0);
  click(cl::pause);
  ASSERT_TRUE(app->wait_line("heritage session: paused", 10)) << app->output();
  sleep_s(0.8);
  click(cl::resume);
  ASSERT_TRUE(app->wait_line("heritage session: resumed", 10)) << app->output();
  sleep_s(0.5);
  click(cl::next);
  ASSERT_TRUE(app->wait_line("trial glazing 0 committed", 30)) << app->output();
  ASSERT_TRUE(app->wait_line("instructions embroidery 0", 30)) << app->output();
  click(cl::start);
  ASSERT_TRUE(app->wait_line("trial embroidery 0 started", 30)) << app->output();
  sleep_s(0.5);
  type_reason("felt unwell");
  click(cl::withdraw);
  ASSERT_TRUE(app->wait_line("withdrawn: felt unwell", 30)) << app->output();
  EXPECT_EQ(app->wait_exit(30), 0) << app->output();
  EXPECT_NE(app->output().find("session of " + code + ": withdrawn"), std::string::npos) << app->output();

  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE task = 'glazing' AND status = 'completed'"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial_metric m JOIN trial t ON t.id = m.trial_id "
                  "WHERE t.task = 'glazing' AND m.name = 'ended_by_experimenter' AND m.value = 1"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE task = 'embroidery' AND status = 'aborted'"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE status IN ('running', 'completed') AND task = 'embroidery'"), 0);
  EXPECT_EQ(count("SELECT COUNT(*) FROM session WHERE state = 'withdrawn'"), 1);
  EXPECT_EQ(text("SELECT reason FROM withdrawal"), "felt unwell");
  EXPECT_EQ(count("SELECT COUNT(*) FROM questionnaire_response"), 0);
  // One experimenter pause, during which the trial's clock stood still.
  EXPECT_EQ(count("SELECT COUNT(*) FROM event WHERE kind = 'paused' AND json_extract(data_json, '$.index') = 0"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM event WHERE kind = 'resumed'"), 1);
  EXPECT_GT(real("SELECT t_s FROM event WHERE kind = 'paused'"), 0.3);
  EXPECT_EQ(real("SELECT t_s FROM event WHERE kind = 'paused'"), real("SELECT t_s FROM event WHERE kind = 'resumed'"));
  expect_verified_and_not_run_again(code, "withdrawn");
}

TEST_F(SessionConsole, AbortMidTrialEndsTheTrialAndTheSessionAborted) {
  // The multimodal participant, on the simulated Touch the protocol allows.
  const std::string code = codes_.at("multimodal");
  auto app = start_app(code);
  click(cl::start);
  ASSERT_TRUE(app->wait_line("trial glazing 0 started", 30)) << app->output();
  sleep_s(0.8);
  type_reason("fire alarm");
  click(cl::abort);
  ASSERT_TRUE(app->wait_line("aborted: fire alarm", 30)) << app->output();
  EXPECT_EQ(app->wait_exit(30), 0) << app->output();
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE status = 'aborted'"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE status <> 'aborted'"), 0);
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial_metric"), 0) << "an aborted trial has no summary";
  EXPECT_EQ(count("SELECT COUNT(*) FROM session WHERE state = 'aborted'"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM withdrawal"), 0);
  EXPECT_EQ(count("SELECT COUNT(*) FROM audit_log WHERE action = 'abort' AND "
                  "json_extract(details_json, '$.reason') = 'fire alarm' AND "
                  "json_extract(details_json, '$.aborted_trials') = 1"), 1);
  EXPECT_GT(count("SELECT COUNT(*) FROM telemetry_chunk"), 0) << "the aborted trial's data stay";
  expect_verified_and_not_run_again(code, "aborted");
}

TEST_F(SessionConsole, AbortTaskNeedsAReasonThenEndsTheTaskAndTheSessionGoesOn) {
  const std::string code = codes_.at("visual_only");
  auto app = start_app(code);
  click(cl::start);
  ASSERT_TRUE(app->wait_line("trial glazing 0 started", 30)) << app->output();
  sleep_s(0.8);
  click(cl::abort_task);
  ASSERT_TRUE(app->wait_line("abort task refused: no reason", 10)) << app->output();
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE status = 'running'"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM task_abort"), 0);
  type_reason("scene froze");
  click(cl::abort_task);
  ASSERT_TRUE(app->wait_line("task aborted glazing: scene froze", 30)) << app->output();
  ASSERT_TRUE(app->wait_line("instructions embroidery 0", 30)) << app->output();
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE task = 'glazing' AND status = 'aborted'"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE status <> 'aborted'"), 0);
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial_metric"), 0) << "an aborted trial has no summary";
  EXPECT_EQ(text("SELECT reason FROM task_abort WHERE task = 'glazing'"), "scene froze");
  EXPECT_EQ(count("SELECT COUNT(*) FROM task_abort k JOIN trial t ON t.id = k.aborted_trial_id WHERE t.task = 'glazing'"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM audit_log WHERE action = 'task_aborted' AND subject = '" + code +
                  "' AND json_extract(details_json, '$.reason') = 'scene froze'"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM session WHERE state = 'task' AND step_index = 1"), 1) << "on to the next task";

  // At the next task's instructions (no trial running): the reason field was
  // cleared, so a new reason is typed; both tasks aborted leave no
  // questionnaire to ask, and the session completes.
  type_reason("participant asked to stop");
  click(cl::abort_task);
  ASSERT_TRUE(app->wait_line("task aborted embroidery: participant asked to stop", 30)) << app->output();
  ASSERT_TRUE(app->wait_line("heritage session: complete", 30)) << app->output();
  EXPECT_EQ(app->wait_exit(30), 0) << app->output();
  EXPECT_EQ(count("SELECT COUNT(*) FROM task_abort WHERE task = 'embroidery' AND aborted_trial_id IS NULL"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE task = 'embroidery'"), 0);
  EXPECT_EQ(count("SELECT COUNT(*) FROM questionnaire_response"), 0);
  EXPECT_EQ(count("SELECT COUNT(*) FROM session WHERE state = 'complete'"), 1);
  expect_verified_and_not_run_again(code, "complete");
}

#ifdef HERITAGE_FAKE_LIBHD
std::map<std::string, std::string> read_report(const std::filesystem::path& path) {
  std::map<std::string, std::string> r;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto space = line.find(' ');
    if (space != std::string::npos) r[line.substr(0, space)] = line.substr(space + 1);
  }
  return r;
}

TEST_F(SessionConsole, DeviceLostMidTrialZeroesTheForcePausesAndTellsTheExperimenter) {
  const std::string code = codes_.at("multimodal");
  // The fake's hand holds the brush 0.8 mm inside the vase wall, off the
  // target band (so the glazing cannot complete): the wall pushes back with
  // about 0.07 N, under Safety's engage threshold, so a watchdog trip on a
  // loaded machine re-engages at once.
  auto protocol = study::load_protocol(protocol_path_);
  ASSERT_TRUE(protocol.ok()) << protocol.error().message();
  auto scene = study::scene_for_task(*protocol, *protocol->find_task("glazing"), std::nullopt);
  ASSERT_TRUE(scene.ok());
  auto model = engine::Model::build(*scene);
  ASSERT_TRUE(model.ok());
  const auto& surface = *model->vase_surface();
  const double length_m = surface.side_length_m();
  const double band_end = scene->glazing->target_band_end, band_begin = scene->glazing->target_band_begin;
  const double f = band_end + 0.02 / length_m <= 0.95 ? band_end + 0.02 / length_m : band_begin - 0.02 / length_m;
  ASSERT_GT(f, 0.05);
  const glm::dvec2 p = surface.side_point_at_arc(f * length_m);
  const glm::dvec3 hand_m = surface.base_center_m() + glm::dvec3(p.x - 0.0008, p.y, 0.0);
  std::ostringstream hand;
  hand << hand_m.x * 1e3 << "," << hand_m.y * 1e3 << "," << hand_m.z * 1e3;
  const auto fault = scratch() / "unplugged";
  const auto report = scratch() / "fake-hd-report.txt";
  ::setenv("FAKE_HD_HAND_MM", hand.str().c_str(), 1);
  ::setenv("FAKE_HD_FAULT_FILE", fault.c_str(), 1);
  ::setenv("FAKE_HD_REPORT", report.c_str(), 1);

  const auto shots = scratch() / "shots";
  std::filesystem::create_directories(shots);
  auto app = start_app(code, {"--libhd", HERITAGE_FAKE_LIBHD, "--screenshots", shots.string()});
  EXPECT_NE(app->output().find("servo thread running on OpenHaptics device"), std::string::npos) << app->output();
  click(cl::start);
  ASSERT_TRUE(app->wait_line("trial glazing 0 started", 30)) << app->output();
  sleep_s(2.0);
  std::ofstream(fault) << "unplugged\n";
  ASSERT_TRUE(app->wait_line("device lost (HD_COMM_ERROR): force zeroed, trial paused", 10)) << app->output();
  sleep_s(0.5);
  click(cl::resume);
  ASSERT_TRUE(app->wait_line("resume refused: the device is still lost", 10)) << app->output();
  std::filesystem::remove(fault);
  ASSERT_TRUE(app->wait_line("device answers again", 10)) << app->output();
  click(cl::resume);
  ASSERT_TRUE(app->wait_line("heritage session: resumed", 10)) << app->output();
  sleep_s(1.0);
  std::ofstream(fault) << "unplugged\n";
  ASSERT_TRUE(app->wait_line("device lost (HD_COMM_ERROR)", 10, 1)) << app->output();
  sleep_s(0.5);
  type_reason("device failed");
  click(cl::withdraw);
  ASSERT_TRUE(app->wait_line("withdrawn: device failed", 30)) << app->output();
  EXPECT_EQ(app->wait_exit(30), 0) << app->output();

  // What the runtime was sent.
  auto r = read_report(report);
  ASSERT_FALSE(r.empty()) << "the fake wrote no report";
  EXPECT_EQ(r["losses"], "2");
  // Force reached the runtime before the loss and again after the resume
  // (sparsely on a loaded machine, where the fake's scheduler is not real
  // time and Safety's watchdog zeroes late ticks), never while it was lost.
  EXPECT_GT(std::stoll(r["nonzero_before_loss"]), 0) << "force was displayed before the loss (" << hand.str() << " mm)";
  EXPECT_GT(std::stoll(r["nonzero_since_loss"]), 0) << "force again after the resume";
  EXPECT_GT(std::stoll(r["forces_while_lost"]), 100) << "the scheduler went on while lost";
  EXPECT_EQ(r["nonzero_while_lost"], "0");
  EXPECT_EQ(r["last_force_N"], "0 0 0");
  std::string all;
  for (const auto& [k, v] : r) all += k + "=" + v + " ";
  std::cout << "fake libHD report: " << all << "\n";

  // The trial: paused twice by the device, resumed once, never completed.
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE status = 'aborted' AND task = 'glazing'"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE status <> 'aborted'"), 0);
  EXPECT_EQ(count("SELECT COUNT(*) FROM event WHERE kind = 'device_lost' AND json_extract(data_json, '$.flag') = 0"), 2);
  EXPECT_EQ(count("SELECT COUNT(*) FROM event WHERE kind = 'device_lost' AND json_extract(data_json, '$.flag') = 1"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM event WHERE kind = 'resumed'"), 1);
  // The trial's clock stood still from the loss to the resume.
  const double lost_s = real("SELECT t_s FROM event WHERE kind = 'device_lost' ORDER BY id LIMIT 1");
  EXPECT_GT(lost_s, 1.0);
  EXPECT_EQ(real("SELECT t_s FROM event WHERE kind = 'resumed'"), lost_s);
  EXPECT_GT(real("SELECT t_s FROM event WHERE kind = 'device_lost' ORDER BY id DESC LIMIT 1"), lost_s + 0.5);
  EXPECT_EQ(text("SELECT reason FROM withdrawal"), "device failed");
  EXPECT_EQ(count("SELECT COUNT(*) FROM session WHERE state = 'withdrawn'"), 1);
  expect_verified_and_not_run_again(code, "withdrawn");

  // The console and the participant's view at the loss: each notice in red
  // (the porcelain-and-cobalt scene has no red of its own).
  for (const char* name : {"session-console-device-lost.png", "session-device-lost.png"}) {
    auto png = render::read_png_rgba8((shots / name).string());
    ASSERT_TRUE(png.ok()) << "no screenshot at the loss: " << name;
    int red = 0;
    for (std::size_t i = 0; i + 3 < png->rgba.size(); i += 4)
      red += png->rgba[i] > 200 && png->rgba[i + 1] < 110 && png->rgba[i + 2] < 110;
    EXPECT_GT(red, 100) << "red text pixels in " << name;
    if (const char* keep = std::getenv("HERITAGE_APP_SCREENSHOTS"))
      std::filesystem::copy_file(shots / name, std::filesystem::path(keep) / name,
                                 std::filesystem::copy_options::overwrite_existing);
  }
}

TEST_F(SessionConsole, DeviceStalledMidTrialIsNoticedAndTheWithdrawalStillCompletes) {
  // The vendor scheduler stops calling back (FAKE_HD_FAULT_MODE=stall): only
  // the render thread can see it; the withdrawal must not hang on it.
  const std::string code = codes_.at("multimodal");
  const auto fault = scratch() / "unplugged";
  ::setenv("FAKE_HD_FAULT_FILE", fault.c_str(), 1);
  ::setenv("FAKE_HD_FAULT_MODE", "stall", 1);
  auto app = start_app(code, {"--libhd", HERITAGE_FAKE_LIBHD});
  click(cl::start);
  ASSERT_TRUE(app->wait_line("trial glazing 0 started", 30)) << app->output();
  sleep_s(1.0);
  std::ofstream(fault) << "unplugged\n";
  ASSERT_TRUE(app->wait_line("device lost (no servo callbacks for 0.5 s): no force is sent, trial paused", 10))
      << app->output();
  click(cl::start);
  EXPECT_FALSE(app->wait_line("trial glazing 0 started", 1.0, 1)) << "no second start";
  type_reason("device stalled");
  click(cl::withdraw);
  ASSERT_TRUE(app->wait_line("withdrawn: device stalled", 30)) << app->output();
  EXPECT_EQ(app->wait_exit(30), 0) << app->output();
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE status = 'aborted'"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM session WHERE state = 'withdrawn'"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM event WHERE kind = 'device_lost'"), 1)
      << "the pause queued for the stalled servo thread is logged once it is stopped";
  expect_verified_and_not_run_again(code, "withdrawn");
}
#endif

}  // namespace
}  // namespace heritage::testing
