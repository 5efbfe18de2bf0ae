// The scene description: the objects (vase on a turntable, embroidery hoop and
// fabric, the tool), their materials and shading, the tasks, and the effects
// the scene calls for. A Scene is a plain struct: the JSON loader fills it
// (common::JsonObject, as every input file of the project), a protocol may
// then assign its physics (physics_params.hpp) and task fields, and validate_scene()
// checks it again before engine::Model::build() turns it into the immutable
// model. All quantities are SI (metres, newtons, seconds); the file format
// accepts the seed's mm and N/mm only where the key names the unit.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json_fwd.hpp>

#include "common/result.hpp"
#include "engine/scene/effects.hpp"
#include "engine/scene/physics_params.hpp"
#include "engine/scene/shading_model.hpp"

namespace heritage::engine {

// ---- Materials and shading (Eqs. 1-2; the renderer reads these) ----------

// Eq. (1): GGX D, Smith G, Schlick F. The glazed porcelain look.
struct CookTorranceShading {
  glm::dvec3 base_color_linear{0.9, 0.9, 0.9};  // linear RGB albedo in [0,1]
  double roughness = 0.2;                        // perceptual roughness in (0,1]; GGX a = roughness^2
  double f0 = 0.04;                              // Fresnel reflectance at normal incidence, [0,1]
  double metallic = 0.0;                         // [0,1]
};

// Eq. (2): I = k_a + k_d sqrt(1-(T.L)^2) + k_s sqrt(1-(T.H)^2)^p, T = thread tangent.
struct KajiyaKayShading {
  glm::dvec3 thread_color_linear{0.8, 0.2, 0.25};  // linear RGB
  double ambient = 0.05;    // k_a
  double diffuse = 0.6;     // k_d
  double specular = 0.4;    // k_s
  double exponent = 40.0;   // p
};

// The ablation baseline: Lambert + Blinn-Phong highlight.
struct BlinnPhongShading {
  glm::dvec3 diffuse_color_linear{0.8, 0.2, 0.25};  // linear RGB
  double specular = 0.3;    // k_s
  double shininess = 32.0;  // exponent
};

using Shading = std::variant<CookTorranceShading, KajiyaKayShading, BlinnPhongShading>;

// The model of a Shading alternative, and the shading effect it needs.
ShadingModel shading_model(const Shading& shading);
Effect shading_effect(const Shading& shading);
// A shading of `model` that keeps the colour of `current` (a protocol's
// shader override; the other parameters take the model's defaults).
Shading reshade(const Shading& current, ShadingModel model);

enum class MaterialKind { rigid, soft };

struct Material {
  std::string name;
  MaterialKind kind = MaterialKind::rigid;
  Shading shading = CookTorranceShading{};
};

// ---- Objects ---------------------------------------------------------------

// One control point of the vase's meridian profile: radius at a height above the base.
struct ProfilePoint {
  double radius_m = 0;  // [m] distance from the turntable axis
  double height_m = 0;  // [m] above the base; strictly increasing along the profile
};

enum class ProfileInterpolation { linear, smooth };  // smooth: monotone cubic (PCHIP) in r(h)

// A surface of revolution, closed by a flat base and a flat lid at the rim.
struct VaseSpec {
  std::string material;                // names a rigid Material
  glm::dvec3 base_center_m{0.0, -0.06, 0.0};  // [m] where the turntable axis meets the base; axis is +y
  std::vector<ProfilePoint> profile;   // base to rim; >= 2 points
  ProfileInterpolation interpolation = ProfileInterpolation::smooth;
  int profile_samples = 64;            // segments of the sampled contact profile (accuracy knob)
  double angular_velocity_rad_per_s = 1.5;  // [rad/s] turntable speed about the axis; > 0 turns +x toward +z
  ContactParams contact;
};

// The fabric's local displacement field: a membrane on a square grid over the hoop.
struct FabricParams {
  int grid_nodes = 25;                     // nodes per side of the grid (accuracy knob)
  double tension_N_per_m = 40.0;           // membrane pre-tension
  double damping_Ns_per_m3 = 200.0;        // areal viscous damping of the out-of-plane motion
  int solver_sweeps = 2;                   // Gauss-Seidel sweeps of the implicit step per tick
};

// A round embroidery hoop holding a horizontal fabric patch (normal +y).
struct HoopSpec {
  std::string fabric_material;             // names a soft Material
  std::string ring_material;               // optional; names any Material when set
  glm::dvec3 center_m{0.0, 0.0, 0.0};      // [m] fabric plane centre
  double radius_m = 0.05;                  // [m] inner radius of the hoop
  double thread_direction_rad = 0.0;       // [rad] weave direction in the fabric plane, from +x toward +z
  FabricParams fabric;
  PunctureParams puncture;
};

enum class ToolKind { brush, needle };

struct ToolSpec {
  ToolKind kind = ToolKind::brush;
  double tip_radius_m = 0.004;  // [m] brush radius (glaze footprint) or needle radius
  double length_m = 0.04;       // [m] drawn length (renderer); the tip is the device point
  double max_force_N = 5.0;     // [N] the force model's own bound; Safety clamps again to the device
};

// ---- Tasks -------------------------------------------------------------------

// Task 1: glaze the rotating vase uniformly, holding a constant brush distance.
struct GlazingTaskSpec {
  std::string glaze_material;                 // names a Material (the glaze's shading)
  int map_width = 128;                        // texels around the vase (u = body angle / 2 pi)
  int map_height = 64;                        // texels along the profile arc (v = arc fraction)
  double target_band_begin = 0.1;             // target area: arc fraction [begin, end] of the side
  double target_band_end = 0.9;
  double target_distance_m = 0.0;             // [m] brush-surface distance of full deposition
  double distance_sigma_m = 0.002;            // [m] rate falls as a Gaussian of the distance error
  double deposition_rate_m_per_s = 8e-4;      // [m/s] thickness rate at the footprint centre
  double deposition_period_s = 0.008;         // [s] deposits merged over this period (accuracy knob); 0: every step
  double target_thickness_m = 1e-4;           // [m] the layer the participant aims for
  double coverage_threshold_fraction = 0.5;   // a texel is covered at this fraction of the target
  double completion_coverage_fraction = 0.95; // done when this fraction of the target area is covered
  double uniformity_tolerance_fraction = 0.25;  // uneven: |t - mean| > this fraction of the mean
  double time_limit_s = 120.0;
};

// Task 2: satin stitch through a stencil of targets on two parallel lines.
struct EmbroideryTaskSpec {
  int stitch_count = 10;                     // stitches; each has two targets, one per line
  double spacing_m = 0.003;                  // [m] between neighbouring stitches along the lines
  double line_separation_m = 0.008;          // [m] between the two lines (the stitch length)
  glm::dvec2 center_offset_m{0.0, 0.0};      // [m] stencil centre in the fabric plane (x, z) from the hoop centre
  double direction_rad = 0.0;                // [rad] direction of the lines, from +x toward +z
  double tolerance_m = 0.001;                // [m] a puncture farther than this is an error
  double time_limit_s = 180.0;
};

// Which task a scene holds: the task a protocol's task runs.
enum class TaskKind { glazing, embroidery };

// ---- The scene -----------------------------------------------------------------

struct Scene {
  std::string name;
  std::string source_file;     // for error messages; empty when built in code
  EffectSet effects;           // the effects the scene names
  std::vector<Material> materials;
  std::optional<VaseSpec> vase;
  std::optional<HoopSpec> hoop;
  ToolSpec tool;
  std::optional<GlazingTaskSpec> glazing;
  std::optional<EmbroideryTaskSpec> embroidery;
  int event_capacity = 256;    // fixed capacity of the per-tick event buffer

  const Material* find_material(std::string_view material_name) const;
  // The scene's one task; nullopt when it holds none or both (combined test scenes).
  std::optional<TaskKind> task_kind() const;
  // The material a task shows: the vase's for glazing, the fabric's for embroidery.
  const Material* task_material(TaskKind kind) const;
};

// Checks every field and the cross-references (an effect without its object or
// material, a material without its effect, negative or non-finite numbers).
// The error's file is scene.source_file and its field a JSON pointer such as
// "/objects/vase/contact/stiffness_N_per_m".
common::Status validate_scene(const Scene& scene);

// Sets the scene's shading effects to exactly those its materials use (call it
// after changing a material's shading in code, e.g. the Blinn-Phong ablation).
void sync_shading_effects(Scene& scene);

// Parses and validates a scene document. `file` names it in errors.
common::Result<Scene> parse_scene(const nlohmann::json& document, const std::string& file);
common::Result<Scene> parse_scene_text(std::string_view text, const std::string& file);
// Reads, parses and validates a scene file (bad input: exit code 2).
common::Result<Scene> load_scene(const std::filesystem::path& path);

// The scene as JSON in the file format (round-trips through parse_scene).
nlohmann::json scene_to_json(const Scene& scene);

}  // namespace heritage::engine
