// Output of an LMM fit and its tests: JSON (the field names R users compare
// line by line: fixed, anova, random, corr, residual_variance, loglik, aic,
// reml, warnings), text, Markdown and LaTeX tables, and the equivalent
// lme4/lmerTest R script.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "analysis/models/lmm.hpp"
#include "analysis/models/lmm_tests.hpp"
#include "analysis/report.hpp"

namespace heritage::analysis::models {

nlohmann::json lmm_json(const LmmFit& fit, const LmmTests& tests, const std::string& formula);
void write_lmm(std::ostream& os, const LmmFit& fit, const LmmTests& tests, const std::string& formula, Format format);

struct RScriptSpec {
  std::string csv;
  std::string formula;               // lme4 syntax, as fitted
  std::vector<std::string> factors;  // columns made factors
  bool reml = true;
  DfMethod df = DfMethod::satterthwaite;
};
// data_steps: R statements that make the data frame `d` in place of
// read.csv(spec.csv) (a caller whose data need subsetting or derived columns).
std::string lmm_r_script(const RScriptSpec& spec, const std::vector<std::string>& data_steps = {});

}  // namespace heritage::analysis::models
