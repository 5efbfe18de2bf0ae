#include "analysis/models/lmm_report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "analysis/r_script.hpp"

namespace heritage::analysis::models {

namespace {

using nlohmann::json;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// p, with "p_underflow": true where p is only the bound kSmallestReportedP.
json with_p(json row, const PValue& p) {
  row["p"] = to_json(p);
  if (p.kind == PValue::Kind::underflow) row["p_underflow"] = true;
  return row;
}

std::string fmt(double v, const char* f = "%.4f") {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

struct RandomRow {
  std::string group, term;
  double variance, sd;
};

std::vector<RandomRow> random_rows(const LmmFit& fit) {
  std::vector<RandomRow> rows;
  for (const auto& r : fit.random)
    for (size_t i = 0; i < r.effects.size(); ++i) {
      const double v = r.covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));
      rows.push_back({r.group, r.effects[i], v, std::sqrt(v)});
    }
  return rows;
}

double corr(const RandomTermFit& r, size_t i, size_t j) {
  const auto a = static_cast<Eigen::Index>(i), b = static_cast<Eigen::Index>(j);
  const double d = std::sqrt(r.covariance(a, a) * r.covariance(b, b));
  return d > 0 ? r.covariance(a, b) / d : std::nan("");
}

std::string r_string(const std::string& s) { return r_string_literal(s); }

}  // namespace

json lmm_json(const LmmFit& fit, const LmmTests& tests, const std::string& formula) {
  json j;
  j["model"] = "lmm";
  j["family"] = "gaussian";
  j["formula"] = formula;
  j["response"] = fit.response;
  j["n_obs"] = fit.problem->n();
  j["reml"] = fit.reml;
  j["df_method"] = df_method_name(tests.method);
  json fixed = json::array();
  for (const auto& r : tests.fixed)
    fixed.push_back(with_p({{"term", r.term}, {"estimate", num(r.estimate)}, {"se", num(r.se)}, {"df", num(r.df)},
                            {"t", num(r.t)}},
                           r.p));
  j["fixed"] = fixed;
  json anova = json::array();
  for (const auto& r : tests.anova) {
    json a = with_p({{"effect", r.effect}, {"df1", num(r.df1)}, {"df2", num(r.df2)}, {"F", num(r.F)}}, r.p);
    if (tests.method == DfMethod::kenward_roger) a["F_scaling"] = num(r.F_scaling);
    anova.push_back(a);
  }
  j["anova"] = anova;
  json random = json::array();
  for (const auto& r : random_rows(fit))
    random.push_back({{"group", r.group}, {"term", r.term}, {"variance", num(r.variance)}, {"sd", num(r.sd)}});
  j["random"] = random;
  json corr_rows = json::array();
  for (const auto& r : fit.random)
    for (size_t a = 0; a < r.effects.size(); ++a)
      for (size_t b = a + 1; b < r.effects.size(); ++b)
        corr_rows.push_back({{"group", r.group}, {"term1", r.effects[a]}, {"term2", r.effects[b]}, {"corr", num(corr(r, a, b))}});
  j["corr"] = corr_rows;
  json groups = json::array();
  for (const auto& r : fit.random) groups.push_back({{"group", r.group}, {"levels", r.levels}});
  j["groups"] = groups;
  j["residual_variance"] = num(fit.sigma * fit.sigma);
  j["loglik"] = num(fit.loglik);
  j["aic"] = num(fit.aic);
  j["bic"] = num(fit.bic);
  j["criterion"] = fit.reml ? "REML" : "ML";
  j["theta"] = std::vector<double>(fit.theta.data(), fit.theta.data() + fit.theta.size());
  j["evaluations"] = fit.evaluations;
  std::vector<std::string> warnings = fit.warnings;
  warnings.insert(warnings.end(), tests.warnings.begin(), tests.warnings.end());
  j["warnings"] = warnings;
  return j;
}

void write_lmm(std::ostream& os, const LmmFit& fit, const LmmTests& tests, const std::string& formula, Format format) {
  if (format == Format::json) {
    os << lmm_json(fit, tests, formula).dump(2) << "\n";
    return;
  }
  const std::string criterion = fit.reml ? "REML" : "ML";
  if (format == Format::text) {
    os << "Linear mixed model fit by " << (fit.reml ? "REML" : "maximum likelihood") << " (lme4's profiled deviance, BOBYQA)\n"
       << "Formula: " << formula << "\n"
       << "Observations: " << fit.problem->n() << "; groups:";
    for (const auto& r : fit.random) os << " " << r.group << " " << r.levels;
    os << "\n" << criterion << " logLik " << fmt(fit.loglik) << ", AIC " << fmt(fit.aic) << ", BIC " << fmt(fit.bic) << "\n\n";
  }
  TextTable rnd;
  rnd.caption = "Random effects";
  rnd.header = {"Group", "Term", "Variance", "Std.Dev.", "Corr"};
  rnd.numeric = {false, false, true, true, false};
  for (const auto& r : fit.random)
    for (size_t i = 0; i < r.effects.size(); ++i) {
      const double v = r.covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));
      std::string c;
      for (size_t k = 0; k < i; ++k) {
        if (k) c += ' ';
        c += fmt(corr(r, i, k), "%.3f");
      }
      rnd.rows.push_back({i == 0 ? r.group : "", r.effects[i], fmt(v), fmt(std::sqrt(v)), c});
    }
  rnd.rows.push_back({"Residual", "", fmt(fit.sigma * fit.sigma), fmt(fit.sigma), ""});
  write_table(os, rnd, format);
  os << "\n";
  TextTable fx;
  fx.caption = std::string("Fixed effects (t-tests, ") + df_method_name(tests.method) + " df)";
  fx.header = {"Term", "Estimate", "SE", "df", "t", "p"};
  fx.numeric = {false, true, true, true, true, true};
  for (const auto& r : tests.fixed)
    fx.rows.push_back({r.term, fmt(r.estimate), fmt(r.se), fmt(r.df, "%.2f"), fmt(r.t, "%.3f"), r.p.text()});
  write_table(os, fx, format);
  os << "\n";
  TextTable an;
  an.caption = std::string("Type III ANOVA (") + df_method_name(tests.method) + " df" +
               (tests.method == DfMethod::kenward_roger ? ", scaled F" : "") + ")";
  an.header = {"Effect", "df1", "df2", "F", "p"};
  an.numeric = {false, true, true, true, true};
  for (const auto& r : tests.anova)
    an.rows.push_back({r.effect, fmt(r.df1, "%.0f"), fmt(r.df2, "%.2f"), fmt(r.F, "%.3f"), r.p.text()});
  write_table(os, an, format);
  std::vector<std::string> warnings = fit.warnings;
  warnings.insert(warnings.end(), tests.warnings.begin(), tests.warnings.end());
  if (!warnings.empty()) {
    os << "\n";
    for (const auto& w : warnings) os << (format == Format::latex ? "% " : "") << "warning: " << w << "\n";
  }
}

std::string lmm_r_script(const RScriptSpec& s, const std::vector<std::string>& data_steps) {
  std::ostringstream os;
  os << "# The same model in R (lme4 + lmerTest" << (s.df == DfMethod::kenward_roger ? " + pbkrtest" : "") << ")\n"
     << "library(lmerTest)\n";
  if (data_steps.empty()) os << "d <- read.csv(" << r_string(s.csv) << ")\n";
  for (const auto& step : data_steps) os << step << "\n";
  for (const auto& f : s.factors) os << "d[[" << r_string(f) << "]] <- factor(d[[" << r_string(f) << "]])\n";
  const char* ddf = s.df == DfMethod::kenward_roger ? "Kenward-Roger" : "Satterthwaite";
  os << "m <- lmer(" << s.formula << ", data = d, REML = " << (s.reml ? "TRUE" : "FALSE") << ")\n"
     << "print(summary(m, ddf = \"" << ddf << "\"))\n"
     << "print(anova(m, type = 3, ddf = \"" << ddf << "\"))\n";
  return os.str();
}

}  // namespace heritage::analysis::models
