// The effects a power simulation tests, and how one replicate's analysis
// answers each: the one place that decides both. Without an analysis plan
// the planned effects are the ANOVA effects of every measure the study
// analysis analyses ("tct_s: mode", per scope), taken from a pilot
// replicate's analysis. With the protocol's sealed analysis plan they are
// the plan's hypotheses whose measure the plan analyses by ANOVA (the
// hypothesis's measure and effect, in every scope the pilot analysed); a
// hypothesis on a mixed model or the ART is not simulated and is listed as
// such (power_sim's replicates run the ANOVA of study_analysis).
#pragma once

#include <nlohmann/json.hpp>

#include <vector>

#include "study/dataset/study_analysis.hpp"
#include "study/protocol/analysis_plan.hpp"
#include "study/power/power_sim.hpp"

namespace heritage::study::power {

// The effects to test, in a fixed order (the analysis's measure order, then
// the ANOVA's effect order).
struct EffectSelection {
  std::vector<PlannedEffect> effects;
  std::string source;                        // "analysis_plan" or "every ANOVA effect"
  std::vector<std::string> not_simulated;    // plan hypotheses left out, each "H7 (realism: clmm)"
};
EffectSelection planned_effects(const std::optional<AnalysisPlan>& plan, const StudyAnalysis& pilot);

// The effect's test in one replicate: its p and partial eta squared; p NaN
// when the replicate could not analyse the measure or the test is undefined.
EffectOutcome effect_outcome(const StudyAnalysis& analysis, const PlannedEffect& effect);
// The same for a bare ANOVA table (the validation mode's normal model).
EffectOutcome effect_outcome(const analysis::AnovaTable& table, const std::string& effect);

}  // namespace heritage::study::power
