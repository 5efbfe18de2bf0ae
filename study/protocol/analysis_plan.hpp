// A protocol's sealed analysis plan (issue 17 item 4): the hypotheses, the
// primary and secondary measures with the model each is analysed with, the
// significance level, the multiple-comparison correction over the family of
// hypothesis tests, the exclusion rules, and the effect size the sample size
// was planned for. Declared in a protocol's "analysis_plan" (format in
// data_schema/protocol.schema.json and docs/ANALYSIS_PLAN.md), sealed by
// `study init` with the protocol (its SHA-256 over plan_canonical_json), run
// by `heritage analyze`, written out by `heritage study preregistration`.
//
// This is the one owner of the plan's typed form and of its reader; the
// loader calls it with the protocol's design, and so does the analysis side
// with the design a study's protocol snapshot holds.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/result.hpp"

namespace heritage::study {

// The model a measure is analysed with, named as a plan names it (the
// ANOVA of participant means, its aligned rank transform, and the mixed
// models of study/dataset/study_models.hpp, fitted on the trials).
enum class MeasureModel { anova, lmm, lmm_log, glmm_binomial, glmm_poisson, clmm, art };
const char* to_string(MeasureModel m);  // "anova", "lmm", "lmm_log", "glmm_binomial", "glmm_poisson", "clmm", "art"
std::optional<MeasureModel> measure_model_named(std::string_view name);
const std::vector<std::string>& measure_model_names();

enum class Correction { none, holm, bonferroni, fdr };  // fdr: Benjamini-Hochberg
std::string_view to_string(Correction c);

struct PlannedMeasure {
  std::string measure;  // as the export names its column: tct_s, glaze_cv, tlx_raw, realism, ...
  MeasureModel model = MeasureModel::anova;
  bool primary = true;
};

// The predicted order of two levels of the hypothesis's factor, or none (two-sided).
struct Direction {
  std::string lower, higher;  // the level predicted lower, the one predicted higher
};

struct Hypothesis {
  std::string id;       // e.g. H1
  std::string text;
  std::string measure;  // one of the planned measures
  std::string effect;   // a model term: a factor ("mode") or an interaction ("mode:material")
  std::optional<Direction> direction;  // empty: two-sided
};

enum class ExclusionKind {
  practice_trials,        // practice trials never enter an analysis
  servo_overruns,         // a trial (or a whole session) with more haptic servo overruns than allowed
  telemetry_dropped,      // a trial whose logger dropped more than a fraction of its telemetry samples
  device_lost,            // a trial during which the haptic device stopped answering
  ended_by_experimenter,  // a trial the experimenter ended by hand
};
std::string_view to_string(ExclusionKind k);

struct ExclusionRule {
  ExclusionKind kind = ExclusionKind::practice_trials;
  std::optional<long long> max_per_trial;    // servo_overruns: more than this in one trial excludes the trial
  std::optional<long long> max_per_session;  // servo_overruns: more than this in one session excludes the participant
  double max_fraction = 0.0;                 // telemetry_dropped: dropped / (recorded + dropped) above this excludes the trial
  std::string describe() const;              // one sentence, for reports and the preregistration
};

struct PowerPlan {
  double effect_size_f = 0.25;  // Cohen's f assumed for the mode effect
  double target_power = 0.8;
  double correlation = 0.5;     // among the repeated measures (within-between design)
};

struct AnalysisPlan {
  std::vector<Hypothesis> hypotheses;
  std::vector<PlannedMeasure> measures;  // primary first, then secondary, in plan order
  double alpha = 0.05;
  Correction correction = Correction::holm;
  std::vector<ExclusionRule> exclusions;
  std::optional<PowerPlan> power;

  const PlannedMeasure* find_measure(const std::string& measure) const;
};

// The design names a plan is checked against: factor -> its levels.
struct PlanDesign {
  std::vector<std::pair<std::string, std::vector<std::string>>> factors;  // between factors, then the within factor
};

// Reads `plan` (the value of the protocol's "analysis_plan"); errors name
// `file` and the field's JSON pointer under "/analysis_plan".
common::Result<AnalysisPlan> parse_analysis_plan(const nlohmann::json& plan, const std::string& file, const PlanDesign& design);

// The plan's canonical text (compact JSON, keys sorted): what its SHA-256 seals.
std::string plan_canonical_json(const nlohmann::json& plan);

// Plain data for reports: the plan as JSON (model and rule names as the plan spells them).
nlohmann::json to_json(const AnalysisPlan& plan);

}  // namespace heritage::study
