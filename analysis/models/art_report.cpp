#include "analysis/models/art_report.hpp"

#include <cmath>
#include <cstdio>

namespace heritage::analysis::models {

namespace {

std::string num(double v, int digits = 6) {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

nlohmann::json json_num(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

nlohmann::json row_json(const ArtTest& t, bool with_aligned_by) {
  nlohmann::json j{{"effect", t.effect}, {"error", t.error}, {"df1", t.df1}, {"df2", t.df2},
                   {"ss", json_num(t.ss)}, {"ss_error", json_num(t.ss_error)}, {"F", json_num(t.F)}};
  j["p"] = analysis::to_json(t.p);
  if (with_aligned_by) j["aligned_by"] = t.aligned_by;
  return j;
}

std::string joined_factors(const ArtResult& r) {
  // The main effects are the first terms, one per factor.
  std::string s;
  for (const auto& e : r.effects) {
    if (e.find(':') != std::string::npos) break;
    if (!s.empty()) s += '*';
    s += e;
  }
  return s;
}

}  // namespace

std::string art_formula(const ArtResult& r) {
  std::string f = r.dv + " ~ " + joined_factors(r);
  if (r.model == "aov") f += " + Error(" + r.subject + ")";
  return f;
}

nlohmann::json to_json(const ArtResult& r, const std::optional<ArtContrasts>& contrasts) {
  nlohmann::json j;
  j["analysis"] = "aligned rank transform";
  j["formula"] = art_formula(r);
  j["model"] = r.model;
  j["ss_type"] = r.model == "aov" ? 1 : 3;
  j["dv"] = r.dv;
  j["n_observations"] = r.n_observations;
  j["anova"] = nlohmann::json::array();
  for (const auto& t : r.anova) j["anova"].push_back(row_json(t, false));
  nlohmann::json sums = nlohmann::json::array();
  for (size_t k = 0; k < r.effects.size(); ++k) sums.push_back({{"effect", r.effects[k]}, {"sum", r.aligned_sums[k]}});
  nlohmann::json others = nlohmann::json::array();
  for (const auto& t : r.aligned_anova) others.push_back(row_json(t, true));
  j["checks"] = {{"aligned_sums", sums},
                 {"aligned_sums_zero", r.aligned_sums_zero},
                 {"aligned_anova", others},
                 {"aligned_anova_max_F", r.max_aligned_F},
                 {"aligned_anova_F_zero", r.aligned_F_zero}};
  if (contrasts) {
    nlohmann::json c{{"term", contrasts->term}, {"adjust", contrasts->adjust}, {"n_means", contrasts->n_means}};
    c["rows"] = nlohmann::json::array();
    for (const auto& row : contrasts->rows)
      c["rows"].push_back({{"contrast", row.contrast}, {"estimate", row.estimate}, {"se", row.se}, {"df", row.df},
                           {"t", row.t}, {"p", row.p}});
    j["contrasts"] = c;
  }
  j["warnings"] = r.warnings;
  return j;
}

void write_art(std::ostream& os, const ArtResult& r, const std::optional<ArtContrasts>& contrasts, Format format) {
  if (format == Format::json) {
    os << to_json(r, contrasts).dump(2) << '\n';
    return;
  }
  TextTable t;
  t.caption = "Aligned rank transform ANOVA: " + art_formula(r) +
              (r.model == "aov" ? " (aov, Type I in error strata)" : " (lm, Type III, sum-to-zero coding)");
  t.header = {"Effect", "Error", "Df", "Df.res", "F", "p"};
  t.numeric = {false, false, true, true, true, true};
  for (const auto& row : r.anova)
    t.rows.push_back({row.effect, row.error, num(row.df1), num(row.df2), num(row.F, 7), row.p.text()});
  write_table(os, t, format);
  os << '\n';
  TextTable c;
  c.caption = std::string("Check: column sums of aligned responses (should all be ~0): ") +
              (r.aligned_sums_zero ? "ok" : "NOT ~0");
  c.header = {"Aligned for", "Sum"};
  c.numeric = {false, true};
  for (size_t k = 0; k < r.effects.size(); ++k) c.rows.push_back({r.effects[k], num(r.aligned_sums[k], 3)});
  write_table(os, c, format);
  os << "\nCheck: F of ANOVAs on aligned responses not of interest (should all be ~0): max F = "
     << num(r.max_aligned_F, 3) << " over " << r.aligned_anova.size() << " tests, "
     << (r.aligned_F_zero ? "ok" : "NOT ~0") << '\n';
  if (contrasts) {
    os << '\n';
    TextTable ct;
    ct.caption = "ART-C contrasts for " + contrasts->term + " (P value adjustment: tukey method for comparing a family of " +
                 std::to_string(contrasts->n_means) + " estimates)";
    ct.header = {"Contrast", "Estimate", "SE", "df", "t", "p"};
    ct.numeric = {false, true, true, true, true, true};
    for (const auto& row : contrasts->rows)
      ct.rows.push_back({row.contrast, num(row.estimate), num(row.se), num(row.df), num(row.t), num(row.p, 4)});
    write_table(os, ct, format);
  }
  for (const auto& w : r.warnings) os << "warning: " << w << '\n';
}

void write_art_r_script(std::ostream& os, const ArtResult& r, const ArtData& data, const std::string& csv_path,
                        const std::optional<std::string>& contrast_term) {
  os << "# The aligned rank transform ANOVA that `heritage art` ran, with ARTool.\n"
     << "library(ARTool)\n"
     << "d <- read.csv(\"" << csv_path << "\")\n";
  for (const auto& f : data.factors) os << "d$" << f.name << " <- factor(d$" << f.name << ")\n";
  if (r.model == "aov") os << "d$" << r.subject << " <- factor(d$" << r.subject << ")\n";
  os << "m <- art(" << art_formula(r) << ", data = d)\n"
     << "summary(m)  # the aligned responses' column sums and F values (should be ~0)\n"
     << "anova(m)\n";
  if (contrast_term) os << "art.con(m, \"" << *contrast_term << "\")  # ART-C, Tukey-adjusted\n";
}

}  // namespace heritage::analysis::models
