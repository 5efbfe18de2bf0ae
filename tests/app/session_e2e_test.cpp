// `heritage session run` end to end, driven like a participant: xdotool
// moves, drags, wheels and keys in a private Xvfb server complete the
// session-test protocol's tiny glazing and two-stitch embroidery tasks and
// the NASA-TLX and realism screens; then the database must hold the trials,
// metrics, events, telemetry and questionnaire rows and `study verify` must
// pass. A second test kills the app mid-trial (SIGKILL), restarts it and
// checks the resume; a third closes the session window mid-trial.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "engine/model.hpp"
#include "engine/render/offscreen_render.hpp"
#include "engine/render/png_writer.hpp"
#include "engine/render/render_scene.hpp"
#include "study/app/mouse_control.hpp"
#include "study/app/task_view.hpp"
#include "study/protocol/loader.hpp"
#include "study/protocol/scene_overrides.hpp"
#include "study/store/database.hpp"
#include "study/store/study_store.hpp"
#include "tests/app/x_session_driver.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::testing {
namespace {

constexpr int kWidth = 640, kHeight = 400;

void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }


class SessionAppE2E : public XSessionTest {
 protected:
  void SetUp() override {
    XSessionTest::SetUp();
    if (set_up_failed()) return;
    protocol_path_ = source_dir() / "protocols/session-test.json";
    if (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()).find("Device") != std::string::npos) {
      // The same protocol without the simulated device: the multimodal arm needs a real (or the fake) runtime.
      protocol_path_ = write_protocol_variant(protocol_path_, "session-test-no-sim", scratch() / "session-test-no-sim.json",
                                              [](auto& j) { j["haptics"]["allow_simulated_device"] = false; });
    }
    // Two women: one block of the gender stratum, so one of each arm.
    std::string failure;
    enrolled_ = init_and_enroll(protocol_path_, db_, 2, failure);
    ASSERT_TRUE(failure.empty()) << failure;
    auto protocol = study::load_protocol(protocol_path_);
    ASSERT_TRUE(protocol.ok()) << protocol.error().message();
    protocol_.emplace(std::move(protocol).value());
  }

  std::string code_of(const std::string& arm) const {
    for (const auto& e : enrolled_)
      if (e.arm == arm) return e.code;
    return "";
  }

  std::unique_ptr<Process> start_app(const std::string& code, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv = {heritage_bin().string(), "session", "run",   "--db", db_.string(),
                                     "--participant",         code,      "--size", std::to_string(kWidth) + "x" + std::to_string(kHeight)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<Process>(argv, x_->display());
  }

  // The task's initial view and mouse mapping, as the app builds them.
  struct TaskGeometry {
    engine::Scene scene;
    std::unique_ptr<engine::Model> model;
    std::optional<study::app::MouseControl> control;
  };
  TaskGeometry geometry(const std::string& task_id, bool stereo) {
    TaskGeometry g;
    const study::Task* task = protocol_->find_task(task_id);
    EXPECT_NE(task, nullptr);
    auto scene = study::scene_for_task(*protocol_, *task, std::nullopt);
    EXPECT_TRUE(scene.ok());
    g.scene = *scene;
    auto model = engine::Model::build(g.scene);
    EXPECT_TRUE(model.ok());
    g.model = std::make_unique<engine::Model>(std::move(model).value());
    render::RenderSceneOptions ro;
    ro.thread_map_resolution = 32;
    ro.albedo_width = 64;
    ro.albedo_height = 32;
    ro.fabric_resolution = 8;
    const render::RenderScene rs = render::build_render_scene(g.scene, {}, ro);
    const auto view = study::app::task_view(rs, *g.model, kWidth, kHeight, stereo);
    g.control.emplace(g.scene, view.camera, stereo ? kWidth / 2 : kWidth, kHeight);
    return g;
  }

  // Glazing: two camera checks (right-drags that cancel out), a few wheel
  // notches out and back, then the brush along the vase's outline across the
  // target band for two turns, then Enter (done).
  void do_glazing(Process& app, const std::string& window) {
    TaskGeometry g = geometry("glazing", false);
    const Xdo& x = *xdo_;
    ASSERT_TRUE(x.move(window, kWidth * 0.5, kHeight * 0.8));
    sleep_s(0.2);
    for (int dir : {1, -1}) {
      x.run("mousedown 3");
      for (int k = 0; k < 4; ++k) {
        x.run("mousemove_relative -- " + std::to_string(10 * dir) + " 0");
        sleep_s(0.03);
      }
      x.run("mouseup 3");
      sleep_s(0.15);
    }
    x.run("click --repeat 4 --delay 30 4");
    x.run("click --repeat 4 --delay 30 5");
    const auto& surface = *g.model->vase_surface();
    const auto& spec = *g.scene.glazing;
    const glm::dvec3 right = g.control->plane_right();
    const int steps = 8;
    for (int k = 0; k <= steps; ++k) {
      const double f = spec.target_band_begin + (spec.target_band_end - spec.target_band_begin) * k / steps;
      const glm::dvec2 p = surface.side_point_at_arc(f * surface.side_length_m());
      const glm::dvec3 at = surface.base_center_m() + right * p.x + glm::dvec3(0.0, p.y, 0.0);
      const glm::dvec2 px = g.control->viewport_px_of(at);
      ASSERT_TRUE(x.move(window, px.x, px.y));
      sleep_s(0.5);
    }
    x.tap("Return");
    ASSERT_TRUE(app.wait_line("trial glazing 0 committed", 30)) << app.output();
  }

  // Embroidery: each stencil target in turn, alternately with the wheel (in
  // and out) and with a left-drag (down and back up).
  void do_embroidery(Process& app, const std::string& window, bool stereo) {
    TaskGeometry g = geometry("embroidery", stereo);
    const Xdo& x = *xdo_;
    const auto& stencil = *g.model->stencil();
    ASSERT_EQ(stencil.size(), 4u);  // two satin stitches, two punctures each
    const glm::dvec3 c = g.scene.hoop->center_m;
    for (std::size_t i = 0; i < stencil.size(); ++i) {
      const glm::dvec2 px = g.control->viewport_px_of(c + glm::dvec3(stencil[i].plane_m.x, 0.0, stencil[i].plane_m.y));
      ASSERT_TRUE(x.move(window, px.x, px.y));
      sleep_s(0.4);
      if (i % 2 == 0) {
        x.run("click --repeat 28 --delay 25 5");  // 7 mm down: from 3 mm above to 4 mm through
        sleep_s(0.4);
        x.run("click --repeat 28 --delay 25 4");
      } else {
        x.run("mousedown 1");
        for (int k = 0; k < 7; ++k) {
          x.run("mousemove_relative -- 0 20");  // 7 x 20 px x 0.05 mm = 7 mm
          sleep_s(0.04);
        }
        sleep_s(0.4);
        for (int k = 0; k < 7; ++k) {
          x.run("mousemove_relative -- 0 -20");
          sleep_s(0.04);
        }
        x.run("mouseup 1");
      }
      sleep_s(0.4);
    }
    ASSERT_TRUE(app.wait_line("trial embroidery 0 committed", 30)) << app.output();
  }

  // NASA-TLX by keyboard: each scale Right (mark at 50) and Enter; Enter on
  // Continue; each of the 15 pairs Left; Enter submits on the review page.
  void do_tlx() {
    const Xdo& x = *xdo_;
    for (int s = 0; s < 6; ++s) {
      x.tap(s % 2 ? "Right" : "Left");
      x.tap("Return");
    }
    x.tap("Return");
    for (int k = 0; k < 15; ++k) x.tap(k % 3 ? "Left" : "Right");
    x.tap("Return");
  }
  void do_realism() {
    xdo_->tap("Right");
    xdo_->tap("Right");
    xdo_->tap("Return");
  }

  std::filesystem::path protocol_path_;
  std::vector<EnrolledParticipant> enrolled_;
  std::optional<study::Protocol> protocol_;
};

TEST_F(SessionAppE2E, VisualArmSessionDrivenByMouseAndKeys) {
  const std::string code = code_of("visual_only");
  ASSERT_FALSE(code.empty());
  const auto shots = scratch() / "shots";
  std::filesystem::create_directories(shots);
  auto app = start_app(code, {"--screenshots", shots.string()});
  ASSERT_TRUE(app->wait_line("instructions", 60)) << app->output();
  const std::string window = xdo_->find_window("Heritage - participant", 10);
  ASSERT_FALSE(window.empty());
  xdo_->run("windowfocus --sync " + window);
  ASSERT_TRUE(xdo_->move(window, kWidth / 2, kHeight / 2));
  for (int t = 0; t < 2; ++t) {
    ASSERT_TRUE(app->wait_line("instructions", 30, t)) << app->output();
    sleep_s(0.3);
    xdo_->tap("Return");
    ASSERT_TRUE(app->wait_line(" 0 started (trial", 30, t)) << app->output();
    const std::string out = app->output();
    const auto started = out.rfind(" 0 started (trial");
    const bool glazing = out.rfind("trial glazing", started) != std::string::npos &&
                         out.rfind("trial glazing", started) + std::string("trial glazing").size() == started;
    if (glazing) do_glazing(*app, window);
    else do_embroidery(*app, window, false);
  }
  for (int q = 0; q < 4; ++q) {
    ASSERT_TRUE(app->wait_line("heritage session: questionnaire", 30, q)) << app->output();
    sleep_s(0.3);
    const std::string out = app->output();
    const bool tlx = out.rfind("questionnaire nasa_tlx") != std::string::npos &&
                     (out.rfind("questionnaire realism") == std::string::npos ||
                      out.rfind("questionnaire nasa_tlx") > out.rfind("questionnaire realism"));
    if (tlx) do_tlx();
    else do_realism();
    ASSERT_TRUE(app->wait_line("heritage session: recorded", 30, q)) << app->output();
  }
  ASSERT_TRUE(app->wait_line("heritage session: complete", 30)) << app->output();
  ASSERT_EQ(app->wait_exit(30), 0) << app->output();

  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE status = 'completed'"), 2);
  EXPECT_EQ(count("SELECT COUNT(*) FROM session WHERE state = 'complete'"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial_metric WHERE name = 'tct_s' AND value > 0"), 2);
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial_metric WHERE name = 'stitched' AND value = 4"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial_metric WHERE name = 'coverage_percent' AND value > 0"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM event WHERE kind = 'stitch_completed'"), 4);
  EXPECT_EQ(count("SELECT COUNT(*) FROM event WHERE kind = 'camera_check'"), 2);
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial_metric WHERE name = 'camera_checks' AND value = 0"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM event WHERE kind = 'task_done'"), 2);
  EXPECT_GT(count("SELECT COUNT(*) FROM telemetry_chunk"), 0);
  // Per TLX: six ratings, six weights, the raw and the weighted score; one realism item per task.
  EXPECT_EQ(count("SELECT COUNT(*) FROM questionnaire_response WHERE instrument = 'nasa_tlx'"), 28);
  EXPECT_EQ(count("SELECT COUNT(*) FROM questionnaire_response WHERE instrument = 'nasa_tlx' AND item = 'mental' AND value = 50"), 2);
  EXPECT_EQ(count("SELECT COUNT(*) FROM questionnaire_response WHERE instrument = 'realism_likert7' AND value = 5"), 2);
  const auto verify = run_command(heritage_bin().string() + " study verify --db " + db_.string() + " 2>&1");
  EXPECT_EQ(verify.exit_code, 0) << verify.output;

  const char* keep = std::getenv("HERITAGE_APP_SCREENSHOTS");  // a folder to keep the pictures (and the app's log) in
  if (keep) std::ofstream(std::filesystem::path(keep) / "session-e2e.log") << app->output();
  for (const char* name : {"session-glazing.png", "session-embroidery.png", "session-console.png"}) {
    auto png = render::read_png_rgba8((shots / name).string());
    ASSERT_TRUE(png.ok()) << name;
    if (keep) std::filesystem::copy_file(shots / name, std::filesystem::path(keep) / name,
                                         std::filesystem::copy_options::overwrite_existing);
    // Not a blank frame: a rendered scene has many distinct colours, the console's text a few.
    std::set<std::uint32_t> colours;
    for (std::size_t i = 0; i + 3 < png->rgba.size(); i += 4 * 7)
      colours.insert(png->rgba[i] | png->rgba[i + 1] << 8 | png->rgba[i + 2] << 16);
    EXPECT_GT(colours.size(), std::string(name) == "session-console.png" ? 4u : 50u) << name;
  }
}

TEST_F(SessionAppE2E, KilledMidTrialResumesAsANewAttempt) {
  // The multimodal participant: the simulated Touch (the protocol allows it) and the stereo preview.
  const std::string code = code_of("multimodal");
  ASSERT_FALSE(code.empty());
  {
    auto app = start_app(code, {"--no-console"});
    ASSERT_TRUE(app->wait_line("instructions", 60)) << app->output();
    const std::string window = xdo_->find_window("Heritage - participant", 10);
    ASSERT_FALSE(window.empty());
    xdo_->run("windowfocus --sync " + window);
    xdo_->move(window, kWidth / 4, kHeight / 2);
    sleep_s(0.3);
    xdo_->tap("Return");
    ASSERT_TRUE(app->wait_line("started (trial 1, attempt 1)", 30)) << app->output();
    sleep_s(1.0);
    app->kill(SIGKILL);
    ASSERT_EQ(app->wait_exit(10), 128 + SIGKILL);
  }
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE status = 'running'"), 1);
  EXPECT_GT(count("SELECT COUNT(*) FROM event WHERE kind = 'session_flag' AND json_extract(data_json, '$.index') = 0"), 0)
      << "the stereo-preview flag is logged";
  EXPECT_GT(count("SELECT COUNT(*) FROM event WHERE kind = 'session_flag' AND json_extract(data_json, '$.index') = 1"), 0)
      << "the simulated-device flag is logged";

  // Resume; this run closes its own window 1.5 s into the trial (as a
  // participant closing it would), which must leave that attempt running.
  const auto measure = scratch() / "measure.json";
  auto app = start_app(code, {"--no-console", "--measure", measure.string(), "--measure-seconds", "1.5"});
  ASSERT_TRUE(app->wait_line("resumed: 1 interrupted trial(s)", 60)) << app->output();
  ASSERT_TRUE(app->wait_line("instructions", 30)) << app->output();
  const std::string window = xdo_->find_window("Heritage - participant", 10);
  xdo_->run("windowfocus --sync " + window);
  xdo_->move(window, kWidth / 4, kHeight / 2);
  sleep_s(0.3);
  xdo_->tap("Return");
  ASSERT_TRUE(app->wait_line("started (trial 2, attempt 2)", 30)) << app->output();
  EXPECT_EQ(app->wait_exit(60), 1) << app->output();
  EXPECT_NE(app->output().find("stays `running`"), std::string::npos) << app->output();
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE status = 'interrupted' AND attempt = 1"), 1);
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE status = 'running' AND attempt = 2"), 1);
  std::ifstream in(measure);
  ASSERT_TRUE(in.good());
  const auto j = nlohmann::json::parse(in);
  EXPECT_TRUE(j.at("stereo_preview").get<bool>());
  ASSERT_FALSE(j.at("tasks").empty());
  const auto& task = j.at("tasks").begin().value();
  EXPECT_GT(task.at("frames").get<int>(), 0);
  EXPECT_GT(task.at("snapshot_to_display_ms_p50").get<double>(), 0.0);
  EXPECT_GT(j.at("servo").at("ticks").get<int>(), 500);
  const auto verify = run_command(heritage_bin().string() + " study verify --db " + db_.string() + " 2>&1");
  EXPECT_EQ(verify.exit_code, 0) << verify.output;
}

TEST_F(SessionAppE2E, MultimodalArmWithoutADeviceRefusesToStart) {
  const std::string code = code_of("multimodal");
  ASSERT_FALSE(code.empty());
  auto app = start_app(code, {"--libhd", (scratch() / "no-such-libHD.so").string()});
  EXPECT_EQ(app->wait_exit(60), 1) << app->output();
  EXPECT_NE(app->output().find("run `heritage devices`"), std::string::npos) << app->output();
  EXPECT_EQ(app->output().find("participant window open"), std::string::npos) << "no window before the refusal";
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial"), 0);
  EXPECT_EQ(count("SELECT COUNT(*) FROM session WHERE state = 'created'"), 2);
}

#ifdef HERITAGE_FAKE_LIBHD
TEST_F(SessionAppE2E, MultimodalArmRunsOnTheOpenHapticsDevice) {
  const std::string code = code_of("multimodal");
  ASSERT_FALSE(code.empty());
  auto app = start_app(code, {"--no-console", "--libhd", HERITAGE_FAKE_LIBHD, "--measure-seconds", "1.5"});
  ASSERT_TRUE(app->wait_line("instructions", 60)) << app->output();
  EXPECT_NE(app->output().find("servo thread running on OpenHaptics device"), std::string::npos) << app->output();
  const std::string window = xdo_->find_window("Heritage - participant", 10);
  xdo_->run("windowfocus --sync " + window);
  xdo_->move(window, kWidth / 4, kHeight / 2);
  sleep_s(0.3);
  xdo_->tap("Return");
  ASSERT_TRUE(app->wait_line("started (trial 1, attempt 1)", 30)) << app->output();
  EXPECT_EQ(app->wait_exit(60), 1) << app->output();
  EXPECT_EQ(count("SELECT COUNT(*) FROM trial WHERE status = 'running'"), 1);
  EXPECT_GT(count("SELECT COUNT(*) FROM telemetry_chunk"), 0) << "the vendor scheduler drove the servo core";
  EXPECT_EQ(count("SELECT COUNT(*) FROM event WHERE kind = 'session_flag' AND json_extract(data_json, '$.index') = 1"), 0)
      << "no simulated-device flag on the real device path";
}
#endif

}  // namespace
}  // namespace heritage::testing
