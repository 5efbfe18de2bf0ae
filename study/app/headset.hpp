// The vr_stereo condition's display in the participant window: an OpenXR
// headset session (XrDisplay) when a runtime is present, else (or once the
// session ends) the desktop side-by-side preview, which is logged
// (SessionFlag::stereo_preview). One headset frame goes with every
// participant frame: the task's two eyes during a trial, mirrored side by
// side into the window, an empty frame otherwise.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "common/log.hpp"
#include "engine/render/gl_context.hpp"
#include "engine/render/offscreen_render.hpp"
#include "engine/render/renderer.hpp"
#include "study/app/progress.hpp"
#include "study/app/xr_display.hpp"

namespace heritage::study::app {

class Headset {
 public:
  Headset(render::GlContext& window, common::Log& log, const Progress& progress)
      : window_(window), log_(log), progress_(progress) {}
  ~Headset() { close(); }
  Headset(const Headset&) = delete;
  Headset& operator=(const Headset&) = delete;

  // Tries an OpenXR session; the side-by-side preview if there is none.
  void open();
  // Ends the session (the window's context is made current first).
  void close();

  bool active() const { return xr_ != nullptr; }           // a headset session is in use now
  bool running() const { return xr_ && xr_->running(); }   // ... and paces the frames itself
  bool used() const { return used_; }                     // one was opened in this run
  bool fell_back() const { return fell_back_; }           // ... and ended before the session did
  const std::string& display_line() const { return display_line_; }  // for the console
  std::string runtime_name() const { return xr_ ? xr_->runtime_name() : ""; }  // the OpenXR runtime in use, '' without one

  // At the start of a participant frame: the runtime's events.
  void begin_frame();
  // The task's eyes for this frame; true when they were drawn into the window.
  bool draw(render::Renderer& renderer, const render::LightSetup& light, const render::OrbitCamera& camera,
            int width_px, int height_px);
  // At the end of a participant frame: an empty headset frame if draw() was not called.
  void end_frame(int width_px, int height_px);
  // True once after the session fell back to the preview (the app logs it in a running trial).
  bool take_fallback() { return std::exchange(fallback_pending_, false); }

 private:
  bool frame(render::Renderer* renderer, const render::LightSetup* light, const render::OrbitCamera* camera,
             int width_px, int height_px);
  void fall_back(std::string reason);  // by value: it may be the display's own text

  render::GlContext& window_;
  common::Log& log_;
  Progress progress_;
  std::unique_ptr<XrDisplay> xr_;
  bool used_ = false, fell_back_ = false, submitted_ = false, fallback_pending_ = false;
  std::string display_line_ = "Display: stereo side-by-side preview (no OpenXR session; logged)";
};

}  // namespace heritage::study::app
