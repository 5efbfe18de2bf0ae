// From a formula and a data frame to the matrices of an ordinal model:
// `rating ~ temp + contact` (clm) or `rating ~ temp + contact + (1|judge)`
// (clmm). The response is ordered by its levels: a factor column by R's
// factor() order, a numeric column by value (as R's factor() of numbers);
// categories no used row has are dropped. The fixed-effects design matrix is
// R's (treatment contrasts, lme4's dropping of dependent columns) without
// its intercept, which the thresholds absorb, as ordinal::clm does. Bad
// input: a random term other than one random intercept `(1|g)`.
#pragma once

#include "analysis/models/formula.hpp"
#include "analysis/models/model_frame.hpp"
#include "analysis/models/ordinal.hpp"
#include "common/result.hpp"

namespace heritage::analysis::models {

common::Result<OrdinalData> ordinal_data(const Formula& formula, const DataFrame& data);

// The R (ordinal) call that fits the same model: clm or clmm; `extra`, when
// given, is appended to its arguments (a control list, say).
std::string ordinal_r_call(const Formula& formula, Link link, const std::string& extra = "");

}  // namespace heritage::analysis::models
