// Draws a RenderScene with the GLSL shaders into whatever framebuffer is
// bound: it owns the scene's GPU meshes and textures and a ShaderCache that
// holds exactly the variants the scene's materials need, compiled up front.
// It times its surface pass with GL_TIME_ELAPSED. Requires a current context
// that outlives it.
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

  // Re-uploads the fabric's vertices after the deformation changed.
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
  };
  struct Object {
    std::unique_ptr<GpuMesh> mesh;
    glm::mat4 model{1.0f};
    std::size_t material = 0;
    ObjectRole role = ObjectRole::vase;
  };
  std::vector<Material> materials_;
  std::vector<Object> objects_;
  ShaderCache shaders_;
  GpuTimer timer_;
};

}  // namespace heritage::render
