// The participant window of `heritage session run` (GLFW, OpenGL 4.5 core,
// Dear ImGui): the task's instructions, the live scene during a trial (the
// mouse moves the tool through MouseControl; the hand goes to the servo
// thread through the DeviceLink), the questionnaires, and the headset
// (vr_stereo). It draws what the SessionController's phase says, and its
// screens' answers go back to the controller.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "common/log.hpp"
#include "common/result.hpp"
#include "engine/render/gl_context.hpp"
#include "engine/render/offscreen_render.hpp"
#include "engine/render/render_scene.hpp"
#include "engine/render/renderer.hpp"
#include "study/app/device_link.hpp"
#include "study/app/frame_timing.hpp"
#include "study/app/headset.hpp"
#include "study/app/imgui_layer.hpp"
#include "study/app/mouse_control.hpp"
#include "study/app/screenshots.hpp"
#include "study/app/session_controller.hpp"
#include "study/app/ui/instructions_screen.hpp"
#include "study/app/ui/realism_screen.hpp"
#include "study/app/ui/tlx_screen.hpp"
#include "study/app/window_input.hpp"

namespace heritage::study::app {

struct ParticipantViewOptions {
  int width_px = 1280;
  int height_px = 720;
  bool render = true;  // false: the scene is not drawn (timing baseline)
};

class ParticipantView final : public SessionHooks {
 public:
  // Opens the window (at the screen's top left) and its ImGui layer.
  static common::Result<std::unique_ptr<ParticipantView>> open(const ParticipantViewOptions& options,
                                                               SessionController& controller, DeviceLink& link,
                                                               Screenshots& screenshots, common::Log& log,
                                                               const Progress& progress);
  ~ParticipantView() override;

  // The vr_stereo condition's headset session, or its preview.
  void open_headset();
  const Headset* headset() const { return headset_ ? &*headset_ : nullptr; }
  render::GlContext& context() { return *context_; }
  bool should_close() const { return context_->should_close(); }

  // SessionHooks: the task's GPU assets, the mouse's control of a trial, the
  // display's flags, the screens of a step.
  common::Status task_ahead(std::size_t position) override;
  void trial_starting(std::size_t position) override;
  std::vector<SessionFlag> display_flags() const override;
  void step_changed() override;

  // The participant pressed the instructions' start (once per press).
  bool take_start() { return std::exchange(start_requested_, false); }
  bool declined_practice() const;
  // A finished questionnaire's answer, recorded through the controller.
  common::Status answer();

  // One frame (frame: the app's frame counter, for the screenshots); the
  // frame's timing goes to `timing`.
  void frame(std::uint64_t frame, FrameTiming& timing);

  // Before the context goes: the headset session, the renderers, the ImGui layer.
  void release();

 private:
  struct TaskGpu {
    std::optional<render::RenderScene> render_scene;
    std::unique_ptr<render::Renderer> renderer;
    render::OrbitCameraAndLight view;
  };

  ParticipantView(const ParticipantViewOptions& options, SessionController& controller, DeviceLink& link,
                  Screenshots& screenshots, common::Log& log, const Progress& progress);
  void trial_frame(int width_px, int height_px);
  void draw_scene(const engine::Snapshot& snapshot, int width_px, int height_px);
  void draw_trial_overlay(const LiveStatus& status);
  void log_fallback();

  ParticipantViewOptions options_;
  SessionController& controller_;
  DeviceLink& link_;
  Screenshots& screenshots_;
  common::Log& log_;
  Progress progress_;
  bool stereo_ = false;

  std::optional<render::GlContext> context_;
  WindowInput input_;
  std::unique_ptr<ImGuiLayer> ui_;
  std::optional<Headset> headset_;  // vr_stereo only
  std::vector<TaskGpu> gpu_;        // by task position
  std::optional<MouseControl> control_;
  std::unique_ptr<ui::InstructionsScreen> instructions_;
  std::unique_ptr<ui::TlxScreen> tlx_;
  std::unique_ptr<ui::RealismScreen> realism_;
  bool start_requested_ = false;
  std::int64_t done_until_ns_ = 0;      // the done button is held until then
  std::int64_t drawn_published_ns_ = 0;  // the snapshot this frame shows
};

}  // namespace heritage::study::app
