// The model frame of a GLMM formula: the binomial response may be written as
// glmer reads it, `cbind(successes, failures)` or `cbind(successes, n -
// successes)`, which becomes the proportion successes / trials with the
// number of trials as prior weight (a row with no trials has proportion 0,
// as binomial()$initialize sets it); otherwise the response is a column
// (0/1 for the binomial family, counts for Poisson).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "analysis/csv.hpp"
#include "analysis/models/formula.hpp"
#include "analysis/models/model_frame.hpp"
#include "common/result.hpp"

namespace heritage::analysis::models {

struct GlmmFrame {
  Formula formula;                   // with the successes column as response
  std::string lme4_formula;          // as glmer reads it, cbind() included
  DataFrame data;
  ModelFrame frame;                  // y: proportion (binomial cbind) or the response column
  std::vector<double> weights;       // trials per row (cbind), else empty
};

// Bad input: a malformed cbind() (file "--formula"), cbind() outside the
// binomial family, a missing or negative count in the failures or trials
// column (naming its line), and whatever parse_formula and
// build_model_frame refuse.
common::Result<GlmmFrame> glmm_frame(std::string_view formula, const CsvTable& table,
                                     const std::vector<std::string>& as_factor, bool binomial);

}  // namespace heritage::analysis::models
