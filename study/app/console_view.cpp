#include "study/app/console_view.hpp"

#include <epoxy/gl.h>
#include <imgui.h>

#include <glm/geometric.hpp>

#include "study/app/console_layout.hpp"

namespace heritage::study::app {

namespace hx = engine::haptics;

common::Result<std::unique_ptr<ConsoleView>> ConsoleView::open(int x_px, render::GlContext& participant,
                                                               const SessionController& controller,
                                                               const DeviceLink& link, Screenshots& screenshots) {
  std::unique_ptr<ConsoleView> v(new ConsoleView(participant, controller, link, screenshots));
  auto cw = create_console_window(560, 620);
  HERITAGE_TRY(cw);
  v->window_ = std::move(cw).value();
  glfwSetWindowPos(v->window_.get(), x_px, 0);
  install_callbacks(v->window_.get(), &v->input_);
  glfwMakeContextCurrent(v->window_.get());
  glfwSwapInterval(0);
  auto ui = ImGuiLayer::create(v->window_.get());
  HERITAGE_TRY(ui);
  v->ui_ = std::move(ui).value();
  v->input_.layer = v->ui_.get();
  participant.make_current();
  return v;
}

ConsoleView::~ConsoleView() {
  ui_.reset();
  window_.reset();
}

// The controls, at the fixed places of console_layout.hpp; a control that
// does not apply now is drawn disabled rather than hidden, so none moves.
void ConsoleView::controls(const LiveStatus& status) {
  namespace cl = console_layout;
  auto button = [](const char* label, const cl::Rect& r, bool enabled) {
    ImGui::SetCursorPos(ImVec2(r.x_px, r.y_px));
    ImGui::BeginDisabled(!enabled);
    const bool pressed = ImGui::Button(label, ImVec2(r.width_px, r.height_px));
    ImGui::EndDisabled();
    return pressed && enabled;
  };
  const Phase phase = controller_.phase();
  const bool trial = phase == Phase::trial;
  const bool lost = link_.lost();
  if (button("Start trial", cl::start, phase == Phase::instructions && !lost)) requests_.start = true;
  if (button("Pause", cl::pause, trial && !status.paused)) requests_.pause = true;
  if (button("Resume", cl::resume, trial && status.paused)) requests_.resume = true;
  if (button("Next (end trial now)", cl::next, trial && !lost)) requests_.end_trial = true;
  ImGui::SetCursorPos(ImVec2(cl::reason.x_px, cl::reason.y_px));
  ImGui::SetNextItemWidth(cl::reason.width_px - 56);
  ImGui::InputText("Reason", reason_, sizeof reason_);
  const bool open = phase != Phase::done;
  if (button("Abort session", cl::abort, open)) requests_.abort = true;
  if (button("Withdraw participant", cl::withdraw, open)) requests_.withdraw = true;
  if (button("Abort task", cl::abort_task, phase == Phase::instructions || trial)) requests_.abort_task = true;
  ImGui::SetCursorPos(ImVec2(8, cl::status_y_px));
  if (!message_.empty()) {
    const ImVec4 colour = lost ? ImVec4(1, 0.3f, 0.3f, 1) : ImVec4(0.9f, 0.9f, 0.9f, 1);
    ImGui::PushStyleColor(ImGuiCol_Text, colour);
    ImGui::TextWrapped("%s", message_.c_str());
    ImGui::PopStyleColor();
  }
  ImGui::Separator();
}

void ConsoleView::frame(FrameTiming& timing, const Headset* headset) {
  const LiveStatus status = link_.status();
  const hx::ServoSnapshot servo = link_.servo();
  force_plot_[force_plot_next_] = static_cast<float>(glm::length(servo.sent_force_N));
  force_plot_next_ = (force_plot_next_ + 1) % force_plot_.size();
  ui_->begin_frame();
  int width = 0, height = 0;
  glfwGetFramebufferSize(window_.get(), &width, &height);
  glViewport(0, 0, width, height);
  glClearColor(0.1f, 0.1f, 0.11f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(width), static_cast<float>(height)));
  ImGui::Begin("Experimenter console", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                                    ImGuiWindowFlags_NoCollapse);
  controls(status);
  status_lines(status, headset);
  const hx::SafetyCounters& sc = servo.safety;
  ImGui::Text("Safety: clamp %llu  impulse %llu  watchdog %llu/%llu",
              static_cast<unsigned long long>(sc.force_clamp), static_cast<unsigned long long>(sc.impulse_limit),
              static_cast<unsigned long long>(sc.watchdog_stale_sample), static_cast<unsigned long long>(sc.watchdog_tick_gap));
  ImGui::Text("        velocity %llu  workspace %llu  safe-state entries %llu",
              static_cast<unsigned long long>(sc.velocity_limit), static_cast<unsigned long long>(sc.workspace_limit),
              static_cast<unsigned long long>(sc.safe_state_entries));
  ImGui::Text("Passivity: E %.4f J  alpha %.3f N*s/m", servo.passivity.energy_J, servo.passivity.alpha_Ns_per_m);
  FrameTiming::Medians medians;
  if (const auto& trial = controller_.trial()) medians = timing.recent(trial->task_id);
  ImGui::Text("Display (median of 120 frames): frame %.1f ms  snapshot->display %.1f ms", medians.frame_ms,
              medians.latency_ms);
  ImGui::Text("Logger: events dropped %llu  samples dropped %llu",
              static_cast<unsigned long long>(link_.channels().events_dropped()),
              static_cast<unsigned long long>(link_.channels().samples_dropped()));
  ImGui::End();
  clear_frame_input(input_);
  ui_->end_frame();
  screenshots_.console_frame(width, height);
  glfwSwapBuffers(window_.get());
  participant_.make_current();
}

// The participant, the condition, the progress, the display and device, the servo loop.
void ConsoleView::status_lines(const LiveStatus& status, const Headset* headset) {
  const Condition& c = controller_.condition();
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
  const Phase phase = controller_.phase();
  const char* doing = phase == Phase::instructions    ? "instructions"
                      : phase == Phase::trial         ? "trial running"
                      : phase == Phase::questionnaire ? "questionnaire"
                                                      : "complete";
  const std::string now_doing = phase == Phase::questionnaire ? controller_.questionnaire_task()
                                : phase == Phase::done        ? std::string()
                                                              : controller_.task().condition.task_id;
  const auto& trial = controller_.trial();
  ImGui::Text("Now: %s %s%s", doing, now_doing.c_str(), trial && trial->practice ? " (practice)" : "");
  const int total = controller_.trials_total(), done = controller_.trials_done();
  ImGui::ProgressBar(total ? static_cast<float>(done) / static_cast<float>(total) : 0.0f, ImVec2(-1, 0),
                     (std::to_string(done) + " / " + std::to_string(total) + " trials").c_str());
  if (controller_.stereo() && headset)
    ImGui::TextColored(headset->active() ? ImVec4(0.5f, 0.9f, 0.5f, 1) : ImVec4(1, 0.8f, 0.3f, 1), "%s",
                       headset->display_line().c_str());
  if (link_.simulated()) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "Device: simulated Touch (protocol allows it; logged)");
  if (link_.lost())
    ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "DEVICE LOST (%s): force zeroed, trial paused. Resume when it is back, or abort / withdraw.",
                       link_.loss_detail().c_str());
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
  ImGui::PlotLines("|F| sent [N]", plot.data(), static_cast<int>(plot.size()), 0, nullptr, 0.0f, 3.5f,
                   ImVec2(ImGui::GetContentRegionAvail().x - 110.0f, 60));
}

}  // namespace heritage::study::app
