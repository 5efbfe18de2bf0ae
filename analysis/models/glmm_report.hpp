// Output of a GLMM fit: JSON (model, family, link, nagq, fixed rows of
// {term, estimate, se, z, p} with Wald z-tests as summary.glmerMod, random
// rows of {group, term, variance, sd}, loglik, aic, bic, warnings), text,
// Markdown and LaTeX tables, and the equivalent lme4::glmer R script.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "analysis/models/glmm.hpp"
#include "analysis/report.hpp"

namespace heritage::analysis::models {

nlohmann::json glmm_json(const GlmmFit& fit, const std::string& formula);
void write_glmm(std::ostream& os, const GlmmFit& fit, const std::string& formula, Format format);

struct GlmmRScriptSpec {
  std::string csv;
  std::string formula;               // lme4 syntax, cbind() included
  std::vector<std::string> factors;  // columns made factors
  Family family = Family::binomial;
  int nagq = 1;
};
// data_steps: as lmm_r_script's, statements that make `d` in place of read.csv(spec.csv).
std::string glmm_r_script(const GlmmRScriptSpec& spec, const std::vector<std::string>& data_steps = {});

}  // namespace heritage::analysis::models
