#include "analysis/models/glmm_report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "analysis/distributions.hpp"
#include "analysis/r_script.hpp"

namespace heritage::analysis::models {

namespace {

using nlohmann::json;

struct FixedRow {
  std::string term;
  double estimate, se, z;
  PValue p;
};

std::vector<FixedRow> fixed_rows(const GlmmFit& fit) {
  std::vector<FixedRow> rows;
  for (Eigen::Index i = 0; i < fit.beta.size(); ++i) {
    const double se = std::sqrt(fit.vcov_beta(i, i)), z = fit.beta(i) / se;
    rows.push_back({fit.fixed_names[static_cast<size_t>(i)], fit.beta(i), se, z, normal_two_sided(z)});
  }
  return rows;
}

json finite(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string fixed4(double v, const char* f = "%.4f") {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string quoted(const std::string& s) { return r_string_literal(s); }

const char* link_name(Family f) { return f == Family::binomial ? "logit" : "log"; }

}  // namespace

json glmm_json(const GlmmFit& fit, const std::string& formula) {
  json j;
  j["model"] = "glmm";
  j["family"] = family_name(fit.family);
  j["link"] = link_name(fit.family);
  j["nagq"] = fit.nagq;
  j["formula"] = formula;
  j["response"] = fit.response;
  j["n_obs"] = fit.n;
  json fixed = json::array();
  for (const auto& r : fixed_rows(fit)) {
    json row{{"term", r.term}, {"estimate", finite(r.estimate)}, {"se", finite(r.se)}, {"z", finite(r.z)},
             {"p", to_json(r.p)}};
    if (r.p.kind == PValue::Kind::underflow) row["p_underflow"] = true;
    fixed.push_back(row);
  }
  j["fixed"] = fixed;
  j["se_method"] = fit.vcov_from_hessian ? "hessian" : "pirls_information";
  json random = json::array(), groups = json::array();
  for (const auto& r : fit.random) {
    for (size_t i = 0; i < r.effects.size(); ++i) {
      const double v = r.covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));
      random.push_back({{"group", r.group}, {"term", r.effects[i]}, {"variance", finite(v)}, {"sd", finite(std::sqrt(v))}});
    }
    groups.push_back({{"group", r.group}, {"levels", r.levels}});
  }
  j["random"] = random;
  j["groups"] = groups;
  j["loglik"] = finite(fit.loglik);
  j["deviance"] = finite(fit.deviance);
  j["aic"] = finite(fit.aic);
  j["bic"] = finite(fit.bic);
  j["theta"] = std::vector<double>(fit.theta.data(), fit.theta.data() + fit.theta.size());
  j["evaluations"] = fit.evaluations;
  j["warnings"] = fit.warnings;
  return j;
}

void write_glmm(std::ostream& os, const GlmmFit& fit, const std::string& formula, Format format) {
  if (format == Format::json) {
    os << glmm_json(fit, formula).dump(2) << "\n";
    return;
  }
  if (format == Format::text) {
    os << "Generalized linear mixed model fit by maximum likelihood ("
       << (fit.nagq > 1 ? "adaptive Gauss-Hermite quadrature, nAGQ = " + std::to_string(fit.nagq) : std::string("Laplace"))
       << ") [glmerMod]\nFamily: " << family_name(fit.family) << " (" << link_name(fit.family) << ")\n"
       << "Formula: " << formula << "\nObservations: " << fit.n << "; groups:";
    for (const auto& r : fit.random) os << " " << r.group << " " << r.levels;
    os << "\nlogLik " << fixed4(fit.loglik) << ", AIC " << fixed4(fit.aic) << ", BIC " << fixed4(fit.bic) << "\n\n";
  }
  TextTable rnd;
  rnd.caption = "Random effects";
  rnd.header = {"Group", "Term", "Variance", "Std.Dev."};
  rnd.numeric = {false, false, true, true};
  for (const auto& r : fit.random)
    for (size_t i = 0; i < r.effects.size(); ++i) {
      const double v = r.covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));
      rnd.rows.push_back({i == 0 ? r.group : "", r.effects[i], fixed4(v), fixed4(std::sqrt(v))});
    }
  write_table(os, rnd, format);
  os << "\n";
  TextTable fx;
  fx.caption = "Fixed effects (Wald z-tests)";
  fx.header = {"Term", "Estimate", "SE", "z", "p"};
  fx.numeric = {false, true, true, true, true};
  for (const auto& r : fixed_rows(fit))
    fx.rows.push_back({r.term, fixed4(r.estimate), fixed4(r.se), fixed4(r.z, "%.3f"), r.p.text()});
  write_table(os, fx, format);
  if (!fit.warnings.empty()) {
    os << "\n";
    for (const auto& w : fit.warnings) os << (format == Format::latex ? "% " : "") << "warning: " << w << "\n";
  }
}

std::string glmm_r_script(const GlmmRScriptSpec& s, const std::vector<std::string>& data_steps) {
  std::ostringstream os;
  os << "# The same model in R (lme4::glmer)\n"
     << "library(lme4)\n";
  if (data_steps.empty()) os << "d <- read.csv(" << quoted(s.csv) << ")\n";
  for (const auto& step : data_steps) os << step << "\n";
  for (const auto& f : s.factors) os << "d[[" << quoted(f) << "]] <- factor(d[[" << quoted(f) << "]])\n";
  os << "m <- glmer(" << s.formula << ", data = d, family = " << family_name(s.family) << "(link = \""
     << link_name(s.family) << "\"), nAGQ = " << s.nagq << ",\n"
     << "           # tolPwrss: glmer's default PIRLS tolerance (1e-7) leaves its deviance ~1e-4 off the\n"
     << "           # Laplace optimum; at 1e-13 it agrees with Heritage to about 1e-6\n"
     << "           control = glmerControl(optimizer = \"bobyqa\", tolPwrss = 1e-13))\n"
     << "print(summary(m))\n";
  return os.str();
}

}  // namespace heritage::analysis::models
