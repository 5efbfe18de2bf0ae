// The vr_stereo arm's headset display through the real OpenXR loader and
// the fake runtime (tests/app/fake_openxr), named by XR_RUNTIME_JSON:
// - XrDisplay in this process, on a real GLFW window in a private Xvfb: the
//   eye views it hands out come from the runtime's poses and FOVs, the
//   frames it submits carry two views equal to what the runtime located and
//   images with a rendered scene; LOSS_PENDING makes it lost; no runtime,
//   or a runtime without a headset, is a one-line error.
// - `heritage session run` for a multimodal participant: with the runtime
//   the events say an OpenXR session was used (no stereo-preview flag);
//   with LOSS_PENDING mid-trial it falls back to the preview and logs the
//   flag; with no runtime it shows the preview and logs the flag.
#include <gtest/gtest.h>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "engine/model.hpp"
#include "engine/render/gl_context.hpp"
#include "engine/render/render_scene.hpp"
#include "engine/render/renderer.hpp"
#include "engine/render/stereo.hpp"
#include "study/app/live_engine.hpp"
#include "study/app/task_view.hpp"
#include "study/app/xr_display.hpp"
#include "study/protocol/loader.hpp"
#include "study/protocol/scene_overrides.hpp"
#include "study/store/database.hpp"
#include "study/store/study_store.hpp"
#include "tests/app/fake_openxr/fake_openxr_views.hpp"
#include "tests/app/x_session_driver.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::testing {
namespace {

namespace fx = fake_xr;
using nlohmann::json;

constexpr int kWidth = 640, kHeight = 400;

json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return json();
  return json::parse(in, nullptr, false);
}

glm::mat4 local_from_eye(const XrPosef& p) {
  const glm::quat q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  return glm::translate(glm::mat4(1.0f), glm::vec3(p.position.x, p.position.y, p.position.z)) * glm::mat4_cast(q);
}

float max_abs_diff(const glm::mat4& a, const glm::mat4& b) {
  float m = 0.0f;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m = std::max(m, std::fabs(a[c][r] - b[c][r]));
  return m;
}

// A private X server and the runtime environment for this process.
class XrDisplayTest : public HeritageTest {
 protected:
  void SetUp() override {
    HeritageTest::SetUp();
    if (!have_program("Xvfb")) GTEST_SKIP() << "Xvfb not installed";
    auto x = Xvfb::start();
    ASSERT_TRUE(x.has_value()) << "could not start Xvfb";
    x_.emplace(std::move(*x));
    ::setenv("DISPLAY", x_->display().c_str(), 1);
    ::setenv("XR_RUNTIME_JSON", HERITAGE_FAKE_OPENXR_JSON, 1);
    ::setenv(fx::kReportEnv, report_path().c_str(), 1);
    ::unsetenv(fx::kLossAfterFramesEnv);
    render::WindowOptions w;
    w.width_px = kWidth;
    w.height_px = kHeight;
    w.visible = true;
    w.vsync = false;
    w.title = "xr display test";
    auto ctx = render::GlContext::create_window(w, log());
    ASSERT_TRUE(ctx.ok()) << ctx.error().message();
    ctx_.emplace(std::move(ctx).value());
    ctx_->make_current();
  }
  void TearDown() override {
    scene_renderer_.reset();
    ctx_.reset();
    HeritageTest::TearDown();
  }
  std::filesystem::path report_path() const { return scratch() / "fake-openxr-report.json"; }

  // The session-test protocol's glazing scene, drawn small.
  void build_scene() {
    auto protocol = study::load_protocol(source_dir() / "protocols/session-test.json");
    ASSERT_TRUE(protocol.ok()) << protocol.error().message();
    const study::Task* task = protocol->find_task("glazing");
    ASSERT_NE(task, nullptr);
    auto scene = study::scene_for_task(*protocol, *task, std::nullopt);
    ASSERT_TRUE(scene.ok());
    auto model = engine::Model::build(*scene);
    ASSERT_TRUE(model.ok());
    render::RenderSceneOptions ro;
    ro.fabric_resolution = 24;
    ro.thread_map_resolution = 64;
    ro.albedo_width = 64;
    ro.albedo_height = 32;
    render_scene_.emplace(render::build_render_scene(*scene, {}, ro));
    auto renderer = render::Renderer::create(*render_scene_);
    ASSERT_TRUE(renderer.ok()) << renderer.error().message();
    scene_renderer_ = std::move(renderer).value();
    view_ = study::app::task_view(*render_scene_, *model, kWidth, kHeight, true);
  }

  // One frame: both eyes drawn and mirrored side by side into the window.
  common::Result<study::app::XrFrame> frame(study::app::XrDisplay& xr) {
    const render::OrbitCamera& cam = view_.camera;
    auto f = xr.begin_frame(cam.view(), cam.near_m, cam.far_m);
    HERITAGE_TRY(f);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, kWidth, kHeight);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    if (f->began && f->should_render) {
      for (int k = 0; k < 2; ++k) {
        HERITAGE_TRY(xr.begin_eye(k));
        const render::EyeView& e = f->eyes[static_cast<std::size_t>(k)];
        render::DrawOptions o;
        o.timed = false;
        HERITAGE_TRY(scene_renderer_->draw(render::CameraView{e.view, e.projection, e.position_m}, view_.light, o));
        HERITAGE_TRY(xr.end_eye(k, glm::ivec4(k * kWidth / 2, 0, kWidth / 2, kHeight)));
      }
    }
    if (f->began) HERITAGE_TRY(xr.end_frame());
    return f;
  }

  std::optional<Xvfb> x_;
  std::optional<render::GlContext> ctx_;
  std::optional<render::RenderScene> render_scene_;
  std::unique_ptr<render::Renderer> scene_renderer_;
  render::OrbitCameraAndLight view_;
};

TEST_F(XrDisplayTest, SubmitsBothEyesWithTheRuntimesPosesAndFovs) {
  ASSERT_NO_FATAL_FAILURE(build_scene());
  auto xr = study::app::XrDisplay::open(ctx_->window(), {}, log());
  ASSERT_TRUE(xr.ok()) << xr.error().message();
  EXPECT_TRUE((*xr)->running());
  EXPECT_NE((*xr)->runtime_name().find(fx::kRuntimeName), std::string::npos);
  EXPECT_EQ((*xr)->system_name(), fx::kSystemName);
  EXPECT_EQ((*xr)->eye_size_px(), glm::ivec2(fx::kEyeWidth_px, fx::kEyeHeight_px));

  constexpr int kFrames = 12;
  const glm::mat4 local_from_scene = view_.camera.view();
  std::int64_t last_time_ns = 0;
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_TRUE((*xr)->poll_events().ok());
    auto f = frame(**xr);
    ASSERT_TRUE(f.ok()) << f.error().message();
    ASSERT_TRUE(f->began && f->should_render) << "frame " << i;
    EXPECT_GT(f->predicted_display_time_ns, last_time_ns);
    last_time_ns = f->predicted_display_time_ns;
    // The eyes the app draws are the runtime's: view = inverse(eye pose) * local_from_scene, projection from its FOV.
    const auto poses = fx::eye_poses(static_cast<double>(f->predicted_display_time_ns) * 1e-9);
    for (std::size_t k = 0; k < 2; ++k) {
      const render::EyeView& e = f->eyes[k];
      EXPECT_LT(max_abs_diff(e.view, glm::inverse(local_from_eye(poses[k])) * local_from_scene), 1e-5f) << k;
      EXPECT_LT(max_abs_diff(e.projection, render::projection_from_fov(render::FovAngles{fx::kFov[k].angleLeft,
                                                                                          fx::kFov[k].angleRight,
                                                                                          fx::kFov[k].angleUp,
                                                                                          fx::kFov[k].angleDown},
                                                                         view_.camera.near_m, view_.camera.far_m)),
                1e-5f)
          << k;
      EXPECT_EQ(f->size_px[k], glm::ivec2(fx::kEyeWidth_px, fx::kEyeHeight_px));
    }
    // The eyes sit one IPD apart in the scene too (the view keeps lengths).
    EXPECT_NEAR(glm::length(f->eyes[0].position_m - f->eyes[1].position_m), fx::kIpd_m, 1e-5f);
  }
  // The window mirrors both eyes: each half holds a rendered picture.
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(kWidth) * kHeight * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, kWidth, kHeight, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  for (int half = 0; half < 2; ++half) {
    std::set<std::uint32_t> colours;
    for (int y = 0; y < kHeight; y += 3)
      for (int x = half * kWidth / 2; x < (half + 1) * kWidth / 2; x += 3) {
        const std::size_t i = (static_cast<std::size_t>(y) * kWidth + static_cast<std::size_t>(x)) * 4;
        colours.insert(rgba[i] | rgba[i + 1] << 8 | rgba[i + 2] << 16);
      }
    EXPECT_GT(colours.size(), 50u) << "mirror half " << half;
  }
  xr->reset();  // ends the session: request exit, STOPPING, xrEndSession, then destroys

  const json r = read_json(report_path());
  ASSERT_TRUE(r.is_object()) << "no report from the fake runtime";
  EXPECT_TRUE(r.at("errors").empty()) << r.at("errors").dump();
  EXPECT_TRUE(r.at("opengl_enable").get<bool>());
  EXPECT_TRUE(r.at("binding_context_is_current").get<bool>());
  EXPECT_EQ(r.at("reference_space"), "LOCAL");
  EXPECT_EQ(r.at("swapchain_format"), "GL_SRGB8_ALPHA8");
  EXPECT_EQ(r.at("swapchains_created"), 2);
  EXPECT_EQ(r.at("swapchains_destroyed"), 2);
  EXPECT_EQ(r.at("frames_ended"), kFrames);
  EXPECT_EQ(r.at("projection_layers"), kFrames);
  EXPECT_EQ(r.value("layers_matching_located_views", 0), kFrames) << "submitted poses/FOVs are the located ones";
  EXPECT_EQ(r.at("sessions_begun"), 1);
  EXPECT_EQ(r.at("sessions_ended"), 1);
  EXPECT_EQ(r.at("instances_destroyed"), 1);
  EXPECT_FALSE(r.at("session_destroyed_while_running").get<bool>());
  const auto states = r.at("states").get<std::vector<std::string>>();
  const std::vector<std::string> want = {"XR_SESSION_STATE_IDLE", "XR_SESSION_STATE_READY",
                                         "XR_SESSION_STATE_SYNCHRONIZED", "XR_SESSION_STATE_VISIBLE",
                                         "XR_SESSION_STATE_FOCUSED"};
  ASSERT_GE(states.size(), want.size());
  EXPECT_EQ(std::vector<std::string>(states.begin(), states.begin() + 5), want);
  const std::vector<std::string> end = {"XR_SESSION_STATE_STOPPING", "XR_SESSION_STATE_IDLE", "XR_SESSION_STATE_EXITING"};
  EXPECT_EQ(std::vector<std::string>(states.end() - 3, states.end()), end);
  // Each eye's image holds a rendered scene, and the two differ (parallax).
  EXPECT_GT(r.at("fewest_distinct_colours").get<int>(), 50);
  const json& layer = r.at("last_layer");
  EXPECT_EQ(layer.at("view_count"), 2);
  EXPECT_GT(layer.at("pixels_differing_between_eyes").get<int>(), fx::kEyeWidth_px * fx::kEyeHeight_px / 50);
  const auto poses = fx::eye_poses(static_cast<double>(layer.at("display_time_ns").get<std::int64_t>()) * 1e-9);
  for (std::size_t k = 0; k < 2; ++k) {
    const json& v = layer.at("views").at(k);
    const auto p = v.at("pose").at("position_m").get<std::vector<float>>();
    EXPECT_FLOAT_EQ(p.at(0), poses[k].position.x);
    EXPECT_FLOAT_EQ(p.at(2), poses[k].position.z);
    const auto fov = v.at("fov_rad").get<std::vector<float>>();
    EXPECT_FLOAT_EQ(fov.at(0), fx::kFov[k].angleLeft);
    EXPECT_FLOAT_EQ(fov.at(1), fx::kFov[k].angleRight);
    EXPECT_FLOAT_EQ(fov.at(2), fx::kFov[k].angleUp);
    EXPECT_FLOAT_EQ(fov.at(3), fx::kFov[k].angleDown);
    EXPECT_EQ(v.at("image_rect"), json({0, 0, fx::kEyeWidth_px, fx::kEyeHeight_px}));
  }
}

TEST_F(XrDisplayTest, LossPendingMakesTheDisplayLost) {
  ASSERT_NO_FATAL_FAILURE(build_scene());
  ::setenv(fx::kLossAfterFramesEnv, "4", 1);
  auto xr = study::app::XrDisplay::open(ctx_->window(), {}, log());
  ASSERT_TRUE(xr.ok()) << xr.error().message();
  int frames = 0;
  for (; frames < 20 && !(*xr)->lost(); ++frames) {
    (void)(*xr)->poll_events();
    if ((*xr)->lost()) break;
    (void)frame(**xr);
  }
  EXPECT_TRUE((*xr)->lost());
  EXPECT_EQ(frames, 4) << "lost right after the fourth rendered frame";
  EXPECT_NE((*xr)->lost_reason().find("LOSS_PENDING"), std::string::npos) << (*xr)->lost_reason();
  EXPECT_EQ((*xr)->lost_reason().find('\n'), std::string::npos);
  xr->reset();
  const json r = read_json(report_path());
  ASSERT_TRUE(r.is_object());
  EXPECT_TRUE(r.at("errors").empty()) << r.at("errors").dump();
  EXPECT_EQ(r.at("projection_layers"), 4);
  EXPECT_EQ(r.at("instances_destroyed"), 1);
  EXPECT_EQ(r.at("swapchains_destroyed"), 2);
}

TEST_F(XrDisplayTest, RuntimeWithoutAHeadsetIsAOneLineError) {
  ::setenv(fx::kNoHeadsetEnv, "1", 1);
  auto xr = study::app::XrDisplay::open(ctx_->window(), {}, log());
  ::unsetenv(fx::kNoHeadsetEnv);
  ASSERT_FALSE(xr.ok());
  const std::string m = xr.error().message();
  EXPECT_NE(m.find("no head-mounted display (xrGetSystem: XR_ERROR_FORM_FACTOR_UNAVAILABLE) on "), std::string::npos)
      << m;
  EXPECT_NE(m.find(fx::kRuntimeName), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  const json r = read_json(report_path());
  ASSERT_TRUE(r.is_object());
  EXPECT_EQ(r.value("sessions_created", 0), 0);
  EXPECT_EQ(r.at("instances_destroyed"), 1) << "the instance is not left behind";
}

TEST_F(XrDisplayTest, NoRuntimeIsAOneLineError) {
  ::setenv("XR_RUNTIME_JSON", (scratch() / "no-such-runtime.json").c_str(), 1);
  auto xr = study::app::XrDisplay::open(ctx_->window(), {}, log());
  ASSERT_FALSE(xr.ok());
  const std::string m = xr.error().message();
  EXPECT_NE(m.find("xrCreateInstance"), std::string::npos) << m;
  EXPECT_NE(m.find("XR_ERROR_"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  EXPECT_FALSE(std::filesystem::exists(report_path()));
}

// `heritage session run` for the multimodal participant of a fresh
// session-test study (the simulated Touch is allowed), in a private Xvfb.
class XrSessionAppTest : public XSessionTest {
 protected:
  void SetUp() override {
    XSessionTest::SetUp();
    if (set_up_failed()) return;
    // The first multimodal participant whose first task is the glazing (the
    // cheaper scene on llvmpipe); two blocks of two hold one.
    std::string failure;
    for (const auto& e : init_and_enroll(source_dir() / "protocols/session-test.json", db_, 4, failure))
      if (code_.empty() && e.arm == "multimodal" && e.order.rfind("ceramic", 0) == 0) code_ = e.code;
    ASSERT_TRUE(failure.empty()) << failure;
    ASSERT_FALSE(code_.empty());
  }

  // Runs the participant's first trial for `seconds`, then the app closes its
  // window (--measure-seconds) and exits 1 with the trial left running.
  std::string run_first_trial(const std::vector<std::string>& env, double seconds) {
    std::vector<std::string> argv = {"/usr/bin/env", std::string(fx::kReportEnv) + "=" + report_path().string()};
    argv.insert(argv.end(), env.begin(), env.end());
    const std::vector<std::string> args = {heritage_bin().string(), "session", "run", "--db", db_.string(),
                                           "--participant", code_, "--size",
                                           std::to_string(kWidth) + "x" + std::to_string(kHeight), "--no-console",
                                           "--measure", measure_path().string(), "--measure-seconds",
                                           std::to_string(seconds)};
    argv.insert(argv.end(), args.begin(), args.end());
    Process app(argv, x_->display());
    EXPECT_TRUE(app.wait_line("instructions", 60)) << app.output();
    const std::string window = xdo_->find_window("Heritage - participant", 10);
    EXPECT_FALSE(window.empty());
    xdo_->run("windowfocus --sync " + window);
    xdo_->move(window, kWidth / 4, kHeight / 2);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    xdo_->tap("Return");
    EXPECT_TRUE(app.wait_line("started (trial 1, attempt 1)", 30)) << app.output();
    EXPECT_EQ(app.wait_exit(60), 1) << app.output();
    return app.output();
  }

  std::int64_t flag_events(study::app::SessionFlag flag) {
    return count("SELECT COUNT(*) FROM event WHERE kind = 'session_flag' AND json_extract(data_json, '$.index') = " +
                 std::to_string(static_cast<int>(flag)));
  }

  std::filesystem::path report_path() const { return scratch() / "fake-openxr-report.json"; }
  std::filesystem::path measure_path() const { return scratch() / "measure.json"; }

  std::string code_;
};

using study::app::SessionFlag;

TEST_F(XrSessionAppTest, MultimodalSessionUsesTheHeadsetThroughOpenXR) {
  const std::string out = run_first_trial({std::string("XR_RUNTIME_JSON=") + HERITAGE_FAKE_OPENXR_JSON}, 3.0);
  EXPECT_NE(out.find(std::string("display: OpenXR headset session on ") + fx::kRuntimeName), std::string::npos) << out;
  EXPECT_EQ(out.find("session ended"), std::string::npos) << out;
  EXPECT_GT(flag_events(SessionFlag::openxr_session), 0) << "the OpenXR session is logged";
  EXPECT_EQ(flag_events(SessionFlag::stereo_preview), 0) << "no stereo-preview flag";
  const json m = read_json(measure_path());
  ASSERT_TRUE(m.is_object());
  EXPECT_TRUE(m.at("openxr_session").get<bool>());
  EXPECT_FALSE(m.at("stereo_preview").get<bool>());
  const json r = read_json(report_path());
  ASSERT_TRUE(r.is_object()) << out;
  EXPECT_TRUE(r.at("errors").empty()) << r.at("errors").dump();
  const int layers = r.value("projection_layers", 0);
  EXPECT_GE(layers, 2) << "the trial's frames went to the headset";
  EXPECT_EQ(r.value("layers_matching_located_views", 0), layers) << "every layer carries the located poses and FOVs";
  EXPECT_GT(r.at("frames_ended").get<int>(), layers) << "the instructions' frames are submitted empty";
  EXPECT_GT(r.at("fewest_distinct_colours").get<int>(), 50) << "each eye's image holds the task's scene";
  EXPECT_EQ(r.at("last_layer").at("view_count"), 2);
  EXPECT_GT(r.at("last_layer").at("pixels_differing_between_eyes").get<int>(), fx::kEyeWidth_px * fx::kEyeHeight_px / 50)
      << "two eyes, not one picture twice";
  EXPECT_EQ(r.at("sessions_ended"), 1) << "the app ended the session when its window closed";
  EXPECT_EQ(r.at("instances_destroyed"), 1);
}

TEST_F(XrSessionAppTest, HeadsetLossMidTrialFallsBackToThePreview) {
  const std::string out = run_first_trial({std::string("XR_RUNTIME_JSON=") + HERITAGE_FAKE_OPENXR_JSON,
                                           std::string(fx::kLossAfterFramesEnv) + "=2"},
                                          4.0);
  EXPECT_NE(out.find("display: the OpenXR headset session ended"), std::string::npos) << out;
  EXPECT_NE(out.find("LOSS_PENDING"), std::string::npos) << out;
  EXPECT_GT(flag_events(SessionFlag::openxr_session), 0);
  EXPECT_GT(flag_events(SessionFlag::stereo_preview), 0) << "the fallback is logged in the trial";
  const json m = read_json(measure_path());
  ASSERT_TRUE(m.is_object());
  EXPECT_TRUE(m.at("openxr_session").get<bool>());
  EXPECT_TRUE(m.at("stereo_preview").get<bool>());
  const json r = read_json(report_path());
  ASSERT_TRUE(r.is_object()) << out;
  EXPECT_TRUE(r.at("errors").empty()) << r.at("errors").dump();
  EXPECT_EQ(r.at("projection_layers"), 2) << "nothing was submitted after the loss";
  EXPECT_EQ(r.at("instances_destroyed"), 1);
}

TEST_F(XrSessionAppTest, NoRuntimeShowsThePreviewAndLogsTheFlag) {
  const std::string out =
      run_first_trial({"XR_RUNTIME_JSON=" + (scratch() / "no-such-runtime.json").string()}, 1.0);
  EXPECT_NE(out.find("display: stereo side-by-side preview, no OpenXR headset session (no OpenXR runtime"),
            std::string::npos)
      << out;
  EXPECT_GT(flag_events(SessionFlag::stereo_preview), 0);
  EXPECT_EQ(flag_events(SessionFlag::openxr_session), 0);
  const json m = read_json(measure_path());
  ASSERT_TRUE(m.is_object());
  EXPECT_FALSE(m.at("openxr_session").get<bool>());
  EXPECT_TRUE(m.at("stereo_preview").get<bool>());
  EXPECT_FALSE(std::filesystem::exists(report_path()));
}

}  // namespace
}  // namespace heritage::testing
