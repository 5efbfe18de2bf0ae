// The effects a power simulation tests, and how one replicate's analysis
// answers each: the one place that decides both. Today the planned effects
// are the ANOVA effects of every measure the study analysis analyses
// ("tct_s: mode", per scope), taken from a pilot replicate's analysis; a
// protocol's sealed analysis plan, once protocols carry one, is read here
// instead (planned_effects gets the protocol document for that reason).
#pragma once

#include <nlohmann/json.hpp>

#include <vector>

#include "study/dataset/study_analysis.hpp"
#include "study/power/power_sim.hpp"

namespace heritage::study::power {

// The effects to test, in a fixed order (the analysis's measure order, then
// the ANOVA's effect order).
std::vector<PlannedEffect> planned_effects(const nlohmann::json& protocol_document, const StudyAnalysis& pilot);

// The effect's test in one replicate: its p and partial eta squared; p NaN
// when the replicate could not analyse the measure or the test is undefined.
EffectOutcome effect_outcome(const StudyAnalysis& analysis, const PlannedEffect& effect);
// The same for a bare ANOVA table (the validation mode's normal model).
EffectOutcome effect_outcome(const analysis::AnovaTable& table, const std::string& effect);

}  // namespace heritage::study::power
