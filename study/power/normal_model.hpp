// The validation mode (`--validate-normal f=0.25,design=2x2`): participants
// replaced by a normal model of known effect size, analysed by the same
// factorial ANOVA as a study's measures, so that the simulated power can be
// checked against the noncentral F of `heritage power` (analysis/power.hpp).
//
// The model: a between-subjects design crossing the factors A, B, ... with
// `levels` levels each, N / cells participants per cell, unit error SD, and
// for each effect S (a main effect or an interaction) the contribution
// f * prod_{i in S} c_i(level_i), where c_i is factor i's linear contrast
// scaled to mean square 1. The contrasts are orthogonal in a balanced
// design, so every effect has Cohen's f = f (sigma_effect / sigma_error).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "common/result.hpp"
#include "study/power/power_sim.hpp"

namespace heritage::study::power {

// "f=0.25,design=2x2" (f in (0, 10], 1-4 factors of 2-10 levels). Bad input naming --validate-normal.
common::Result<NormalModel> parse_normal_model(const std::string& text);

// The number of cells (product of the levels).
int cells(const NormalModel& model);

// Every effect of the design, dv "y", in the ANOVA's order.
std::vector<PlannedEffect> normal_model_effects(const NormalModel& model);

// The noncentral-F power of an effect at total N (G*Power's "ANOVA: fixed
// effects, special, main effects and interactions").
common::Result<double> analytic_power(const NormalModel& model, const PlannedEffect& effect, double alpha, int n);

// One replicate: N participants drawn from the model with `stream_seed`.
common::Result<ReplicateOutcome> run_normal_replicate(const NormalModel& model, int n, std::uint64_t stream_seed,
                                                      const std::vector<PlannedEffect>& effects);

nlohmann::json to_json(const NormalModel& model);

}  // namespace heritage::study::power
