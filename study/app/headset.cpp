#include "study/app/headset.hpp"

#include <epoxy/gl.h>

#include "engine/render/eye_draw.hpp"

namespace heritage::study::app {

void Headset::open() {
  window_.make_current();
  auto xr = XrDisplay::open(window_.window(), XrDisplayOptions{}, log_);
  if (!xr.ok()) {
    progress_.say("display: stereo side-by-side preview, no OpenXR headset session (" + xr.error().reason + ")");
    return;
  }
  xr_ = std::move(xr).value();
  used_ = true;
  display_line_ = "Display: OpenXR headset session (" + xr_->system_name() + ")";
  progress_.say("display: OpenXR headset session on " + xr_->runtime_name() + " (" + xr_->system_name() + ", " +
                std::to_string(xr_->eye_size_px().x) + "x" + std::to_string(xr_->eye_size_px().y) + " per eye)");
}

void Headset::close() {
  if (!xr_) return;
  window_.make_current();
  xr_.reset();
}

void Headset::begin_frame() {
  submitted_ = false;
  if (xr_ && (!xr_->poll_events().ok() || xr_->lost())) fall_back(xr_->lost_reason());
}

bool Headset::draw(render::Renderer& renderer, const render::LightSetup& light, const render::OrbitCamera& camera,
                   int width_px, int height_px) {
  return xr_ && frame(&renderer, &light, &camera, width_px, height_px);
}

void Headset::end_frame(int width_px, int height_px) {
  if (xr_ && !submitted_) (void)frame(nullptr, nullptr, nullptr, width_px, height_px);
}

void Headset::fall_back(std::string reason) {
  window_.make_current();
  xr_.reset();
  fell_back_ = true;
  fallback_pending_ = true;
  display_line_ = "Display: stereo side-by-side preview (the headset session ended; logged)";
  progress_.say("display: the OpenXR headset session ended (" + reason + "); stereo side-by-side preview from now on");
}

bool Headset::frame(render::Renderer* renderer, const render::LightSetup* light, const render::OrbitCamera* cam,
                    int width_px, int height_px) {
  submitted_ = true;
  // The LOCAL space's origin (where the head starts) is the task camera's eye.
  auto f = xr_->begin_frame(cam ? cam->view() : glm::mat4(1.0f), cam ? cam->near_m : 0.01f, cam ? cam->far_m : 10.0f);
  if (!f.ok()) {
    fall_back(f.error().reason);
    return false;
  }
  const bool draw = renderer && cam && f->began && f->should_render;
  common::Status s;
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
      if (auto d = render::draw_eye(*renderer, f->eyes[static_cast<std::size_t>(k)], *light,
                                    render::Viewport{0, 0, size.x, size.y}, o);
          !d.ok())
        log_.warning(d.error().message());
      s = xr_->end_eye(k, glm::ivec4(k * half, 0, half, height_px));
    }
    glViewport(0, 0, width_px, height_px);
  }
  if (f->began) {
    const common::Status ended = xr_->end_frame();
    if (s.ok()) s = ended;
  }
  if (!s.ok() || xr_->lost()) {
    fall_back(s.ok() ? xr_->lost_reason() : s.error().reason);
    return false;
  }
  return draw;
}

}  // namespace heritage::study::app
