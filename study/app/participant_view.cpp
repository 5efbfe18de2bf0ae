#include "study/app/participant_view.hpp"

#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <cmath>

#include "engine/render/eye_draw.hpp"
#include "engine/step.hpp"
#include "study/app/task_view.hpp"

namespace heritage::study::app {

ParticipantView::ParticipantView(const ParticipantViewOptions& options, SessionController& controller,
                                 DeviceLink& link, Screenshots& screenshots, common::Log& log, const Progress& progress)
    : options_(options),
      controller_(controller),
      link_(link),
      screenshots_(screenshots),
      log_(log),
      progress_(progress),
      stereo_(controller.stereo()),
      gpu_(controller.tasks().size()) {}

common::Result<std::unique_ptr<ParticipantView>> ParticipantView::open(const ParticipantViewOptions& options,
                                                                       SessionController& controller, DeviceLink& link,
                                                                       Screenshots& screenshots, common::Log& log,
                                                                       const Progress& progress) {
  std::unique_ptr<ParticipantView> v(new ParticipantView(options, controller, link, screenshots, log, progress));
  render::WindowOptions w;
  w.width_px = options.width_px;
  w.height_px = options.height_px;
  w.title = "Heritage - participant";
  w.vsync = false;  // paced by the loop; llvmpipe/Xvfb has no vblank
  auto ctx = render::GlContext::create_window(w, log);
  HERITAGE_TRY(ctx);
  v->context_.emplace(std::move(ctx).value());
  GLFWwindow* pw = v->context_->window();
  glfwSetWindowPos(pw, 0, 0);
  install_callbacks(pw, &v->input_);
  v->context_->make_current();
  auto ui = ImGuiLayer::create(pw);
  HERITAGE_TRY(ui);
  v->ui_ = std::move(ui).value();
  v->input_.layer = v->ui_.get();
  return v;
}

ParticipantView::~ParticipantView() { release(); }

void ParticipantView::release() {
  if (!context_) return;
  context_->make_current();
  if (headset_) headset_->close();  // its used() and fell_back() stay for the measurements
  for (auto& g : gpu_) g.renderer.reset();
  ui_.reset();
}

void ParticipantView::open_headset() {
  if (!stereo_) return;
  headset_.emplace(*context_, log_, progress_);
  headset_->open();
}

common::Status ParticipantView::task_ahead(std::size_t position) {
  TaskGpu& g = gpu_.at(position);
  if (g.renderer) return {};
  const TaskPlan& task = controller_.tasks().at(position);
  context_->make_current();
  render::RenderSceneOptions ro;
  ro.fabric_resolution = 96;
  ro.thread_map_resolution = 512;
  ro.albedo_width = 512;
  ro.albedo_height = 256;
  engine::Snapshot initial = engine::make_snapshot(*task.model);
  g.render_scene.emplace(render::build_render_scene(task.scene, render::dynamics_from_snapshot(initial), ro));
  auto renderer = render::Renderer::create(*g.render_scene);
  HERITAGE_TRY(renderer);
  g.renderer = std::move(renderer).value();
  g.view = task_view(*g.render_scene, *task.model, options_.width_px, options_.height_px, stereo_);
  return {};
}

void ParticipantView::trial_starting(std::size_t position) {
  const TaskPlan& task = controller_.tasks().at(position);
  control_.emplace(task.scene, gpu_.at(position).view.camera, stereo_ ? options_.width_px / 2 : options_.width_px,
                   options_.height_px);
  if (input_.cursor_x > 0 || input_.cursor_y > 0) {
    const int half = options_.width_px / 2;
    control_->cursor(stereo_ ? std::fmod(input_.cursor_x, half) : input_.cursor_x, input_.cursor_y);
  }
  link_.publish_hand(HandInput{control_->hand_m(), 0});
  input_.route_to_imgui = false;
  clear_frame_input(input_);
}

std::vector<SessionFlag> ParticipantView::display_flags() const {
  const bool headset = headset_ && headset_->active();
  if (stereo_ && !headset) return {SessionFlag::stereo_preview};
  if (headset) return {SessionFlag::openxr_session};
  return {};
}

void ParticipantView::step_changed() {
  const Phase phase = controller_.phase();
  if (phase != Phase::trial) {
    control_.reset();
    input_.route_to_imgui = true;
  }
  const NextStep& next = controller_.next();
  if (phase == Phase::instructions) {
    // Before a task's first trial, a protocol's practice trial is offered
    // (the participant runs it or declines it); after it, the instructions
    // come again for the first counted trial.
    const TaskPlan& task = controller_.task();
    std::string label = task_label(task.condition.task_id);
    if (!next.practice && task.condition.trials > 1)
      label += " - trial " + std::to_string(next.trial_index + 1 - (task.condition.practice_trial ? 1 : 0)) + " of " +
               std::to_string(task.condition.trials);
    instructions_ = std::make_unique<ui::InstructionsScreen>(label, task.spec->instructions, next.practice);
  } else if (phase == Phase::questionnaire) {
    const auto& [task_id, instrument] = next.pending.front();
    std::string material = "material";
    for (const auto& t : controller_.tasks())
      if (t.condition.task_id == task_id)
        if (const auto kind = t.scene.task_kind()) material = ui::realism_material_for(*kind);
    const Protocol& protocol = controller_.protocol();
    if (instrument == Questionnaire::nasa_tlx) {
      tlx_ = std::make_unique<ui::TlxScreen>(task_label(task_id),
                                             ui::tlx_order_seed(protocol.seed, controller_.session().code(), task_id),
                                             protocol.nasa_tlx_weighted);
      realism_.reset();
    } else {
      realism_ = std::make_unique<ui::RealismScreen>(task_label(task_id),
                                                     ui::realism_question(material));
      tlx_.reset();
    }
  }
}

bool ParticipantView::declined_practice() const {
  return instructions_ && instructions_->choice() == ui::InstructionsChoice::start_task;
}

common::Status ParticipantView::answer() {
  if (tlx_ && tlx_->done()) {
    const std::unique_ptr<ui::TlxScreen> done = std::move(tlx_);  // the next step may open another
    return controller_.record_tlx(done->response(), done->presentation_record());
  }
  if (realism_ && realism_->done()) {
    const std::unique_ptr<ui::RealismScreen> done = std::move(realism_);
    return controller_.record_realism(*done->rating());
  }
  return {};
}

void ParticipantView::log_fallback() {
  if (headset_ && headset_->take_fallback() && controller_.phase() == Phase::trial && controller_.trial())
    link_.log_event(engine::EventKind::session_flag, static_cast<std::int32_t>(SessionFlag::stereo_preview));
}

void ParticipantView::draw_scene(const engine::Snapshot& snapshot, int width_px, int height_px) {
  TaskGpu& g = gpu_.at(static_cast<std::size_t>(controller_.task_position()));
  g.renderer->update(snapshot);
  const render::OrbitCamera& cam = control_ ? control_->camera() : g.view.camera;
  render::DrawOptions o;
  o.timed = false;
  if (!stereo_) {
    glViewport(0, 0, width_px, height_px);
    render::CameraView view{cam.view(), cam.projection(static_cast<float>(width_px) / static_cast<float>(height_px)),
                            cam.eye_position_m()};
    if (auto s = g.renderer->draw(view, g.view.light, o); !s.ok()) log_.warning(s.error().message());
    return;
  }
  const bool in_headset = headset_ && headset_->draw(*g.renderer, g.view.light, cam, width_px, height_px);
  log_fallback();
  if (in_headset) return;
  const render::Viewport window{0, 0, width_px, height_px};
  if (auto s = render::draw_stereo_side_by_side(*g.renderer, render::side_by_side_eye_views(cam, window), g.view.light,
                                                window, o);
      !s.ok())
    log_.warning(s.error().message());
}

void ParticipantView::draw_trial_overlay(const LiveStatus& status) {
  const TaskPlan& task = controller_.task();
  const bool headset = headset_ && headset_->active();
  const bool lost = link_.lost();
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  // The stencil's target points, the next one highlighted (the marks on the silk).
  // (Not over the headset's mirror: its eyes are the runtime's, not the preview's.)
  if (control_ && task.model->stencil() && !headset) {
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
  const std::optional<TrialRef>& trial = controller_.trial();
  ImGui::Text("%s%s  %.1f s", task_label(task.condition.task_id).c_str(), trial && trial->practice ? " (practice)" : "",
              status.trial_time_s);
  if (task.scene.embroidery)
    ImGui::TextUnformatted("Mouse: needle on the silk. Wheel / left-drag: depth. Right-drag: look around.");
  else
    ImGui::TextUnformatted("Mouse: brush on the vase. Wheel / left-drag: distance. Right-drag: look around. Enter: done.");
  if (stereo_ && !headset)
    ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f),
                       "Stereo preview (side by side): no OpenXR headset session is used.");
  if (headset) ImGui::TextUnformatted("Headset (OpenXR): this window mirrors the two eyes.");
  if (link_.simulated())
    ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "Simulated Touch driven by the mouse (pilot/test protocol).");
  ImGui::End();
  if (status.paused || lost) {
    const ImVec2 size = ImGui::GetMainViewport()->Size;
    ImGui::SetNextWindowPos(ImVec2(size.x * 0.5f, size.y * 0.5f), 0, ImVec2(0.5f, 0.5f));
    ImGui::Begin("##paused", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs);
    if (lost)
      ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.35f, 1.0f), "Paused: the haptic device stopped answering. Please wait.");
    else
      ImGui::TextUnformatted("Paused. Please wait for the experimenter.");
    ImGui::End();
  }
}

void ParticipantView::trial_frame(int width, int height) {
  WindowInput& in = input_;
  const int half = options_.width_px / 2;
  control_->set_viewport(stereo_ ? half : width, height);
  if (in.orbit_dx != 0 || in.orbit_dy != 0) control_->right_drag(in.orbit_dx, in.orbit_dy);
  for (int k = 0; k < in.camera_checks; ++k) controller_.camera_check();
  // A left-drag sets depth only: the tool's place on the plane stays where the drag began.
  if (!in.left_down && in.drag_dy == 0)
    control_->cursor(stereo_ ? std::fmod(in.cursor_x, static_cast<double>(half)) : in.cursor_x, in.cursor_y);
  if (in.wheel != 0) control_->wheel(in.wheel);
  if (in.drag_dy != 0) control_->left_drag(in.drag_dy);
  if (in.done_key) done_until_ns_ = monotonic_ns() + 60'000'000;
  const std::uint32_t buttons = monotonic_ns() < done_until_ns_ ? engine::button_done : 0u;
  link_.publish_hand(HandInput{control_->hand_m(), buttons});
  TrialWorld& world = *controller_.world();
  world.frames.refresh();
  const LiveFrame& frame = world.frames.front();
  drawn_published_ns_ = frame.published_ns;
  if (options_.render) draw_scene(frame.snapshot, width, height);
  draw_trial_overlay(link_.status());
}

void ParticipantView::frame(std::uint64_t frame_number, FrameTiming& timing) {
  context_->make_current();
  if (headset_) headset_->begin_frame();
  log_fallback();
  int width = 0, height = 0;
  glfwGetFramebufferSize(context_->window(), &width, &height);
  ui_->begin_frame();
  glViewport(0, 0, width, height);
  drawn_published_ns_ = 0;
  const Phase phase = controller_.phase();
  if (phase == Phase::trial && controller_.world()) {
    trial_frame(width, height);
  } else {
    glClearColor(0.06f, 0.065f, 0.08f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (phase == Phase::instructions && instructions_) {
      if (instructions_->draw() == ui::ScreenResult::done) start_requested_ = true;
    } else if (phase == Phase::questionnaire) {
      if (tlx_) tlx_->draw();
      if (realism_) realism_->draw();
    } else if (phase == Phase::done) {
      ImGui::SetNextWindowPos(ImVec2(20, 20));
      ImGui::Begin("##done", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize);
      ImGui::TextUnformatted("Thank you: the session is complete.");
      ImGui::End();
    }
  }
  if (headset_) headset_->end_frame(width, height);
  log_fallback();
  clear_frame_input(input_);
  ui_->end_frame();
  const std::optional<TrialRef>& trial = controller_.trial();
  if (phase == Phase::trial && trial) {
    const LiveStatus s = link_.status();
    screenshots_.participant_frame(trial->task_id, s.task_done && s.trial_id == trial->trial_id, link_.lost(),
                                   frame_number, width, height);
  }
  context_->swap_buffers();
  timing.frame_shown(phase == Phase::trial && trial ? &trial->task_id : nullptr, drawn_published_ns_, monotonic_ns());
}

}  // namespace heritage::study::app
