// Draws a RenderScene with the GLSL shaders into whatever framebuffer is
// bound: it owns the scene's GPU meshes and textures and a ShaderCache that
// holds exactly the variants the scene's materials need, compiled up front.
// It times its surface pass with GL_TIME_ELAPSED. Between draws, update()
// moves what the engine moves (tool, turntable, fabric, glaze) from an
// engine::Snapshot. Requires a current context that outlives it.
//
// Interactive use, per frame on the render thread (context current):
//   auto renderer = Renderer::create(build_render_scene(scene, {}));  // once
//   engine::Snapshot snap = engine::make_snapshot(model);             // once
//   ... read the latest snapshot into `snap` (seqlock / triple buffer) ...
//   renderer->update(snap);
//   renderer->draw(camera, light);
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "common/result.hpp"
#include "engine/render/gpu_mesh.hpp"
#include "engine/render/gpu_timer.hpp"
#include "engine/render/material_shading.hpp"
#include "engine/render/render_scene.hpp"
#include "engine/render/shader_program.hpp"
#include "engine/snapshot.hpp"

namespace heritage::render {

struct CameraView {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};
  glm::vec3 eye_position_m{0.0f};
};

struct DrawOptions {
  bool linear_output = false;  // float targets: linear, unclamped radiance
  bool clear = true;
  glm::vec3 background_linear{0.030f, 0.034f, 0.042f};
  bool timed = true;  // wrap the pass in the GPU timer
};

class Renderer {
 public:
  // Uploads the scene and compiles its variants (8-bit and, when
  // with_linear_variants, the float-output twins used by tests and benches).
  static common::Result<std::unique_ptr<Renderer>> create(const RenderScene& scene, bool with_linear_variants = false);

  // Draws every object into the bound framebuffer's current viewport.
  common::Status draw(const CameraView& camera, const LightSetup& light, const DrawOptions& options = {});

  // The per-frame live update from the engine:
  //  - the tool's parts go to snapshot.tool_m (at the scene's fixed tilt);
  //  - the vase and turntable turn to snapshot.vase_angle_rad;
  //  - the fabric is re-displaced from snapshot.fabric_displacement_m: its
  //    vertices (positions, normals, tangents) are recomputed on the CPU and
  //    written into the existing vertex buffer with glNamedBufferSubData
  //    (no reallocation); skipped when the field equals the last one drawn;
  //  - snapshot.glaze_thickness_m is written into the glaze texture (R32F,
  //    glaze_width x glaze_height) with glTextureSubImage2D.
  // Parts the snapshot lacks (fabric_nodes_per_side == 0, glaze_width == 0)
  // or the scene lacks are left alone. The snapshot must come from
  // engine::make_snapshot() for a model of the scene this renderer was built
  // from: a glaze map of another size is a contract violation (CHECK). No
  // heap allocation after the first call. Cost (Release, this VM, CPU side):
  // see bench/render/live_update_bench.cpp.
  void update(const engine::Snapshot& snapshot);

  // Re-uploads the fabric's vertices after the deformation changed (a whole
  // mesh built by fabric_mesh() with the scene's resolution).
  void update_fabric(const Mesh& fabric_mesh);

  const ShaderCache& shaders() const { return shaders_; }
  GpuTimer& surface_timer() { return timer_; }

 private:
  Renderer() : timer_("surface") {}
  struct Material {
    MaterialShading shading;
    MaterialFeatures features;
    GlTexture albedo;
    GlTexture thread;
    GlTexture glaze;  // R32F thickness [m]
    brdf::GlazeLayer glaze_layer;
    int glaze_width = 0, glaze_height = 0;
  };
  struct Object {
    std::unique_ptr<GpuMesh> mesh;
    glm::mat4 model{1.0f};
    std::size_t material = 0;
    ObjectRole role = ObjectRole::vase;
  };
  std::vector<Material> materials_;
  std::vector<Object> objects_;
  // Live update state (see update()).
  double tool_tilt_rad_ = 0.35;
  glm::dvec3 vase_base_center_m_{0.0};
  std::optional<engine::HoopSpec> hoop_;
  int fabric_resolution_ = 0;
  glm::vec2 thread_decode_{1.0f, 0.0f};   // u_thread_code_decode for the thread map's format
  std::vector<Vertex> fabric_vertices_;   // CPU copy of the fabric's vertex buffer
  std::vector<float> fabric_heights_;     // scratch for displace_fabric_vertices
  std::vector<float> drawn_displacement_m_;  // the field the buffer holds (empty: flat)
  ShaderCache shaders_;
  GpuTimer timer_;
};

}  // namespace heritage::render
