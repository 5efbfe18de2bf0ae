#include "analysis/consistency.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/descriptives.hpp"
#include "analysis/distributions.hpp"

namespace heritage::analysis {

namespace {

using nlohmann::json;

int decimals_of(double x) {
  for (int d = 0; d <= 8; ++d) {
    const double s = x * std::pow(10.0, d);
    if (std::fabs(s - std::round(s)) < 1e-7 * std::max(1.0, std::fabs(s))) return d;
  }
  return 8;
}

double half_unit(int decimals) { return 0.5 * std::pow(10.0, -decimals); }

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string p_text(double p) { return p < 1e-4 ? fmt("%.2g", p) : fmt("%.4f", p); }

double p_of(const PValue& p) { return p.kind == PValue::Kind::undefined ? 1.0 : p.p; }

double oneway_p(const std::vector<SummaryGroup>& g, const std::vector<double>& means, const std::vector<double>& sds) {
  double n = 0.0, sum = 0.0;
  for (size_t i = 0; i < g.size(); ++i) {
    n += g[i].n;
    sum += g[i].n * means[i];
  }
  const double grand = sum / n;
  double ssb = 0.0, ssw = 0.0;
  for (size_t i = 0; i < g.size(); ++i) {
    ssb += g[i].n * (means[i] - grand) * (means[i] - grand);
    ssw += (g[i].n - 1.0) * sds[i] * sds[i];
  }
  const double k = static_cast<double>(g.size());
  return p_of(f_upper((ssb / (k - 1.0)) / (ssw / (n - k)), k - 1.0, n - k));
}

struct Walker {
  const std::string& file;
  std::vector<SummaryCheck> out;

  common::Result<SummaryGroup> group(const json& j, std::string name, const std::string& where,
                                     std::optional<double> inherited_n) {
    SummaryGroup g;
    g.name = std::move(name);
    g.mean = j.at("mean").get<double>();
    g.sd = j.at("sd").get<double>();
    g.mean_decimals = decimals_of(g.mean);
    g.sd_decimals = decimals_of(g.sd);
    if (j.contains("n") && j["n"].is_number()) g.n = j["n"].get<double>();
    else if (inherited_n) g.n = *inherited_n;
    else return common::bad_input(file, where + "/n", "group '" + g.name + "' has no n (and no n_per_arm above it)");
    if (!(g.n >= 2.0)) return common::bad_input(file, where + "/n", "n must be at least 2");
    if (!(g.sd > 0.0)) return common::bad_input(file, where + "/sd", "sd must be positive");
    return g;
  }

  static bool is_group(const json& j) {
    return j.is_object() && j.contains("mean") && j.contains("sd") && j["mean"].is_number() && j["sd"].is_number();
  }

  common::Status walk(const json& j, const std::string& where, std::optional<double> n, double alpha) {
    if (j.is_array()) {
      for (size_t i = 0; i < j.size(); ++i) HERITAGE_TRY(walk(j[i], where + "/" + std::to_string(i), n, alpha));
      return {};
    }
    if (!j.is_object()) return {};
    for (const char* key : {"n_per_arm", "n_per_group"})
      if (j.contains(key) && j[key].is_number()) n = j[key].get<double>();
    if (j.contains("alpha") && j["alpha"].is_number()) alpha = j["alpha"].get<double>();
    std::vector<SummaryGroup> groups;
    if (j.contains("groups") && j["groups"].is_array()) {
      for (size_t i = 0; i < j["groups"].size(); ++i) {
        const json& gj = j["groups"][i];
        const std::string gw = where + "/groups/" + std::to_string(i);
        if (!is_group(gj)) return common::bad_input(file, gw, "a group needs numeric mean and sd");
        auto g = group(gj, gj.contains("name") && gj["name"].is_string() ? gj["name"].get<std::string>() : std::to_string(i),
                       gw, n);
        if (!g) return g.error();
        groups.push_back(*g);
      }
    } else {
      for (const auto& [key, value] : j.items())
        if (is_group(value)) {
          auto g = group(value, key, where + "/" + key, n);
          if (!g) return g.error();
          groups.push_back(*g);
        }
    }
    if (groups.size() >= 2) HERITAGE_TRY(check(j, where, std::move(groups), alpha));
    for (const auto& [key, value] : j.items())
      if ((value.is_object() && !is_group(value)) || (value.is_array() && key != "groups"))
        HERITAGE_TRY(walk(value, where + "/" + key, n, alpha));
    return {};
  }

  common::Status check(const json& j, const std::string& where, std::vector<SummaryGroup> groups, double alpha) {
    SummaryCheck c;
    c.where = where;
    c.groups = std::move(groups);
    const auto& g = c.groups;
    if (g.size() == 2) {
      c.test = "Welch t";
      const TTest w = welch_t_test(g[0].n, g[0].mean, g[0].sd, g[1].n, g[1].mean, g[1].sd);
      c.statistic = w.t;
      c.df1 = w.df;
      c.p = p_of(w.p);
      const double hm = half_unit(g[0].mean_decimals) + half_unit(g[1].mean_decimals);
      const double diff = std::fabs(g[0].mean - g[1].mean);
      const double d_min = std::max(0.0, diff - hm), d_max = diff + hm;
      const double s0_lo = std::max(g[0].sd - half_unit(g[0].sd_decimals), 1e-12 * g[0].sd);
      const double s1_lo = std::max(g[1].sd - half_unit(g[1].sd_decimals), 1e-12 * g[1].sd);
      const double s0_hi = g[0].sd + half_unit(g[0].sd_decimals), s1_hi = g[1].sd + half_unit(g[1].sd_decimals);
      c.p_min = 1.0;
      c.p_max = 0.0;
      for (auto test : {&welch_t_test, &student_t_test}) {
        for (double s0 : {s0_lo, s0_hi})
          for (double s1 : {s1_lo, s1_hi}) {
            const double lo = p_of(test(g[0].n, d_max, s0, g[1].n, 0.0, s1).p);
            const double hi = p_of(test(g[0].n, d_min, s0, g[1].n, 0.0, s1).p);
            c.p_min = std::min(c.p_min, lo);
            c.p_max = std::max(c.p_max, hi);
          }
      }
    } else {
      c.test = "F";
      std::vector<double> means, sds, far, near, sd_lo, sd_hi;
      double n = 0.0, sum = 0.0;
      for (const auto& x : g) {
        means.push_back(x.mean);
        sds.push_back(x.sd);
        n += x.n;
        sum += x.n * x.mean;
      }
      const double grand = sum / n;
      for (const auto& x : g) {
        const double h = half_unit(x.mean_decimals);
        far.push_back(x.mean + (x.mean >= grand ? h : -h));
        near.push_back(std::fabs(x.mean - grand) <= h ? grand : x.mean + (x.mean >= grand ? -h : h));
        sd_lo.push_back(std::max(x.sd - half_unit(x.sd_decimals), 1e-12 * x.sd));
        sd_hi.push_back(x.sd + half_unit(x.sd_decimals));
      }
      const double k = static_cast<double>(g.size());
      c.df1 = k - 1.0;
      c.df2 = n - k;
      double ssb = 0.0, ssw = 0.0;
      for (size_t i = 0; i < g.size(); ++i) {
        ssb += g[i].n * (means[i] - grand) * (means[i] - grand);
        ssw += (g[i].n - 1.0) * sds[i] * sds[i];
      }
      c.statistic = (ssb / c.df1) / (ssw / c.df2);
      c.p = oneway_p(g, means, sds);
      c.p_min = oneway_p(g, far, sd_lo);
      c.p_max = oneway_p(g, near, sd_hi);
    }

    std::string failures;
    auto claim = [&](ReportedP r, bool ok, const std::string& text) {
      c.reported.push_back(r);
      if (!ok) failures += (failures.empty() ? "" : "; ") + text;
    };
    if (j.contains("reported_p") && j["reported_p"].is_number()) {
      const double v = j["reported_p"].get<double>();
      const int d = decimals_of(v);
      const double h = half_unit(d);
      claim(ReportedP{ReportedP::Kind::equal, v, d}, c.p_max >= v - h && c.p_min <= v + h,
            "reported p = " + p_text(v) + " is outside [" + p_text(c.p_min) + ", " + p_text(c.p_max) + "]");
    }
    if (j.contains("reported_p_below") && j["reported_p_below"].is_number()) {
      const double v = j["reported_p_below"].get<double>();
      claim(ReportedP{ReportedP::Kind::below, v, 0}, c.p_min < v,
            "reported p < " + p_text(v) + " but p >= " + p_text(c.p_min));
    }
    if (j.contains("reported_p_above") && j["reported_p_above"].is_number()) {
      const double v = j["reported_p_above"].get<double>();
      claim(ReportedP{ReportedP::Kind::above, v, 0}, c.p_max > v,
            "reported p > " + p_text(v) + " but p <= " + p_text(c.p_max));
    }
    if (j.contains("reported") && j["reported"].is_string()) {
      std::string s = j["reported"].get<std::string>();
      std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
      if (s == "n.s." || s == "ns" || s == "n.s" || s == "not significant")
        claim(ReportedP{ReportedP::Kind::not_significant, alpha, 0}, c.p_max >= alpha,
              "reported n.s. (p >= " + p_text(alpha) + ") but p <= " + p_text(c.p_max));
    }
    c.consistent = failures.empty();
    std::string head = c.test == "F" ? "F(" + fmt("%g", c.df1) + ", " + fmt("%g", c.df2) + ") = " + fmt("%.2f", c.statistic)
                                     : "Welch t(" + fmt("%.1f", c.df1) + ") = " + fmt("%.2f", c.statistic);
    head += ", p = " + p_text(c.p) + " (rounding allows " + p_text(c.p_min) + " to " + p_text(c.p_max) + ")";
    if (c.reported.empty()) c.verdict = head + "; no p reported";
    else if (c.consistent) c.verdict = head + "; consistent with the reported p";
    else c.verdict = head + "; INCONSISTENT: " + failures;
    out.push_back(std::move(c));
    return {};
  }
};

}  // namespace

common::Result<std::vector<SummaryCheck>> check_summaries(const nlohmann::json& doc, const std::string& file) {
  Walker w{file, {}};
  try {
    HERITAGE_TRY(w.walk(doc, "", std::nullopt, 0.05));
  } catch (const nlohmann::json::exception& e) {
    return common::bad_input(file, "", std::string("unexpected JSON value: ") + e.what());
  }
  if (w.out.empty())
    return common::bad_input(file, "", "no comparison found (need two or more groups with mean, sd and n)");
  return std::move(w.out);
}

}  // namespace heritage::analysis
