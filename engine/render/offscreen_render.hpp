// One picture of a scene without a window: what `heritage render` does. It
// builds the RenderScene, frames it with an orbit camera, lights it with one
// directional light, draws it (once, or per eye side by side for the stereo
// preview) into a multisampled offscreen target and reads back 8-bit sRGB.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "common/result.hpp"
#include "engine/render/gl_context.hpp"
#include "engine/render/material_shading.hpp"
#include "engine/render/orbit_camera.hpp"
#include "engine/render/render_scene.hpp"
#include "engine/render/shader_variant.hpp"
#include "engine/render/stereo.hpp"
#include "engine/scene/scene.hpp"
#include "engine/snapshot.hpp"

namespace heritage::render {

struct RenderRequest {
  std::optional<ShadingModel> shader;           // override every material (the ablation)
  std::optional<float> camera_azimuth_rad;      // default: per scene kind
  std::optional<float> camera_elevation_rad;
  std::optional<float> light_azimuth_rad;
  float light_elevation_rad = 0.75f;
  int width_px = 960;
  int height_px = 720;
  bool stereo = false;   // side by side, each eye width/2 x height
  int samples = 4;       // MSAA
  float ipd_m = 0.063f;
  RenderSceneOptions scene;
};

struct RenderedImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> rgba;         // top row first
  std::vector<ShaderVariant> variants;    // what was compiled for it
  std::optional<double> gpu_surface_ms;   // GL_TIME_ELAPSED of the (last) surface pass
};

// The engine snapshot's fields the picture uses. The fabric and glaze spans
// point into the snapshot, which must outlive the returned value. (A window
// that draws every frame builds its Renderer once and calls
// Renderer::update(snapshot) instead.)
SceneDynamics dynamics_from_snapshot(const engine::Snapshot& snapshot);

// The camera and light a request resolves to for a scene (defaults per kind).
struct OrbitCameraAndLight {
  OrbitCamera camera;
  LightSetup light;
};
OrbitCameraAndLight resolve_view(const RenderScene& scene, const RenderRequest& request);

common::Result<RenderedImage> render_image(const GlContext& context, const engine::Scene& scene,
                                           const SceneDynamics& dynamics, const RenderRequest& request);

}  // namespace heritage::render
