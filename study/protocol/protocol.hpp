// A study protocol: the typed, validated form of protocols/*.json (format in
// data_schema/protocol.schema.json). It is everything `study init` needs to
// generate the allocation sequence and everything a session needs to run a
// participant. Physical parameters are SI here even where the JSON states the
// seed's units (the unit is always in the JSON key). This is not the scene:
// scenes (engine/scene) describe geometry and materials. A protocol's
// `physics` section holds the engine's own contact and puncture structs
// (engine/scene/physics_params.hpp, read by the same functions as a scene
// file's), and a study's scenes get them by assignment (scene_overrides.hpp).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/haptics/device_limits.hpp"
#include "engine/scene/physics_params.hpp"
#include "engine/scene/shading_model.hpp"
#include "study/protocol/analysis_plan.hpp"
#include "study/questionnaire/instrument.hpp"  // Questionnaire

namespace heritage::study {

struct BetweenFactor {
  std::string name;                 // e.g. "mode"
  std::vector<std::string> levels;  // e.g. visual_only, multimodal
  std::vector<int> ratio;           // allocation ratio per level (1:1 by default)
};

enum class OrderScheme { fixed, counterbalanced, latin_square };

struct WithinFactor {
  std::string name;                 // e.g. "material"
  std::vector<std::string> levels;  // e.g. ceramic, embroidery
  OrderScheme order = OrderScheme::counterbalanced;
};

struct AgeBand {
  std::string name;
  int min_years = 0;  // inclusive
  int max_years = 0;  // inclusive
};

struct Stratification {
  bool by_gender = true;
  std::vector<AgeBand> age_bands;  // empty: age is not a stratification variable
  std::vector<int> block_sizes;    // permuted-block sizes drawn at random; multiples of the ratio sum
  double table_factor = 1.25;      // allocation table rows per stratum = ceil(factor * target_n)
};

// A per-condition override, e.g. a random subset of n = 20 of the multimodal
// arm that sees the Blinn-Phong shader in the embroidery task.
struct ConditionOverride {
  std::string name;                                  // sub-arm name stored in the allocation
  std::vector<std::pair<std::string, std::string>> where;  // between factor -> level
  int n = 0;                                         // how many of that arm
  std::vector<std::string> tasks;                    // task ids it applies to
  std::optional<engine::ShadingModel> shader;        // the shading model the task's material gets
};

// How each level of the modality factor is presented.
struct Modality {
  std::string level;     // a level of the modality factor
  std::string input;     // mouse | haptic_stylus
  std::string display;   // desktop_mono | vr_stereo
  bool haptics = false;  // force feedback on
};

struct Task {
  std::string id;            // e.g. glazing
  std::string within_level;  // the within factor's level this task realises
  std::filesystem::path scene_path;  // resolved against the protocol's folder
  std::string scene_ref;             // as written in the protocol
  int trials = 1;
  bool practice_trial = false;
  double time_limit_s = 0;  // [s]
  std::string instructions;
  // Glazing
  std::optional<double> target_distance_m;         // [m] brush to surface
  std::optional<double> brush_radius_m;            // [m] the brush's footprint radius
  std::optional<double> completion_coverage_fraction;  // the task ends by itself at this covered fraction
  std::optional<double> uniformity_tolerance_fraction;  // |thickness - mean| / mean beyond which a texel is uneven
  // Embroidery
  std::optional<int> stitch_count;
  std::optional<double> stitch_spacing_m;    // [m] along each line
  std::optional<double> line_separation_m;   // [m] between the two satin-stitch lines
  std::optional<double> error_tolerance_m;   // [m] a puncture farther than this is an error
};

struct HapticsPolicy {
  std::string device = "touch";
  bool passivity_control = true;
  bool stiffness_override = false;       // render K beyond the device's stable range anyway
  bool allow_simulated_device = false;   // pilots and tests only
  engine::haptics::WallCheck wall_check; // the protocol's contact K, B against the device
};

enum class InterruptedTrialPolicy { rerun, skip };

struct Protocol {
  int format_version = 1;
  std::string id;
  std::string title;
  std::string description;
  std::uint64_t seed = 0;
  int target_n = 0;
  std::vector<BetweenFactor> between;
  std::vector<WithinFactor> within;
  Stratification stratification;
  std::vector<ConditionOverride> overrides;
  std::string modality_factor;  // the between factor whose levels are modalities
  std::vector<Modality> modalities;
  std::vector<Task> tasks;
  // Every study scene's contact and puncture parameters; keys the protocol
  // omits take the engine's defaults, not the scene file's values.
  engine::ContactParams rigid_contact;
  engine::PunctureParams puncture;
  HapticsPolicy haptics;
  std::vector<Questionnaire> questionnaires;
  bool nasa_tlx_weighted = true;
  double telemetry_rate_Hz = 100;
  InterruptedTrialPolicy interrupted_trial_policy = InterruptedTrialPolicy::rerun;
  nlohmann::json simulation;  // population model for simulated participants (study/participants)
  std::optional<AnalysisPlan> analysis_plan;  // the sealed analysis plan (analysis_plan.hpp); empty when none is declared

  std::filesystem::path source_path;
  std::string source_text;  // the exact bytes loaded, stored as the protocol snapshot

  const Task* find_task(const std::string& id) const;
  const Modality* find_modality(const std::string& level) const;
  // The factors (between, then within) with their levels, as a plan names them.
  PlanDesign plan_design() const;
};

}  // namespace heritage::study
