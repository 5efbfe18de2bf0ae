#include "analysis/models/lmm_tests.hpp"

#include "analysis/models/contrasts.hpp"
#include "analysis/models/kenward_roger.hpp"
#include "analysis/models/satterthwaite.hpp"

namespace heritage::analysis::models {

const char* df_method_name(DfMethod m) { return m == DfMethod::satterthwaite ? "Satterthwaite" : "Kenward-Roger"; }

common::Result<LmmTests> test_lmm(const LmmFit& fit, const ModelFrame& frame, const DataFrame& data, DfMethod method) {
  LmmTests out;
  out.method = method;
  const auto p = fit.beta.size();
  const std::vector<TermContrast> contrasts = type3_contrasts(frame, data);
  auto add_anova = [&](const TermContrast& c, const FTest& f) {
    EffectRow row;
    row.effect = c.term;
    row.df1 = f.df1;
    row.df2 = f.df2;
    row.F = f.F;
    row.F_scaling = f.F_scaling;
    row.p = f_upper(f.F, f.df1, f.df2);
    out.anova.push_back(std::move(row));
  };
  auto add_fixed = [&](Eigen::Index j, const ContrastTest& c) {
    CoefficientRow row;
    row.term = fit.fixed_names[static_cast<size_t>(j)];
    row.estimate = c.estimate;
    row.se = c.se;
    row.df = c.df;
    row.t = c.t;
    row.p = t_two_sided(c.t, c.df);
    out.fixed.push_back(std::move(row));
  };
  if (method == DfMethod::satterthwaite) {
    const VarparCovariance v = varpar_covariance(fit);
    out.warnings = v.warnings;
    for (Eigen::Index j = 0; j < p; ++j) add_fixed(j, satterthwaite_t(fit, v, Eigen::RowVectorXd::Unit(p, j)));
    for (const auto& c : contrasts)
      if (c.L.rows() > 0) add_anova(c, satterthwaite_f(fit, v, c.L));
    return out;
  }
  auto kr = kenward_roger_adjustment(fit);
  if (!kr) return kr.error();
  if (kr->condition <= 1e-10)
    out.warnings.push_back("the expected information of the variance parameters is near singular; Kenward-Roger used its generalised inverse");
  for (Eigen::Index j = 0; j < p; ++j) add_fixed(j, kenward_roger_t(fit, *kr, Eigen::RowVectorXd::Unit(p, j)));
  for (const auto& c : contrasts)
    if (c.L.rows() > 0) add_anova(c, kenward_roger_f(fit, *kr, c.L));
  return out;
}

}  // namespace heritage::analysis::models
