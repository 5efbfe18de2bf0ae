// What the renderer draws, built from an engine::Scene and the engine's
// dynamic state: CPU meshes with their model matrices, and materials (the
// scene's shading parameters as MaterialShading, plus their albedo or thread
// maps). Building it touches no GL. The shading models it uses are limited
// to the scene's shading effects (or to the --shader override), so only
// those variants are ever compiled.
#pragma once

#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <vector>

#include "engine/render/embroidery_mesh.hpp"
#include "engine/render/material_shading.hpp"
#include "engine/render/mesh.hpp"
#include "engine/render/textures.hpp"
#include "engine/render/vase_mesh.hpp"
#include "engine/scene/scene.hpp"

namespace heritage::render {

struct RenderMaterial {
  std::string name;
  MaterialShading shading;
  std::optional<RgbaImage> albedo_map;  // sRGB, multiplies the material colour
  std::optional<ThreadMap> thread_map;  // thread tangents and shade
  MaterialFeatures features() const { return {albedo_map.has_value(), thread_map.has_value()}; }
};

enum class ObjectRole { vase, turntable, fabric, hoop_rings, tool };

struct RenderObject {
  std::string name;
  ObjectRole role = ObjectRole::vase;
  Mesh mesh;
  glm::mat4 model{1.0f};  // object to scene frame
  std::size_t material = 0;
};

// The engine state the picture depends on (a Snapshot's fields; see
// dynamics_from_snapshot in offscreen_render.hpp).
struct SceneDynamics {
  double vase_angle_rad = 0.0;      // turntable angle
  std::optional<glm::dvec3> tool_m;  // device point; absent: a resting pose near the task
  FabricDisplacement fabric;         // empty: flat
};

struct RenderSceneOptions {
  std::optional<ShadingModel> shader_override;  // the ablation: every material in one model
  int fabric_resolution = 160;      // quads per side of the fabric mesh
  int thread_map_resolution = 1024; // texels per side of the satin thread map
  int albedo_width = 1024;          // blue-and-white pattern
  int albedo_height = 512;
  VaseMeshOptions vase;
};

struct RenderScene {
  std::vector<RenderMaterial> materials;
  std::vector<RenderObject> objects;
  std::vector<ShadingModel> allowed_models;  // what materials were limited to
  glm::vec3 focus_m{0.0f};      // where a camera should look
  float focus_radius_m = 0.1f;  // what it should frame
  bool has_vase = false;
  bool has_hoop = false;
};

// The scene's shading parameters for a material as the renderer's
// MaterialShading (colours are linear; KK's highlight is tinted by the thread).
MaterialShading shading_from_scene(const engine::Shading& shading);

RenderScene build_render_scene(const engine::Scene& scene, const SceneDynamics& dynamics,
                               const RenderSceneOptions& options = {});

}  // namespace heritage::render
