// What the renderer draws, built from an engine::Scene and the engine's
// dynamic state: CPU meshes with their model matrices, and materials (the
// scene's shading parameters as MaterialShading, plus their albedo or thread
// maps). Building it touches no GL. The shading models it uses are limited
// to the scene's shading effects (or to the --shader override), so only
// those variants are ever compiled.
#pragma once

#include <glm/glm.hpp>

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/render/embroidery_mesh.hpp"
#include "engine/render/material_shading.hpp"
#include "engine/render/mesh.hpp"
#include "engine/render/textures.hpp"
#include "engine/render/vase_mesh.hpp"
#include "engine/scene/scene.hpp"

namespace heritage::render {

// The glaze layer on a glazing scene's vase body: its look (from the task's
// glaze material, a full layer at the task's target thickness) and the
// engine's thickness map (GlazingTaskSpec::map_width x map_height, the
// layout of engine::Snapshot::glaze_thickness_m).
struct RenderGlaze {
  brdf::GlazeLayer layer;
  int width = 0;
  int height = 0;
  std::vector<float> thickness_m;  // [m] row-major (v * width + u): the first frame's thickness
};

struct RenderMaterial {
  std::string name;
  MaterialShading shading;
  std::optional<RgbaImage> albedo_map;  // sRGB, multiplies the material colour
  std::optional<ThreadMap> thread_map;  // thread tangents and shade
  std::optional<RenderGlaze> glaze;     // the glaze layer (Cook-Torrance and Blinn-Phong draw it)
  MaterialFeatures features() const { return {albedo_map.has_value(), thread_map.has_value(), glaze.has_value()}; }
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
  // The glaze thickness map (engine::Snapshot's layout); empty or of another
  // size than the scene's glazing map: no glaze yet.
  int glaze_width = 0;
  int glaze_height = 0;
  std::span<const float> glaze_thickness_m;
};

struct RenderSceneOptions {
  std::optional<ShadingModel> shader_override;  // the ablation: every material in one model
  int fabric_resolution = 160;      // quads per side of the fabric mesh
  int thread_map_resolution = 1024; // texels per side of the satin thread map
  ThreadMapFormat thread_map_format = ThreadMapFormat::rgba16f;  // its GPU storage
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
  // What Renderer::update() needs to redo the dynamic parts from a snapshot.
  double tool_tilt_rad = 0.35;          // the tool's fixed tilt (tool_model_matrix)
  glm::dvec3 vase_base_center_m{0.0};   // vase and turntable pivot (when has_vase)
  std::optional<engine::HoopSpec> hoop;  // the fabric's hoop (when has_hoop)
  int fabric_resolution = 0;            // quads per side the fabric mesh was built with
  ThreadMapFormat thread_map_format = ThreadMapFormat::rgba16f;
};

// The scene's shading parameters for a material as the renderer's
// MaterialShading (colours are linear; KK's highlight is tinted by the thread).
MaterialShading shading_from_scene(const engine::Shading& shading);

RenderScene build_render_scene(const engine::Scene& scene, const SceneDynamics& dynamics,
                               const RenderSceneOptions& options = {});

}  // namespace heritage::render
