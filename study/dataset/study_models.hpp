// The model each measure of a study database calls for (issue 16), fitted
// on the trial-level data next to the ANOVA on participant means:
//   - times (tct_s and other durations, unit s): a linear mixed model on log
//     time, trials as observations, (1 | participant); a random slope for the
//     within factor, (1 + material | participant) (lme4 prints it
//     `(material | participant)`), only where every participant has at least
//     two trials in every within level (otherwise the slope is confounded
//     with the residual; the seed's protocol has one trial per task). The
//     same rule holds for the raw-scale LMM and the Poisson GLMM; the CLMM
//     and the per-stitch binomial GLMM keep the random intercept;
//   - per-stitch errors (embroidery's error_rate_percent): a binomial GLMM
//     (logit) on cbind(errors, stitched - errors) per trial, errors =
//     error_rate_percent * stitched / 100 (the per-stitch Bernoulli
//     likelihood up to a constant);
//   - the realism rating: a cumulative link mixed model (logit), random
//     intercept per participant, each fixed term tested by likelihood ratio
//     (JSON "lr_tests", analysis/models/ordinal_lr.hpp: Type II, the model
//     with the term against the one without it);
//   - counts (camera_checks, retries, stitched; unit 1, whole numbers): a
//     Poisson GLMM (log);
//   - every other measure (NASA-TLX scores, mm, percent, glaze CV): an LMM on
//     the raw scale.
// Fixed effects: the protocol's between factor crossed with its within
// factor where the measure is taken in every within level (scope "all"),
// else the between factor alone within each task that has it (scope = the
// task). Factor levels keep the protocol's order (the reference level is the
// protocol's first) and are named in the JSON under "levels".
// A model that cannot be fitted (no variance, one level, one observation
// per participant, ...) gets the reason in not_fitted, never an error.
#pragma once

#include <nlohmann/json.hpp>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/report.hpp"
#include "common/result.hpp"
#include "study/dataset/study_dataset.hpp"
#include "study/protocol/analysis_plan.hpp"

namespace heritage::study {

// MeasureModel, to_string(MeasureModel) and measure_model_named(): the
// model names an analysis plan uses (study/protocol/analysis_plan.hpp).

// The model `analyze --models` fits for a measure (see above).
MeasureModel default_model_for(const StudyData& data, const std::string& dv);

struct MeasureModelFit {
  std::string dv, scope;              // scope: "all" or a task id
  MeasureModel model = MeasureModel::lmm;
  std::string formula;                // lme4 syntax, as fitted
  std::optional<std::string> not_fitted;  // why the model could not be fitted
  nlohmann::json json;                // the fit's fields (fixed, anova, random, ...); null when not fitted
  // The R code of this fit (lme4/lmerTest/ordinal): from the data frame
  // `study` (the long export, read by models_r_script) to the printed fit.
  std::string r_call;
  std::map<analysis::Format, std::string> rendered;  // the fit's tables as text, markdown and latex
};

// One fit per scope of the measure. Bad input (exit 2) only for a dv that
// is not one of data.metrics; anova and art are the ANOVA's business and are
// refused here (bad input, naming the model).
common::Result<std::vector<MeasureModelFit>> fit_measure_model(const StudyData& data, const std::string& dv,
                                                               MeasureModel model);

// Every measure (or only `dv`) with the model default_model_for picks, in
// data.metrics order. Bad input for a dv that is not one of data.metrics.
common::Result<std::vector<MeasureModelFit>> fit_study_models(const StudyData& data,
                                                              const std::optional<std::string>& dv = std::nullopt);

nlohmann::json to_json(const MeasureModelFit& fit);
// A heading naming dv, scope, model and formula, then the fit's tables (or
// the reason it was not fitted). Nothing for the csv and json formats.
void write_measure_model(std::ostream& os, const MeasureModelFit& fit, analysis::Format format);

// An R script that loads the trial-level CSV `csv` (as `heritage analyze
// --models --r-script` writes it beside the script) and runs every fit's R
// call: the fits in the list `fits` by "dv scope", the CLMMs' likelihood-ratio
// tests (anova(m0, m1)) in `lr_tests` by "dv scope term".
std::string models_r_script(const std::vector<MeasureModelFit>& fits, const std::string& csv);

}  // namespace heritage::study
