// The participant's initial view of a task in the session window: the
// renderer's default framing (render::resolve_view) for the window's size,
// except that an embroidery task is framed on its stencil rather than on
// the whole hoop, so the targets are large enough to aim at with a mouse
// (about 0.1 mm per pixel at 640x400 instead of 0.3). The app and the tests
// that drive it both call this, so they agree on where things are on screen.
#pragma once

#include "engine/model.hpp"
#include "engine/render/offscreen_render.hpp"
#include "engine/render/render_scene.hpp"

namespace heritage::study::app {

render::OrbitCameraAndLight task_view(const render::RenderScene& scene, const engine::Model& model, int width_px,
                                      int height_px, bool stereo);

}  // namespace heritage::study::app
