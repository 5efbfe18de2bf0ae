// The tables lmerTest prints for an LMM: each coefficient's t-test
// (summary) and the Type III F-test of each fixed term (anova), with
// Satterthwaite's df or Kenward-Roger's df and scaled F.
#pragma once

#include <string>
#include <vector>

#include "analysis/distributions.hpp"
#include "analysis/models/lmm.hpp"
#include "analysis/models/model_frame.hpp"
#include "common/result.hpp"

namespace heritage::analysis::models {

enum class DfMethod { satterthwaite, kenward_roger };
const char* df_method_name(DfMethod m);  // "Satterthwaite", "Kenward-Roger"

struct CoefficientRow {
  std::string term;
  double estimate = 0, se = 0, df = 0, t = 0;
  PValue p;
};

struct EffectRow {
  std::string effect;
  double df1 = 0, df2 = 0, F = 0;
  double F_scaling = 1;  // Kenward-Roger only
  PValue p;
};

struct LmmTests {
  DfMethod method = DfMethod::satterthwaite;
  std::vector<CoefficientRow> fixed;
  std::vector<EffectRow> anova;
  std::vector<std::string> warnings;  // from the df computations (Hessian eigenvalues)
};

// Bad input: Kenward-Roger on an ML fit.
common::Result<LmmTests> test_lmm(const LmmFit& fit, const ModelFrame& frame, const DataFrame& data, DfMethod method);

}  // namespace heritage::analysis::models
