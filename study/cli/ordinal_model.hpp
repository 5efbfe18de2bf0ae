// `heritage model --family ordinal`: a cumulative link model (clm) or, with
// one random intercept `(1|g)` in the formula, a cumulative link mixed model
// (clmm, Laplace), logit (default) or probit link, as R's ordinal package.
// model_commands.cpp routes the ordinal family here.
#pragma once

#include <string>
#include <vector>

#include "study/cli/commands.hpp"

namespace heritage::cli {

struct OrdinalModelOptions {
  std::string csv, formula, link;
  std::vector<std::string> factors;  // columns to treat as factors (--factor, split by CLI11)
  std::string format;
  bool r_script = false;  // print the equivalent ordinal call instead of fitting
};

int run_ordinal_model(Context& ctx, const OrdinalModelOptions& o);

}  // namespace heritage::cli
