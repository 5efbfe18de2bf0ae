// A study protocol: the typed, validated form of protocols/*.json (format in
// data_schema/protocol.schema.json). It is everything `study init` needs to
// generate the allocation sequence and everything a session needs to run a
// participant. Physical parameters are SI here even where the JSON states the
// seed's units (the unit is always in the JSON key). This is not the scene:
// scenes (engine/scene) describe geometry and materials; a protocol's
// `physics` section overrides a scene's material parameters.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/haptics/device_limits.hpp"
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
  std::optional<std::string> shader;                 // cook_torrance | kajiya_kay | blinn_phong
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

struct RigidContactParams {
  double stiffness_N_per_m = 0;   // k_c, Eq. (3)
  double damping_Ns_per_m = 0;    // b_c, Eq. (3)
  double friction_coefficient = 0;
};

struct PunctureParams {
  double alpha_N_per_m_pow_beta = 0;  // Eq. (4), F1 = alpha x^beta with x in metres
  double beta = 1.5;                  // Eq. (4)
  double yield_force_N = 0;           // Eq. (5)
  double pop_drop_N = 0;              // Eq. (5) delta F
  double pop_duration_s = 0;          // the drop is shaped over this time (impulse limit)
  double friction_coefficient = 0;    // Eq. (6) mu
  double shaft_normal_force_N = 0;    // Eq. (6) F_normal of the weave on the shaft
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
  RigidContactParams rigid_contact;
  PunctureParams puncture;
  HapticsPolicy haptics;
  std::vector<Questionnaire> questionnaires;
  bool nasa_tlx_weighted = true;
  double telemetry_rate_Hz = 100;
  InterruptedTrialPolicy interrupted_trial_policy = InterruptedTrialPolicy::rerun;
  nlohmann::json simulation;  // population model for simulated participants (study/participants)

  std::filesystem::path source_path;
  std::string source_text;  // the exact bytes loaded, stored as the protocol snapshot

  const Task* find_task(const std::string& id) const;
  const Modality* find_modality(const std::string& level) const;
};

}  // namespace heritage::study
