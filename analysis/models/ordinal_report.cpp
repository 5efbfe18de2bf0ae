#include "analysis/models/ordinal_report.hpp"

#include <cmath>
#include <cstdio>

namespace heritage::analysis::models {

namespace {

nlohmann::json json_num(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

std::string num(double v, int digits = 6) {
  if (std::isnan(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

nlohmann::json rows_json(const std::vector<OrdinalCoefficient>& rows, bool with_test) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : rows) {
    nlohmann::json j{{"term", c.term}, {"estimate", json_num(c.estimate)}, {"se", json_num(c.se)}};
    if (with_test) {
      j["z"] = json_num(c.z);
      j["p"] = json_num(c.p);
    }
    out.push_back(j);
  }
  return out;
}

}  // namespace

nlohmann::json to_json(const OrdinalFit& fit) {
  nlohmann::json j;
  j["model"] = fit.model;
  j["family"] = "ordinal";
  j["link"] = link_name(fit.link);
  j["n_observations"] = fit.n_observations;
  j["thresholds"] = rows_json(fit.thresholds, false);
  j["fixed"] = rows_json(fit.fixed, true);
  j["random"] = nlohmann::json::array();
  if (fit.model == "clmm") {
    j["random"].push_back(
        {{"group", fit.group_name}, {"term", "(Intercept)"}, {"variance", fit.random_variance}, {"sd", fit.random_sd}});
    j["n_groups"] = fit.n_groups;
  }
  j["loglik"] = fit.loglik;
  j["aic"] = fit.aic;
  j["max_abs_gradient"] = fit.max_abs_gradient;
  j["hessian_condition"] = json_num(fit.hessian_condition);
  j["warnings"] = fit.warnings;
  return j;
}

void write_ordinal(std::ostream& os, const OrdinalFit& fit, Format format) {
  if (format == Format::json) {
    os << to_json(fit).dump(2) << '\n';
    return;
  }
  TextTable f;
  f.caption = std::string(fit.model == "clmm" ? "Cumulative link mixed model (Laplace)" : "Cumulative link model") +
              ", link " + link_name(fit.link) + ": coefficients";
  f.header = {"Term", "Estimate", "SE", "z", "p"};
  f.numeric = {false, true, true, true, true};
  for (const auto& c : fit.fixed) f.rows.push_back({c.term, num(c.estimate), num(c.se), num(c.z, 4), num(c.p, 4)});
  write_table(os, f, format);
  os << '\n';
  TextTable t;
  t.caption = "Thresholds";
  t.header = {"Threshold", "Estimate", "SE"};
  t.numeric = {false, true, true};
  for (const auto& c : fit.thresholds) t.rows.push_back({c.term, num(c.estimate), num(c.se)});
  write_table(os, t, format);
  if (fit.model == "clmm")
    os << "\nRandom intercept " << fit.group_name << ": variance " << num(fit.random_variance) << ", sd "
       << num(fit.random_sd) << " (" << fit.n_groups << " groups)\n";
  os << "\nlogLik " << num(fit.loglik, 10) << ", AIC " << num(fit.aic, 8) << ", n = " << fit.n_observations << '\n';
  for (const auto& w : fit.warnings) os << "warning: " << w << '\n';
}

}  // namespace heritage::analysis::models
