#include "study/app/session_app.hpp"

#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <time.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <ostream>
#include <thread>
#include <vector>

#include "common/clock.hpp"
#include "engine/haptics/openhaptics_device.hpp"
#include "engine/haptics/servo_loop.hpp"
#include "engine/model.hpp"
#include "engine/render/eye_draw.hpp"
#include "engine/render/gl_context.hpp"
#include "engine/render/offscreen_render.hpp"
#include "engine/render/png_writer.hpp"
#include "engine/render/render_scene.hpp"
#include "engine/render/renderer.hpp"
#include "engine/render/stereo.hpp"
#include "engine/step.hpp"
#include "study/app/console_layout.hpp"
#include "study/app/hand_devices.hpp"
#include "study/app/imgui_layer.hpp"
#include "study/app/live_engine.hpp"
#include "study/app/mouse_control.hpp"
#include "study/app/task_view.hpp"
#include "study/app/xr_display.hpp"
#include "study/app/ui/instructions_screen.hpp"
#include "study/app/ui/realism_screen.hpp"
#include "study/app/ui/tlx_screen.hpp"
#include "study/enrollment/enrollment.hpp"
#include "study/logger/logger.hpp"
#include "study/participants/trial_metrics.hpp"
#include "study/protocol/scene_overrides.hpp"
#include "study/session/session.hpp"
#include "study/store/study_store.hpp"

namespace heritage::study::app {

namespace {

namespace hx = engine::haptics;
using common::Result;
using common::Status;

std::int64_t monotonic_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::string task_label(const std::string& task_id) {
  std::string s = task_id;
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

// The console's own window (the participant window is a render::GlContext).
struct WindowDeleter {
  void operator()(GLFWwindow* w) const {
    if (w) glfwDestroyWindow(w);
  }
};
using WindowPtr = std::unique_ptr<GLFWwindow, WindowDeleter>;

Result<WindowPtr> create_console_window(int width_px, int height_px) {
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  WindowPtr w(glfwCreateWindow(width_px, height_px, "Heritage - experimenter console", nullptr, nullptr));
  if (!w) {
    const char* description = nullptr;
    glfwGetError(&description);
    return common::failure("", "", std::string("could not open the experimenter console window: ") +
                                       (description ? description : "unknown GLFW error"));
  }
  return w;
}

// What the GLFW callbacks of one window collected since the last frame.
struct WindowInput {
  ImGuiLayer* layer = nullptr;
  bool route_to_imgui = true;  // false while the participant view owns the mouse (a trial)
  double cursor_x = 0, cursor_y = 0;
  bool left_down = false, right_down = false;
  double drag_dy = 0;           // left-drag, pixels since the last frame
  double orbit_dx = 0, orbit_dy = 0;
  double orbit_total = 0;       // pixels moved in the current right-drag
  int camera_checks = 0;        // right-drags released since the last frame
  double wheel = 0;             // notches since the last frame
  bool done_key = false;        // Enter or Space pressed
  // ImGui 1.86 samples key state once per frame, so a key pressed and
  // released within one frame would go unseen: such a release is held back
  // and delivered after the frame (clear_frame_input).
  std::vector<int> pressed_this_frame;
  std::vector<std::array<int, 4>> deferred_releases;  // key, scancode, action, mods
};

WindowInput* input_of(GLFWwindow* w) { return static_cast<WindowInput*>(glfwGetWindowUserPointer(w)); }

void install_callbacks(GLFWwindow* window, WindowInput* input) {
  glfwSetWindowUserPointer(window, input);
  glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) {
    WindowInput* in = input_of(w);
    if (in->left_down) in->drag_dy += y - in->cursor_y;
    if (in->right_down) {
      in->orbit_dx += x - in->cursor_x;
      in->orbit_dy += y - in->cursor_y;
      in->orbit_total += std::fabs(x - in->cursor_x) + std::fabs(y - in->cursor_y);
    }
    in->cursor_x = x;
    in->cursor_y = y;
  });
  glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int mods) {
    WindowInput* in = input_of(w);
    if (in->layer && in->route_to_imgui) in->layer->on_mouse_button(button, action, mods);
    const bool down = action == GLFW_PRESS;
    if (button == GLFW_MOUSE_BUTTON_LEFT) in->left_down = down;
    if (button == GLFW_MOUSE_BUTTON_RIGHT) {
      if (!down && in->right_down && in->orbit_total >= 3.0) ++in->camera_checks;
      if (down) in->orbit_total = 0;
      in->right_down = down;
    }
  });
  glfwSetScrollCallback(window, [](GLFWwindow* w, double dx, double dy) {
    WindowInput* in = input_of(w);
    if (in->layer && in->route_to_imgui) in->layer->on_scroll(dx, dy);
    in->wheel += dy;
  });
  glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int scancode, int action, int mods) {
    WindowInput* in = input_of(w);
    if (action == GLFW_PRESS) in->pressed_this_frame.push_back(key);
    const bool fast = action == GLFW_RELEASE && std::find(in->pressed_this_frame.begin(), in->pressed_this_frame.end(),
                                                          key) != in->pressed_this_frame.end();
    if (fast) in->deferred_releases.push_back({key, scancode, action, mods});
    else if (in->layer) in->layer->on_key(key, scancode, action, mods);
    if (action == GLFW_PRESS && (key == GLFW_KEY_ENTER || key == GLFW_KEY_KP_ENTER || key == GLFW_KEY_SPACE))
      in->done_key = true;
  });
  glfwSetCharCallback(window, [](GLFWwindow* w, unsigned int c) {
    WindowInput* in = input_of(w);
    if (in->layer) in->layer->on_char(c);
  });
  glfwSetWindowFocusCallback(window, [](GLFWwindow* w, int focused) {
    WindowInput* in = input_of(w);
    if (in->layer) in->layer->on_focus(focused);
  });
  glfwSetCursorEnterCallback(window, [](GLFWwindow* w, int entered) {
    WindowInput* in = input_of(w);
    if (in->layer) in->layer->on_cursor_enter(entered);
  });
}

void clear_frame_input(WindowInput& in) {
  in.pressed_this_frame.clear();
  for (const auto& k : in.deferred_releases)
    if (in.layer) in.layer->on_key(k[0], k[1], k[2], k[3]);
  in.deferred_releases.clear();
  in.drag_dy = in.orbit_dx = in.orbit_dy = in.wheel = 0;
  in.camera_checks = 0;
  in.done_key = false;
}

// The back buffer of the current window as top-row-first RGBA.
Status write_screenshot(const std::filesystem::path& path, int width_px, int height_px) {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width_px, height_px, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  const std::size_t row = static_cast<std::size_t>(width_px) * 4;
  std::vector<std::uint8_t> flipped(rgba.size());
  for (int y = 0; y < height_px; ++y)
    std::copy_n(rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(height_px - 1 - y)), row,
                flipped.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y)));
  return render::write_png_rgba8(path.string(), width_px, height_px, flipped);
}

// One task of the participant's condition: its model (built before the
// session starts, so a bad scene stops it before any window opens) and,
// once the participant window exists, its renderer.
struct TaskAssets {
  TaskCondition condition;
  const Task* spec = nullptr;
  engine::Scene scene;
  std::unique_ptr<engine::Model> model;
  std::optional<render::RenderScene> render_scene;
  std::unique_ptr<render::Renderer> renderer;
  render::OrbitCameraAndLight view;
};

// Frame timing per task, for the console and --measure.
struct TaskTiming {
  std::vector<double> frame_ms;
  std::vector<double> latency_ms;
};

class SessionApp {
 public:
  SessionApp(const SessionAppOptions& options, common::Log& log, std::ostream& progress)
      : options_(options), log_(log), progress_(progress) {}

  Result<SessionAppReport> run();

 private:
  enum class Phase { instructions, trial, questionnaire, done };

  Status open_study();
  Status choose_device();
  Status open_windows();
  Status start_threads();
  Status advance();  // from the session's next step to a phase
  Status start_from_instructions();  // the participant's (or the console's) start: practice, or decline it and start
  Status prepare_task_gpu(TaskAssets& task);
  Status begin_trial();
  Status finish_trial(bool ended_by_experimenter);
  Status stop_servo_world();
  Status release_trial_world();  // stop_servo_world, also when a stalled vendor scheduler never acknowledges
  Status abort_current_task(const std::string& reason);  // the console's Abort task
  Status answer_questionnaire();
  void frame_participant();
  void frame_console();
  void frame_console_controls(const LiveStatus& status);
  void watch_device();  // device loss and recovery, every frame
  void draw_scene(TaskAssets& task, const engine::Snapshot& snapshot, int width_px, int height_px);
  // The vr_stereo condition's display: an OpenXR headset session when a
  // runtime is present, else (or once it ends) the side-by-side preview.
  void open_headset();
  void poll_headset();
  bool headset_frame(TaskAssets* task, const render::OrbitCamera* cam, int width_px, int height_px);
  void fall_back_to_preview(std::string reason);  // by value: it may be the display's own text
  void draw_trial_overlay(TaskAssets& task, const LiveStatus& status);
  void log_app_event(engine::EventKind kind, std::int32_t index, double value = 0.0);
  std::string now() const { return common::system_utc_now(); }
  void say(const std::string& line) { progress_ << "heritage session: " << line << std::endl; }
  Status shutdown();
  Status write_measurements() const;

  const SessionAppOptions& options_;
  common::Log& log_;
  std::ostream& progress_;
  SessionAppReport report_;

  std::optional<store::Database> db_;
  std::optional<Protocol> protocol_;
  std::optional<Session> session_;
  std::vector<TaskAssets> tasks_;
  bool haptics_ = false, stereo_ = false, simulated_device_ = false;

  // Threads and their channels.
  std::unique_ptr<LoggerChannels> channels_;
  std::unique_ptr<Logger> logger_;
  common::Seqlock<HandInput> hand_;
  common::Seqlock<hx::ServoSnapshot> servo_snapshot_;
  std::unique_ptr<hx::OpenHapticsDevice> openhaptics_;
  std::unique_ptr<hx::Device> hand_device_;
  std::unique_ptr<LiveEngine> live_;
  std::unique_ptr<hx::ServoCore> core_;
  std::unique_ptr<hx::ServoLoop> loop_;
  bool servo_running_ = false;
  bool device_lost_ = false;        // the servo side reports the device lost, or its scheduler stalled
  bool device_stalled_ = false;     // the OpenHaptics scheduler stopped calling the servo callback
  std::uint64_t callbacks_seen_ = 0;
  std::int64_t callbacks_changed_ns_ = 0;
  std::string device_loss_detail_;  // the HD error, or "no servo callbacks"

  // Windows (destroyed in reverse: layers, console, then the participant context).
  std::optional<render::GlContext> participant_;
  WindowPtr console_;
  WindowInput participant_input_, console_input_;
  std::unique_ptr<ImGuiLayer> participant_ui_, console_ui_;
  std::unique_ptr<XrDisplay> xr_;  // the headset session (vr_stereo), destroyed before the context
  bool headset_used_ = false, headset_fell_back_ = false, headset_submitted_ = false;
  std::string display_line_ = "Display: stereo side-by-side preview (no OpenXR session; logged)";

  // Study state.
  Phase phase_ = Phase::instructions;
  NextStep next_;
  int task_position_ = 0;
  std::unique_ptr<ui::InstructionsScreen> instructions_;
  std::unique_ptr<ui::TlxScreen> tlx_;
  std::unique_ptr<ui::RealismScreen> realism_;
  std::string questionnaire_task_;
  std::optional<TrialRef> trial_;
  std::unique_ptr<TrialWorld> world_;
  std::optional<MouseControl> control_;
  int camera_checks_ = 0;
  std::int64_t done_until_ns_ = 0;  // the done button is held until then
  std::int64_t trial_started_ns_ = 0;
  bool start_requested_ = false, end_requested_ = false;
  bool withdraw_requested_ = false, abort_requested_ = false, abort_task_requested_ = false;
  bool pause_requested_ = false, resume_requested_ = false;
  char reason_[256] = "";
  std::string console_message_;
  int trials_total_ = 0, trials_done_ = 0;

  // Display timing.
  std::map<std::string, TaskTiming> timing_;
  std::int64_t last_swap_ns_ = 0;
  double last_frame_ms_ = 0, last_latency_ms_ = 0;
  std::vector<float> force_plot_ = std::vector<float>(240, 0.0f);
  std::size_t force_plot_next_ = 0;
  std::uint64_t frame_ = 0;
  std::map<std::string, int> screenshots_taken_;
  bool console_screenshot_due_ = false;
  bool device_lost_screenshot_taken_ = false;
  std::uint64_t device_lost_frame_ = 0;  // frame_ when the device was last lost
  std::string console_screenshot_name_ = "session-console.png";
};

Status SessionApp::open_study() {
  auto db = store::open_study(options_.db_path);
  HERITAGE_TRY(db);
  db_.emplace(std::move(db).value());
  auto protocol = study_protocol(*db_);
  HERITAGE_TRY(protocol);
  protocol_.emplace(std::move(protocol).value());
  auto session = Session::open(*db_, *protocol_, options_.participant_code, "session");
  HERITAGE_TRY(session);
  session_.emplace(std::move(session).value());
  if (is_terminal(session_->state()))
    return common::bad_input("--participant", "",
                             "the session of '" + options_.participant_code + "' is already " +
                                 std::string(to_string(session_->state())) + "; nothing to run");
  const Condition& c = session_->condition();
  haptics_ = c.modality.haptics;
  stereo_ = c.modality.display == "vr_stereo";
  for (const TaskCondition& t : c.tasks) {
    TaskAssets a;
    a.condition = t;
    a.spec = protocol_->find_task(t.task_id);
    if (!a.spec) return common::bad_input(protocol_->source_path.string(), "/tasks", "no task '" + t.task_id + "'");
    auto scene = scene_for_task(*protocol_, *a.spec, t.shader_override);
    HERITAGE_TRY(scene);
    a.scene = std::move(scene).value();
    auto model = engine::Model::build(a.scene);
    HERITAGE_TRY(model);
    a.model = std::make_unique<engine::Model>(std::move(model).value());
    trials_total_ += t.total_trials();
    tasks_.push_back(std::move(a));
  }
  return {};
}

Status SessionApp::choose_device() {
  if (!haptics_) {
    hand_device_ = std::make_unique<MouseDevice>(hand_, 1e-3);
    return {};
  }
  auto device = hx::OpenHapticsDevice::open(hx::OpenHapticsOptions{options_.libhd, ""});
  if (device.ok()) {
    openhaptics_ = std::move(device).value();
    return {};
  }
  if (!protocol_->haptics.allow_simulated_device)
    return common::failure(options_.libhd, "",
                           "the multimodal arm needs a Touch and the OpenHaptics runtime (" + device.error().reason +
                               "); run `heritage devices` to see what is missing (protocol '" + protocol_->id +
                               "' does not allow the simulated device)");
  simulated_device_ = true;
  log_.info("no OpenHaptics device (" + device.error().reason +
            "); the protocol allows the simulated Touch, driven by the mouse");
  glm::dvec3 home{0.0};
  if (!tasks_.empty()) {
    const engine::Scene& s = tasks_.front().scene;
    home = s.hoop ? s.hoop->center_m + glm::dvec3(0.0, MouseControl::kHoverHeight_m, 0.0)
                  : (s.vase ? s.vase->base_center_m : glm::dvec3(0.0));
  }
  hand_.store(HandInput{home, 0});
  hand_device_ = std::make_unique<MouseDrivenTouch>(hand_, home);
  return {};
}

Status SessionApp::open_windows() {
  render::WindowOptions w;
  w.width_px = options_.width_px;
  w.height_px = options_.height_px;
  w.title = "Heritage - participant";
  w.vsync = false;  // paced by the loop; llvmpipe/Xvfb has no vblank
  auto ctx = render::GlContext::create_window(w, log_);
  HERITAGE_TRY(ctx);
  participant_.emplace(std::move(ctx).value());
  GLFWwindow* pw = participant_->window();
  glfwSetWindowPos(pw, 0, 0);
  participant_input_ = WindowInput{};
  install_callbacks(pw, &participant_input_);
  participant_->make_current();
  auto pui = ImGuiLayer::create(pw);
  HERITAGE_TRY(pui);
  participant_ui_ = std::move(pui).value();
  participant_input_.layer = participant_ui_.get();
  if (options_.console) {
    auto cw = create_console_window(560, 620);
    HERITAGE_TRY(cw);
    console_ = std::move(cw).value();
    glfwSetWindowPos(console_.get(), options_.width_px + 16, 0);
    install_callbacks(console_.get(), &console_input_);
    glfwMakeContextCurrent(console_.get());
    glfwSwapInterval(0);
    auto cui = ImGuiLayer::create(console_.get());
    HERITAGE_TRY(cui);
    console_ui_ = std::move(cui).value();
    console_input_.layer = console_ui_.get();
    participant_->make_current();
  }
  say("participant window open (" + participant_->renderer() + ")");
  if (stereo_) open_headset();
  return {};
}

void SessionApp::open_headset() {
  participant_->make_current();
  auto xr = XrDisplay::open(participant_->window(), XrDisplayOptions{}, log_);
  if (!xr.ok()) {
    say("display: stereo side-by-side preview, no OpenXR headset session (" + xr.error().reason + ")");
    return;
  }
  xr_ = std::move(xr).value();
  headset_used_ = true;
  display_line_ = "Display: OpenXR headset session (" + xr_->system_name() + ")";
  say("display: OpenXR headset session on " + xr_->runtime_name() + " (" + xr_->system_name() + ", " +
      std::to_string(xr_->eye_size_px().x) + "x" + std::to_string(xr_->eye_size_px().y) + " per eye)");
}

void SessionApp::poll_headset() {
  if (!xr_->poll_events().ok() || xr_->lost()) fall_back_to_preview(xr_->lost_reason());
}

void SessionApp::fall_back_to_preview(std::string reason) {
  participant_->make_current();
  xr_.reset();
  headset_fell_back_ = true;
  display_line_ = "Display: stereo side-by-side preview (the headset session ended; logged)";
  say("display: the OpenXR headset session ended (" + reason + "); stereo side-by-side preview from now on");
  if (phase_ == Phase::trial && trial_)
    log_app_event(engine::EventKind::session_flag, static_cast<std::int32_t>(SessionFlag::stereo_preview));
}

// One headset frame per participant frame: the task's two eyes (mirrored
// side by side into the window) during a trial, an empty frame otherwise.
// True when the eyes were drawn into the window.
bool SessionApp::headset_frame(TaskAssets* task, const render::OrbitCamera* cam, int width_px, int height_px) {
  headset_submitted_ = true;
  // The LOCAL space's origin (where the head starts) is the task camera's eye.
  auto f = xr_->begin_frame(cam ? cam->view() : glm::mat4(1.0f), cam ? cam->near_m : 0.01f, cam ? cam->far_m : 10.0f);
  if (!f.ok()) {
    fall_back_to_preview(f.error().reason);
    return false;
  }
  const bool draw = task && cam && f->began && f->should_render;
  Status s;
  if (draw) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, width_px, height_px);
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    const int half = width_px / 2;
    for (int k = 0; k < 2 && s.ok(); ++k) {
      s = xr_->begin_eye(k);
      if (!s.ok()) break;
      const glm::ivec2 size = f->size_px[static_cast<std::size_t>(k)];
      render::DrawOptions o;
      o.timed = false;
      if (auto d = render::draw_eye(*task->renderer, f->eyes[static_cast<std::size_t>(k)], task->view.light,
                                    render::Viewport{0, 0, size.x, size.y}, o);
          !d.ok())
        log_.warning(d.error().message());
      s = xr_->end_eye(k, glm::ivec4(k * half, 0, half, height_px));
    }
    glViewport(0, 0, width_px, height_px);
  }
  if (f->began) {
    const Status ended = xr_->end_frame();
    if (s.ok()) s = ended;
  }
  if (!s.ok() || xr_->lost()) {
    fall_back_to_preview(s.ok() ? xr_->lost_reason() : s.error().reason);
    return false;
  }
  return draw;
}

Status SessionApp::start_threads() {
  channels_ = std::make_unique<LoggerChannels>(1 << 14, 1 << 16);
  LoggerOptions lo;
  lo.telemetry_rate_Hz = protocol_->telemetry_rate_Hz;
  auto logger = Logger::start(options_.db_path, *channels_, lo);
  HERITAGE_TRY(logger);
  logger_ = std::move(logger).value();
  hx::Device& device = openhaptics_ ? static_cast<hx::Device&>(*openhaptics_) : *hand_device_;
  live_ = std::make_unique<LiveEngine>(*channels_, device.limits().servo_period_s, protocol_->telemetry_rate_Hz);
  core_ = std::make_unique<hx::ServoCore>(
      device, hx::bind_step(*live_), hx::SafetyParams::for_device(device.limits()),
      hx::PassivityParams::for_device(device.limits(), haptics_ && protocol_->haptics.passivity_control), nullptr,
      &servo_snapshot_);
  live_->set_core(core_.get());
  if (openhaptics_) live_->set_loss_signal(loss_signal_of(*openhaptics_));
  if (openhaptics_) {
    HERITAGE_TRY(openhaptics_->start(*core_));
  } else {
    hx::ServoLoopParams p;
    p.period_s = device.limits().servo_period_s;
    loop_ = std::make_unique<hx::ServoLoop>(*core_, p);
    common::Log quiet = common::Log::to_stderr();
    HERITAGE_TRY(loop_->start(haptics_ ? log_ : quiet));
  }
  servo_running_ = true;
  say(std::string("haptic servo thread running on ") + std::string(device.name()));
  return {};
}

Status SessionApp::prepare_task_gpu(TaskAssets& task) {
  if (task.renderer) return {};
  participant_->make_current();
  render::RenderSceneOptions ro;
  ro.fabric_resolution = 96;
  ro.thread_map_resolution = 512;
  ro.albedo_width = 512;
  ro.albedo_height = 256;
  engine::Snapshot initial = engine::make_snapshot(*task.model);
  task.render_scene.emplace(render::build_render_scene(task.scene, render::dynamics_from_snapshot(initial), ro));
  auto renderer = render::Renderer::create(*task.render_scene);
  HERITAGE_TRY(renderer);
  task.renderer = std::move(renderer).value();
  task.view = task_view(*task.render_scene, *task.model, options_.width_px, options_.height_px, stereo_);
  return {};
}

Status SessionApp::advance() {
  auto next = session_->next();
  HERITAGE_TRY(next);
  next_ = *next;
  if (next_.kind == NextStep::Kind::trial) {
    task_position_ = next_.task_position;
    TaskAssets& task = tasks_.at(static_cast<std::size_t>(task_position_));
    HERITAGE_TRY(prepare_task_gpu(task));
    // Before a task's first trial, a protocol's practice trial is offered
    // (the participant runs it or declines it); after it, the instructions
    // come again for the first counted trial.
    std::string label = task_label(task.condition.task_id);
    if (!next_.practice && task.condition.trials > 1)
      label += " - trial " + std::to_string(next_.trial_index + 1 - (task.condition.practice_trial ? 1 : 0)) + " of " +
               std::to_string(task.condition.trials);
    instructions_ = std::make_unique<ui::InstructionsScreen>(label, task.spec->instructions, next_.practice);
    phase_ = Phase::instructions;
    say("instructions " + task.condition.task_id + " " + std::to_string(next_.trial_index) +
        (next_.practice ? " (practice offered)" : ""));
    return {};
  }
  if (next_.kind == NextStep::Kind::questionnaires && !next_.pending.empty()) {
    const auto& [task_id, instrument] = next_.pending.front();
    questionnaire_task_ = task_id;
    std::string within = task_id;
    for (const auto& t : tasks_)
      if (t.condition.task_id == task_id) within = t.condition.within_level;
    if (instrument == Questionnaire::nasa_tlx) {
      tlx_ = std::make_unique<ui::TlxScreen>(task_label(task_id),
                                             ui::tlx_order_seed(protocol_->seed, session_->code(), task_id),
                                             protocol_->nasa_tlx_weighted);
      realism_.reset();
      say("questionnaire nasa_tlx " + task_id);
    } else {
      realism_ = std::make_unique<ui::RealismScreen>(
          task_label(task_id), ui::realism_question(ui::realism_material_for(within)));
      tlx_.reset();
      say("questionnaire realism_likert7 " + task_id);
    }
    phase_ = Phase::questionnaire;
    return {};
  }
  if (!is_terminal(session_->state())) HERITAGE_TRY(session_->complete(now()));
  phase_ = Phase::done;
  say("complete");
  return {};
}

void SessionApp::log_app_event(engine::EventKind kind, std::int32_t index, double value) {
  EngineCommand c;
  c.kind = EngineCommand::Kind::log_event;
  c.event.kind = kind;
  c.event.index = index;
  c.event.value = value;
  if (!live_->send(c)) log_.warning("the engine command queue is full; an app event was not logged");
}

Status SessionApp::begin_trial() {
  TaskAssets& task = tasks_.at(static_cast<std::size_t>(task_position_));
  auto ref = session_->begin_trial(now());
  HERITAGE_TRY(ref);
  trial_ = *ref;
  world_ = std::make_unique<TrialWorld>(*task.model);
  control_.emplace(task.scene, task.view.camera, stereo_ ? options_.width_px / 2 : options_.width_px,
                   options_.height_px);
  if (participant_input_.cursor_x > 0 || participant_input_.cursor_y > 0) {
    const int half = options_.width_px / 2;
    control_->cursor(stereo_ ? std::fmod(participant_input_.cursor_x, half) : participant_input_.cursor_x,
                     participant_input_.cursor_y);
  }
  hand_.store(HandInput{control_->hand_m(), 0});
  camera_checks_ = 0;
  EngineCommand start;
  start.kind = EngineCommand::Kind::start_trial;
  start.world = world_.get();
  start.trial_id = trial_->trial_id;
  if (!live_->send(start)) return common::failure("", "", "the engine command queue is full");
  if (stereo_ && !xr_)
    log_app_event(engine::EventKind::session_flag, static_cast<std::int32_t>(SessionFlag::stereo_preview));
  if (xr_) log_app_event(engine::EventKind::session_flag, static_cast<std::int32_t>(SessionFlag::openxr_session));
  if (simulated_device_)
    log_app_event(engine::EventKind::session_flag, static_cast<std::int32_t>(SessionFlag::simulated_device));
  if (trial_->practice) log_app_event(engine::EventKind::session_flag, static_cast<std::int32_t>(SessionFlag::practice));
  participant_input_.route_to_imgui = false;
  clear_frame_input(participant_input_);
  trial_started_ns_ = monotonic_ns();
  phase_ = Phase::trial;
  say("trial " + trial_->task_id + " " + std::to_string(trial_->trial_index) + " started (trial " +
      std::to_string(trial_->trial_id) + ", attempt " + std::to_string(trial_->attempt) + ")");
  return {};
}

Status SessionApp::stop_servo_world() {
  EngineCommand stop;
  stop.kind = EngineCommand::Kind::stop_trial;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (!live_->send(stop)) {
    if (std::chrono::steady_clock::now() > deadline) return common::failure("", "", "the engine command queue stays full");
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  while (!live_->acknowledged()) {
    if (std::chrono::steady_clock::now() > deadline)
      return common::failure("", "", "the haptic servo thread stopped answering (no acknowledgement in 2 s)");
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return {};
}

Status SessionApp::release_trial_world() {
  Status released = stop_servo_world();
  // A stalled vendor scheduler never acknowledges: stop it, then its
  // queued pause (logged as device_lost) and stop run here, and the world is ours.
  if (!released.ok() && device_stalled_ && openhaptics_) {
    openhaptics_->stop();
    servo_running_ = false;
    live_->apply_pending_after_stop();
    released = {};
  }
  return released;
}

// The running trial (if any) ends `aborted`, the task's other trials and its
// questionnaires are not run (Session::abort_task), and the session goes on
// with the next task's instructions (or the questionnaires).
Status SessionApp::abort_current_task(const std::string& reason) {
  const TaskAssets& task = tasks_.at(static_cast<std::size_t>(task_position_));
  const std::string task_id = task.condition.task_id;
  const int index = phase_ == Phase::trial && trial_ ? trial_->trial_index : next_.trial_index;
  if (phase_ == Phase::trial) HERITAGE_TRY(release_trial_world());
  HERITAGE_TRY(session_->abort_task(task_id, reason, now()));
  trials_total_ -= task.condition.total_trials() - index;  // the progress bar no longer counts the trials not run
  say("task aborted " + task_id + ": " + reason);
  console_message_ = "Task " + task_id + " aborted: " + reason;
  reason_[0] = '\0';
  trial_.reset();
  world_.reset();
  control_.reset();
  participant_input_.route_to_imgui = true;
  return advance();
}

Status SessionApp::finish_trial(bool ended_by_experimenter) {
  HERITAGE_TRY(stop_servo_world());
  const LiveStatus status = live_->status();
  TaskAssets& task = tasks_.at(static_cast<std::size_t>(task_position_));
  // The servo thread has let go of the world (acknowledged): its state is ours now.
  const auto named = participants::trial_metrics(*task.model, world_->state, {camera_checks_, status.retries});
  std::vector<Metric> metrics;
  for (const auto& [name, value] : named) metrics.push_back({name, value, participants::metric_unit(name)});
  if (ended_by_experimenter) metrics.push_back({"ended_by_experimenter", 1.0, "1"});
  HERITAGE_TRY(session_->end_trial(*trial_, metrics, now(), [this] { return logger_->flush(); }));
  ++report_.trials_committed;
  ++trials_done_;
  std::string summary;
  for (const auto& m : metrics) {
    if (m.name == "tct_s" || m.name == "error_rate_percent" || m.name == "stitched" || m.name == "coverage_percent")
      summary += " " + m.name + "=" + std::to_string(m.value);
  }
  say("trial " + trial_->task_id + " " + std::to_string(trial_->trial_index) + " committed" + summary);
  trial_.reset();
  world_.reset();
  control_.reset();
  participant_input_.route_to_imgui = true;
  return advance();
}

Status SessionApp::start_from_instructions() {
  // Declining the practice is recorded (Session::skip_practice) and starts
  // the first counted trial at once. Without a choice (the console's Start)
  // the session's next trial runs: the practice, when one is offered.
  if (next_.kind == NextStep::Kind::trial && next_.practice && instructions_ &&
      instructions_->choice() == ui::InstructionsChoice::start_task) {
    const std::string task_id = tasks_.at(static_cast<std::size_t>(next_.task_position)).condition.task_id;
    HERITAGE_TRY(session_->skip_practice(task_id, now()));
    say("practice declined " + task_id);
    --trials_total_;  // the progress bar's total counted the practice
    HERITAGE_TRY(advance());
    if (phase_ != Phase::instructions) return {};
  }
  return begin_trial();
}

Status SessionApp::answer_questionnaire() {
  if (tlx_ && tlx_->done()) {
    // The pairs' order and sides go with the response, in its transaction.
    HERITAGE_TRY(session_->record_tlx(questionnaire_task_, tlx_->response(), now(), tlx_->presentation_record()));
    say("recorded nasa_tlx " + questionnaire_task_);
    tlx_.reset();
    return advance();
  }
  if (realism_ && realism_->done()) {
    HERITAGE_TRY(session_->record_realism(questionnaire_task_, *realism_->rating(), now()));
    say("recorded realism_likert7 " + questionnaire_task_ + " = " + std::to_string(*realism_->rating()));
    realism_.reset();
    return advance();
  }
  return {};
}

void SessionApp::draw_scene(TaskAssets& task, const engine::Snapshot& snapshot, int width_px, int height_px) {
  task.renderer->update(snapshot);
  const render::OrbitCamera& cam = control_ ? control_->camera() : task.view.camera;
  if (!stereo_) {
    glViewport(0, 0, width_px, height_px);
    render::CameraView view{cam.view(), cam.projection(static_cast<float>(width_px) / static_cast<float>(height_px)),
                            cam.eye_position_m()};
    render::DrawOptions o;
    o.timed = false;
    if (auto s = task.renderer->draw(view, task.view.light, o); !s.ok()) log_.warning(s.error().message());
    return;
  }
  if (xr_ && headset_frame(&task, &cam, width_px, height_px)) return;
  const render::Viewport window{0, 0, width_px, height_px};
  render::DrawOptions o;
  o.timed = false;
  if (auto s = render::draw_stereo_side_by_side(*task.renderer, render::side_by_side_eye_views(cam, window),
                                                task.view.light, window, o);
      !s.ok())
    log_.warning(s.error().message());
}

void SessionApp::draw_trial_overlay(TaskAssets& task, const LiveStatus& status) {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  // The stencil's target points, the next one highlighted (the marks on the silk).
  // (Not over the headset's mirror: its eyes are the runtime's, not the preview's.)
  if (control_ && task.model->stencil() && !xr_) {
    const auto& stencil = *task.model->stencil();
    const glm::dvec3 c = task.scene.hoop->center_m;
    const int eyes = stereo_ ? 2 : 1;
    const float half = static_cast<float>(options_.width_px) / 2.0f;
    for (std::size_t i = 0; i < stencil.size(); ++i) {
      const glm::dvec3 p{c.x + stencil[i].plane_m.x, c.y, c.z + stencil[i].plane_m.y};
      const glm::dvec2 px = control_->viewport_px_of(p);
      for (int k = 0; k < eyes; ++k) {
        const ImVec2 at(static_cast<float>(px.x) + (k == 1 ? half : 0.0f), static_cast<float>(px.y));
        dl->AddCircle(at, 4.0f, IM_COL32(255, 235, 120, 220), 12, 1.5f);
      }
    }
  }
  ImGui::SetNextWindowPos(ImVec2(8, 8));
  ImGui::SetNextWindowBgAlpha(0.55f);
  ImGui::Begin("##trial", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs |
                   ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoFocusOnAppearing);
  ImGui::Text("%s%s  %.1f s", task_label(task.condition.task_id).c_str(), trial_ && trial_->practice ? " (practice)" : "",
              status.trial_time_s);
  if (task.scene.embroidery)
    ImGui::TextUnformatted("Mouse: needle on the silk. Wheel / left-drag: depth. Right-drag: look around.");
  else
    ImGui::TextUnformatted("Mouse: brush on the vase. Wheel / left-drag: distance. Right-drag: look around. Enter: done.");
  if (stereo_ && !xr_)
    ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f),
                       "Stereo preview (side by side): no OpenXR headset session is used.");
  if (xr_) ImGui::TextUnformatted("Headset (OpenXR): this window mirrors the two eyes.");
  if (simulated_device_)
    ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "Simulated Touch driven by the mouse (pilot/test protocol).");
  ImGui::End();
  if (status.paused || device_lost_) {
    const ImVec2 size = ImGui::GetMainViewport()->Size;
    ImGui::SetNextWindowPos(ImVec2(size.x * 0.5f, size.y * 0.5f), 0, ImVec2(0.5f, 0.5f));
    ImGui::Begin("##paused", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs);
    if (device_lost_)
      ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.35f, 1.0f), "Paused: the haptic device stopped answering. Please wait.");
    else
      ImGui::TextUnformatted("Paused. Please wait for the experimenter.");
    ImGui::End();
  }
}

void SessionApp::frame_participant() {
  participant_->make_current();
  headset_submitted_ = false;
  if (xr_) poll_headset();
  int width = 0, height = 0;
  glfwGetFramebufferSize(participant_->window(), &width, &height);
  participant_ui_->begin_frame();
  glViewport(0, 0, width, height);
  std::int64_t drawn_published_ns = 0;
  if (phase_ == Phase::trial && world_) {
    TaskAssets& task = tasks_.at(static_cast<std::size_t>(task_position_));
    WindowInput& in = participant_input_;
    const int half = options_.width_px / 2;
    control_->set_viewport(stereo_ ? half : width, height);
    if (in.orbit_dx != 0 || in.orbit_dy != 0) control_->right_drag(in.orbit_dx, in.orbit_dy);
    for (int k = 0; k < in.camera_checks; ++k) {
      ++camera_checks_;
      log_app_event(engine::EventKind::camera_check, -1, 0.0);
    }
    // A left-drag sets depth only: the tool's place on the plane stays where the drag began.
    if (!in.left_down && in.drag_dy == 0)
      control_->cursor(stereo_ ? std::fmod(in.cursor_x, static_cast<double>(half)) : in.cursor_x, in.cursor_y);
    if (in.wheel != 0) control_->wheel(in.wheel);
    if (in.drag_dy != 0) control_->left_drag(in.drag_dy);
    if (in.done_key) done_until_ns_ = monotonic_ns() + 60'000'000;
    const std::uint32_t buttons = monotonic_ns() < done_until_ns_ ? engine::button_done : 0u;
    hand_.store(HandInput{control_->hand_m(), buttons});
    world_->frames.refresh();
    const LiveFrame& frame = world_->frames.front();
    drawn_published_ns = frame.published_ns;
    if (options_.render) draw_scene(task, frame.snapshot, width, height);
    draw_trial_overlay(task, live_->status());
  } else {
    glClearColor(0.06f, 0.065f, 0.08f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (phase_ == Phase::instructions && instructions_) {
      if (instructions_->draw() == ui::ScreenResult::done) start_requested_ = true;
    } else if (phase_ == Phase::questionnaire) {
      if (tlx_) tlx_->draw();
      if (realism_) realism_->draw();
    } else if (phase_ == Phase::done) {
      ImGui::SetNextWindowPos(ImVec2(20, 20));
      ImGui::Begin("##done", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize);
      ImGui::TextUnformatted("Thank you: the session is complete.");
      ImGui::End();
    }
  }
  if (xr_ && !headset_submitted_) (void)headset_frame(nullptr, nullptr, width, height);
  clear_frame_input(participant_input_);
  participant_ui_->end_frame();

  // Screenshots for the documentation: each task mid-trial, and the console with it.
  if (options_.screenshot_dir && phase_ == Phase::trial && trial_) {
    // The last frame of the trial, when the glaze or the stitches are there to see.
    int& taken = screenshots_taken_[trial_->task_id];
    if (taken == 0 && live_->status().task_done && live_->status().trial_id == trial_->trial_id) {
      const auto path = *options_.screenshot_dir / ("session-" + trial_->task_id + ".png");
      if (auto s = write_screenshot(path, width, height); !s.ok()) log_.warning(s.error().message());
      taken = 1;
      console_screenshot_due_ = true;
    }
    // The participant's view at the first device loss, with its notice (an
    // auto-sized ImGui window shows from its second frame).
    if (device_lost_ && !device_lost_screenshot_taken_ && frame_ >= device_lost_frame_ + 3) {
      const auto path = *options_.screenshot_dir / "session-device-lost.png";
      if (auto s = write_screenshot(path, width, height); !s.ok()) log_.warning(s.error().message());
      device_lost_screenshot_taken_ = true;
    }
  }
  participant_->swap_buffers();
  const std::int64_t shown_ns = monotonic_ns();
  if (phase_ == Phase::trial && trial_ && drawn_published_ns > 0) {
    TaskTiming& tt = timing_[trial_->task_id];
    last_latency_ms_ = static_cast<double>(shown_ns - drawn_published_ns) * 1e-6;
    if (last_swap_ns_ > 0) {
      last_frame_ms_ = static_cast<double>(shown_ns - last_swap_ns_) * 1e-6;
      if (tt.frame_ms.size() < 200000) tt.frame_ms.push_back(last_frame_ms_);
    }
    if (tt.latency_ms.size() < 200000) tt.latency_ms.push_back(last_latency_ms_);
  }
  last_swap_ns_ = shown_ns;
}

// The controls, at the fixed places of console_layout.hpp; a control that
// does not apply now is drawn disabled rather than hidden, so none moves.
void SessionApp::frame_console_controls(const LiveStatus& status) {
  namespace cl = console_layout;
  auto button = [](const char* label, const cl::Rect& r, bool enabled) {
    ImGui::SetCursorPos(ImVec2(r.x_px, r.y_px));
    ImGui::BeginDisabled(!enabled);
    const bool pressed = ImGui::Button(label, ImVec2(r.width_px, r.height_px));
    ImGui::EndDisabled();
    return pressed && enabled;
  };
  const bool trial = phase_ == Phase::trial;
  if (button("Start trial", cl::start, phase_ == Phase::instructions && !device_lost_)) start_requested_ = true;
  if (button("Pause", cl::pause, trial && !status.paused)) pause_requested_ = true;
  if (button("Resume", cl::resume, trial && status.paused)) resume_requested_ = true;
  if (button("Next (end trial now)", cl::next, trial && !device_lost_)) end_requested_ = true;
  ImGui::SetCursorPos(ImVec2(cl::reason.x_px, cl::reason.y_px));
  ImGui::SetNextItemWidth(cl::reason.width_px - 56);
  ImGui::InputText("Reason", reason_, sizeof reason_);
  const bool open = phase_ != Phase::done;
  if (button("Abort session", cl::abort, open)) abort_requested_ = true;
  if (button("Withdraw participant", cl::withdraw, open)) withdraw_requested_ = true;
  if (button("Abort task", cl::abort_task, phase_ == Phase::instructions || trial)) abort_task_requested_ = true;
  ImGui::SetCursorPos(ImVec2(8, cl::status_y_px));
  if (!console_message_.empty()) {
    const ImVec4 colour = device_lost_ ? ImVec4(1, 0.3f, 0.3f, 1) : ImVec4(0.9f, 0.9f, 0.9f, 1);
    ImGui::PushStyleColor(ImGuiCol_Text, colour);
    ImGui::TextWrapped("%s", console_message_.c_str());
    ImGui::PopStyleColor();
  }
  ImGui::Separator();
}

void SessionApp::frame_console() {
  if (!console_) return;
  const LiveStatus status = live_->status();
  const hx::ServoSnapshot servo = servo_snapshot_.load();
  force_plot_[force_plot_next_] = static_cast<float>(glm::length(servo.sent_force_N));
  force_plot_next_ = (force_plot_next_ + 1) % force_plot_.size();
  console_ui_->begin_frame();
  int width = 0, height = 0;
  glfwGetFramebufferSize(console_.get(), &width, &height);
  glViewport(0, 0, width, height);
  glClearColor(0.1f, 0.1f, 0.11f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(width), static_cast<float>(height)));
  ImGui::Begin("Experimenter console", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                                    ImGuiWindowFlags_NoCollapse);
  frame_console_controls(status);
  const Condition& c = session_->condition();
  ImGui::Text("Participant %s   stratum %s", c.participant_code.c_str(), c.stratum.c_str());
  std::string arm;
  for (const auto& [factor, level] : c.arm) arm += factor + "=" + level + " ";
  ImGui::Text("Arm: %s%s", arm.c_str(), c.sub_arm ? ("(" + *c.sub_arm + ")").c_str() : "");
  ImGui::Text("Presentation: %s, %s, haptics %s", c.modality.input.c_str(), c.modality.display.c_str(),
              c.modality.haptics ? "on" : "off");
  std::string order;
  for (const auto& t : c.tasks)
    order += (t.position ? " -> " : "") + t.task_id + (t.shader_override ? " [" + *t.shader_override + "]" : "");
  ImGui::Text("Order: %s", order.c_str());
  const char* phase = phase_ == Phase::instructions ? "instructions"
                      : phase_ == Phase::trial      ? "trial running"
                      : phase_ == Phase::questionnaire ? "questionnaire"
                                                       : "complete";
  std::string now_doing = phase_ == Phase::questionnaire ? questionnaire_task_
                          : phase_ == Phase::done        ? std::string()
                                                         : tasks_.at(static_cast<std::size_t>(task_position_)).condition.task_id;
  ImGui::Text("Now: %s %s%s", phase, now_doing.c_str(), trial_ && trial_->practice ? " (practice)" : "");
  ImGui::ProgressBar(trials_total_ ? static_cast<float>(trials_done_) / static_cast<float>(trials_total_) : 0.0f,
                     ImVec2(-1, 0), (std::to_string(trials_done_) + " / " + std::to_string(trials_total_) + " trials").c_str());
  if (stereo_)
    ImGui::TextColored(xr_ ? ImVec4(0.5f, 0.9f, 0.5f, 1) : ImVec4(1, 0.8f, 0.3f, 1), "%s", display_line_.c_str());
  if (simulated_device_) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "Device: simulated Touch (protocol allows it; logged)");
  if (device_lost_)
    ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "DEVICE LOST (%s): force zeroed, trial paused. Resume when it is back, or abort / withdraw.",
                       device_loss_detail_.c_str());
  else if (status.device_losses > 0)
    ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "The haptic device was lost %llu time(s) and answers again.",
                       static_cast<unsigned long long>(status.device_losses));
  ImGui::Separator();
  ImGui::Text("Haptic loop: %.0f Hz  jitter p50 %.0f us  p99 %.0f us  overruns %llu", status.rate_Hz,
              status.jitter_p50_us, status.jitter_p99_us, static_cast<unsigned long long>(status.overruns));
  ImGui::Text("Trial time %.2f s   retries %d   step warnings %llu", status.trial_time_s, status.retries,
              static_cast<unsigned long long>(status.step_warnings));
  std::vector<float> plot(force_plot_.size());
  for (std::size_t i = 0; i < plot.size(); ++i) plot[i] = force_plot_[(force_plot_next_ + i) % force_plot_.size()];
  ImGui::PlotLines("|F| sent [N]", plot.data(), static_cast<int>(plot.size()), 0, nullptr, 0.0f, 3.5f, ImVec2(ImGui::GetContentRegionAvail().x - 110.0f, 60));
  const hx::SafetyCounters& sc = servo.safety;
  ImGui::Text("Safety: clamp %llu  impulse %llu  watchdog %llu/%llu",
              static_cast<unsigned long long>(sc.force_clamp), static_cast<unsigned long long>(sc.impulse_limit),
              static_cast<unsigned long long>(sc.watchdog_stale_sample), static_cast<unsigned long long>(sc.watchdog_tick_gap));
  ImGui::Text("        velocity %llu  workspace %llu  safe-state entries %llu",
              static_cast<unsigned long long>(sc.velocity_limit), static_cast<unsigned long long>(sc.workspace_limit),
              static_cast<unsigned long long>(sc.safe_state_entries));
  ImGui::Text("Passivity: E %.4f J  alpha %.3f N*s/m", servo.passivity.energy_J, servo.passivity.alpha_Ns_per_m);
  double frame_p50 = 0, latency_p50 = 0;
  if (trial_) {
    const TaskTiming& tt = timing_[trial_->task_id];
    auto recent = [](const std::vector<double>& v) {
      return std::vector<double>(v.end() - static_cast<std::ptrdiff_t>(std::min<std::size_t>(v.size(), 120)), v.end());
    };
    frame_p50 = quantile(recent(tt.frame_ms), 0.5);
    latency_p50 = quantile(recent(tt.latency_ms), 0.5);
  }
  ImGui::Text("Display (median of 120 frames): frame %.1f ms  snapshot->display %.1f ms", frame_p50, latency_p50);
  ImGui::Text("Logger: events dropped %llu  samples dropped %llu",
              static_cast<unsigned long long>(channels_->events_dropped()),
              static_cast<unsigned long long>(channels_->samples_dropped()));
  ImGui::End();
  clear_frame_input(console_input_);
  console_ui_->end_frame();
  if (console_screenshot_due_ && options_.screenshot_dir) {
    const auto path = *options_.screenshot_dir / console_screenshot_name_;
    if (auto s = write_screenshot(path, width, height); !s.ok()) log_.warning(s.error().message());
    console_screenshot_due_ = false;
    console_screenshot_name_ = "session-console.png";
  }
  glfwSwapBuffers(console_.get());
  participant_->make_current();
}

void SessionApp::watch_device() {
  if (!openhaptics_ || !servo_running_) return;
  // The servo side marks a lost device itself (LiveEngine: zero force, pause,
  // event); a scheduler that stops calling back is seen only from here.
  constexpr std::int64_t kStall_ns = 500'000'000;
  const std::int64_t now_ns = monotonic_ns();
  const std::uint64_t callbacks = openhaptics_->callbacks();
  if (callbacks != callbacks_seen_ || callbacks_changed_ns_ == 0) {
    callbacks_seen_ = callbacks;
    callbacks_changed_ns_ = now_ns;
  }
  const bool stalled = now_ns - callbacks_changed_ns_ > kStall_ns;
  if (stalled && !device_stalled_ && phase_ == Phase::trial) {
    // Applied (and logged) by the servo thread if the scheduler comes back.
    EngineCommand p;
    p.kind = EngineCommand::Kind::pause;
    p.event.index = static_cast<std::int32_t>(PauseReason::device_lost);
    (void)live_->send(p);
  }
  device_stalled_ = stalled;
  const bool lost = live_->status().device_lost || stalled;
  if (lost == device_lost_) return;
  device_lost_ = lost;
  if (lost) {
    device_lost_frame_ = frame_;
    device_loss_detail_ = stalled ? "no servo callbacks for 0.5 s" : std::string(hx::hd::error_name(openhaptics_->loss_error()));
    console_message_ = "The haptic device stopped answering (" + device_loss_detail_ + "): " +
                       (stalled ? "no force is sent" : "force zeroed") +
                       " and the trial paused. When it answers again, Resume; otherwise abort the session or "
                       "withdraw the participant.";
    // A stalled scheduler cannot be sent a zero: the runtime holds no force without its callbacks.
    say("device lost (" + device_loss_detail_ + "): " + (stalled ? "no force is sent" : "force zeroed") +
        (phase_ == Phase::trial ? ", trial paused" : ""));
    if (options_.screenshot_dir && !console_screenshot_due_) {
      console_screenshot_name_ = "session-console-device-lost.png";
      console_screenshot_due_ = true;
    }
  } else {
    console_message_ = "The haptic device answers again: Resume the trial, or abort / withdraw.";
    say("device answers again");
  }
}

Status SessionApp::write_measurements() const {
  if (!options_.measure_path) return {};
  nlohmann::ordered_json j;
  j["gl_renderer"] = participant_ ? participant_->renderer() : "";
  j["software_rasterizer"] = participant_ ? participant_->is_software() : false;
  j["render"] = options_.render;
  j["stereo_preview"] = stereo_ && (!headset_used_ || headset_fell_back_);
  j["openxr_session"] = headset_used_;
  j["width_px"] = options_.width_px;
  j["height_px"] = options_.height_px;
  nlohmann::ordered_json tasks = nlohmann::ordered_json::object();
  for (const auto& [task, t] : timing_) {
    tasks[task] = {{"frames", t.frame_ms.size()},
                   {"frame_ms_p50", quantile(t.frame_ms, 0.5)},
                   {"frame_ms_p99", quantile(t.frame_ms, 0.99)},
                   {"snapshot_to_display_ms_p50", quantile(t.latency_ms, 0.5)},
                   {"snapshot_to_display_ms_p99", quantile(t.latency_ms, 0.99)}};
  }
  j["tasks"] = tasks;
  if (loop_) {
    const hx::PeriodStats& st = loop_->stats();
    j["servo"] = {{"ticks", st.count()},
                  {"realtime", loop_->realtime()},
                  {"lateness_us_p50", st.quantile_us(0.5)},
                  {"lateness_us_p99", st.quantile_us(0.99)},
                  {"lateness_us_max", st.max_us()},
                  {"overruns", st.overruns()},
                  {"missed", st.missed()},
                  {"elapsed_s", loop_->elapsed_s()}};
  }
  std::ofstream out(*options_.measure_path);
  out << j.dump(2) << '\n';
  if (!out) return common::failure(options_.measure_path->string(), "", "could not write the measurements");
  return {};
}

Status SessionApp::shutdown() {
  if (servo_running_) {
    if (openhaptics_) openhaptics_->stop();
    if (loop_) loop_->stop();
    servo_running_ = false;
  }
  Status logged;
  if (logger_) logged = logger_->stop();
  if (participant_) participant_->make_current();
  xr_.reset();
  for (auto& t : tasks_) t.renderer.reset();
  console_ui_.reset();
  participant_ui_.reset();
  console_.reset();
  return logged;
}

Result<SessionAppReport> SessionApp::run() {
  HERITAGE_TRY(open_study());
  HERITAGE_TRY(choose_device());
  auto resumed = session_->resume(now());
  HERITAGE_TRY(resumed);
  report_.interrupted_trials = resumed->interrupted_trials;
  if (resumed->interrupted_trials > 0)
    say("resumed: " + std::to_string(resumed->interrupted_trials) + " interrupted trial(s) marked interrupted");
  Status status = [&]() -> Status {
    HERITAGE_TRY(open_windows());
    HERITAGE_TRY(start_threads());
    HERITAGE_TRY(advance());
    constexpr std::int64_t kFrame_ns = 16'666'667;
    std::int64_t next_frame_ns = monotonic_ns();
    while (phase_ != Phase::done) {
      glfwPollEvents();
      if (participant_->should_close() || (console_ && glfwWindowShouldClose(console_.get()))) {
        report_.window_closed = true;
        break;
      }
      watch_device();
      if (pause_requested_ && phase_ == Phase::trial) {
        EngineCommand p;
        p.kind = EngineCommand::Kind::pause;
        p.event.index = static_cast<std::int32_t>(PauseReason::experimenter);
        (void)live_->send(p);
        say("paused");
      }
      if (resume_requested_ && phase_ == Phase::trial) {
        if (device_lost_) {
          console_message_ = "The haptic device is still lost: the trial stays paused. Abort the session or withdraw "
                             "the participant if it does not come back.";
          say("resume refused: the device is still lost");
        } else {
          EngineCommand r;
          r.kind = EngineCommand::Kind::resume;
          (void)live_->send(r);
          say("resumed");
        }
      }
      pause_requested_ = resume_requested_ = false;
      if (withdraw_requested_ || abort_requested_) {
        const std::string reason = reason_[0] ? reason_ : (withdraw_requested_ ? "participant withdrew" : "aborted by the experimenter");
        if (phase_ == Phase::trial) HERITAGE_TRY(release_trial_world());
        if (withdraw_requested_) HERITAGE_TRY(session_->withdraw(reason, now()));
        else HERITAGE_TRY(session_->abort(reason, now()));
        say(std::string(withdraw_requested_ ? "withdrawn: " : "aborted: ") + reason);
        world_.reset();
        trial_.reset();
        phase_ = Phase::done;
        break;
      }
      if (abort_task_requested_) {
        abort_task_requested_ = false;
        if (!reason_[0]) {
          console_message_ = "Abort task needs a reason: type it in the Reason field, then press Abort task again.";
          say("abort task refused: no reason");
        } else if (phase_ == Phase::instructions || phase_ == Phase::trial) {
          HERITAGE_TRY(abort_current_task(reason_));
          if (phase_ == Phase::done) break;
        }
      }
      if (phase_ == Phase::instructions && start_requested_ && device_lost_) {
        start_requested_ = false;
        console_message_ = "The haptic device is lost: no trial starts until it answers again.";
        say("start refused: the device is lost");
      }
      if (phase_ == Phase::instructions && start_requested_) {
        start_requested_ = false;
        HERITAGE_TRY(start_from_instructions());
      }
      start_requested_ = false;
      if (phase_ == Phase::trial) {
        const LiveStatus s = live_->status();
        const bool shot_pending = options_.screenshot_dir && screenshots_taken_[trial_->task_id] == 0;
        if (s.trial_id == trial_->trial_id && s.task_done && !shot_pending) {
          HERITAGE_TRY(finish_trial(false));
        } else if (end_requested_) {
          HERITAGE_TRY(finish_trial(true));
        } else if (options_.measure_seconds > 0 &&
                   static_cast<double>(monotonic_ns() - trial_started_ns_) * 1e-9 >= options_.measure_seconds) {
          report_.window_closed = true;
          break;
        }
      }
      end_requested_ = false;
      if (phase_ == Phase::questionnaire) HERITAGE_TRY(answer_questionnaire());
      if (phase_ == Phase::done) break;
      frame_participant();
      if (frame_ % 3 == 0 || console_screenshot_due_) frame_console();
      ++frame_;
      next_frame_ns += kFrame_ns;
      const std::int64_t t = monotonic_ns();
      if (next_frame_ns > t && !(xr_ && xr_->running())) std::this_thread::sleep_for(std::chrono::nanoseconds(next_frame_ns - t));
      else next_frame_ns = t;
    }
    return {};
  }();
  const bool mid_trial = trial_.has_value();
  if (mid_trial && servo_running_) (void)stop_servo_world();
  const Status stopped = shutdown();
  const Status measured = write_measurements();
  HERITAGE_TRY(status);
  HERITAGE_TRY(stopped);
  HERITAGE_TRY(measured);
  report_.final_state = std::string(to_string(session_->state()));
  if (report_.window_closed && mid_trial)
    return common::failure(options_.db_path.string(), "",
                           "the session window closed during trial " + std::to_string(trial_->trial_id) + " (" +
                               trial_->task_id + "); it stays `running` and is marked interrupted when the session "
                               "resumes: run `heritage session run` for '" + session_->code() + "' again");
  return report_;
}

}  // namespace

Result<SessionAppReport> run_session_app(const SessionAppOptions& options, common::Log& log, std::ostream& progress) {
  if (options.width_px < 160 || options.width_px > 8192 || options.height_px < 120 || options.height_px > 8192)
    return common::bad_input("--size", "", "the participant window must be 160x120 to 8192x8192 pixels");
  if (!(options.measure_seconds >= 0) || options.measure_seconds > 3600)
    return common::bad_input("--measure-seconds", "", "must be in [0, 3600] seconds");
  SessionApp app(options, log, progress);
  return app.run();
}

}  // namespace heritage::study::app
