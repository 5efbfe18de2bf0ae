#include "analysis/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace heritage::analysis {

namespace {

using nlohmann::json;

json num(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

std::string fmt(double v, const char* f = "%.4g") {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string df_text(double df) {
  if (std::fabs(df - std::round(df)) < 1e-9) return fmt(df, "%.0f");
  return fmt(df, "%.2f");
}

// ".23": APA drops the leading zero of values that cannot exceed 1.
std::string no_lead(double v, const char* f = "%.2f") {
  std::string s = fmt(v, f);
  if (s.rfind("0.", 0) == 0) s.erase(0, 1);
  else if (s.rfind("-0.", 0) == 0) s.erase(1, 1);
  return s;
}

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string md_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string latex_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': case '%': case '$': case '#': case '_': case '{': case '}':
        out += '\\';
        out += c;
        break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '\\': out += "\\textbackslash{}"; break;
      default: out += c;
    }
  }
  return out;
}

std::string p_cell(const PValue& p) {
  switch (p.kind) {
    case PValue::Kind::underflow: return "<1e-300";
    case PValue::Kind::exact_zero: return "0";
    case PValue::Kind::undefined: return "n/a";
    case PValue::Kind::value: break;
  }
  return p.p < 1e-4 ? fmt(p.p, "%.3g") : fmt(p.p, "%.4f");
}

}  // namespace

std::optional<Format> parse_format(std::string_view name) {
  if (name == "text") return Format::text;
  if (name == "json") return Format::json;
  if (name == "csv") return Format::csv;
  if (name == "markdown" || name == "md") return Format::markdown;
  if (name == "latex" || name == "tex") return Format::latex;
  return std::nullopt;
}

std::string apa_sentence(const Effect& e, bool corrected) {
  double df1 = e.df1, df2 = e.df2;
  PValue p = e.p;
  if (corrected && e.greenhouse_geisser) {
    df1 = e.greenhouse_geisser->df1;
    df2 = e.greenhouse_geisser->df2;
    p = e.greenhouse_geisser->p;
  }
  std::string F = std::isinf(e.F) ? "∞" : fmt(e.F, "%.2f");
  std::string s = "F(" + df_text(df1) + ", " + df_text(df2) + ") = " + F + ", ";
  if (p.kind == PValue::Kind::exact_zero) s += "p = 0 (no error variance)";
  else s += apa_p(p);
  s += ", ηp² = " + no_lead(e.partial_eta_sq);
  return s;
}

json json_number(double v) { return num(v); }
std::string number_text(double v, const char* format) { return fmt(v, format); }

json to_json(const PValue& p) { return p.kind == PValue::Kind::undefined ? json(nullptr) : json(p.p); }

namespace {
json p_fields(json j, const PValue& p) {
  j["p"] = to_json(p);
  if (p.kind == PValue::Kind::underflow) j["p_underflow"] = true;
  if (p.kind == PValue::Kind::exact_zero) j["p_note"] = "the statistic is infinite (zero error variance): p is exactly 0";
  if (p.kind == PValue::Kind::undefined) j["p_note"] = "0/0: no error variance and no effect";
  return j;
}
}  // namespace

json to_json(const AnovaTable& t) {
  json j;
  j["design"] = t.design;
  j["dv"] = t.dv;
  j["ss_type"] = static_cast<int>(t.ss_type);
  j["between"] = t.between;
  j["within"] = t.within;
  j["observed"] = t.observed;
  j["n_subjects"] = t.n_subjects;
  j["n_observations"] = t.n_observations;
  json ex = json::array();
  for (const auto& e : t.excluded) ex.push_back({{"subject", e.subject}, {"reason", e.reason}});
  j["excluded"] = ex;
  json effects = json::array();
  for (const auto& e : t.effects) {
    json x{{"effect", e.name}, {"df1", num(e.df1)}, {"df2", num(e.df2)}, {"ss", num(e.ss)}, {"ms", num(e.ms)},
           {"F", num(e.F)}};
    x = p_fields(x, e.p);
    x["partial_eta_sq"] = num(e.partial_eta_sq);
    x["ges"] = num(e.ges);
    x["error_term"] = e.error_term;
    x["apa"] = apa_sentence(e);
    if (e.greenhouse_geisser) {
      const CorrectedTest& c = *e.greenhouse_geisser;
      x["greenhouse_geisser"] = p_fields(json{{"epsilon", num(c.epsilon)}, {"df1", num(c.df1)}, {"df2", num(c.df2)}}, c.p);
    }
    if (e.huynh_feldt) {
      const CorrectedTest& c = *e.huynh_feldt;
      x["huynh_feldt"] = p_fields(json{{"epsilon", num(c.epsilon)}, {"epsilon_uncapped", num(c.epsilon_uncapped)},
                                       {"df1", num(c.df1)}, {"df2", num(c.df2)}},
                                  c.p);
    }
    effects.push_back(x);
  }
  j["effects"] = effects;
  json strata = json::array();
  for (const auto& s : t.strata) strata.push_back({{"name", s.name}, {"df", num(s.df)}, {"ss", num(s.ss)}, {"ms", num(s.ms)}});
  if (t.design == "between" && !t.strata.empty())
    j["residual"] = {{"df", num(t.strata[0].df)}, {"ss", num(t.strata[0].ss)}, {"ms", num(t.strata[0].ms)}};
  j["strata"] = strata;
  json sph = json::array();
  for (const auto& m : t.sphericity) sph.push_back(p_fields(json{{"effect", m.effect}, {"mauchly_W", num(m.W)}}, m.p));
  j["sphericity"] = sph;
  j["notes"] = t.notes;
  return j;
}

json to_json(const Descriptives& d) {
  json cells = json::array();
  for (const auto& c : d.cells) {
    json x;
    for (size_t k = 0; k < d.factors.size(); ++k) x[d.factors[k]] = c.levels[k];
    x["n"] = c.n;
    x["mean"] = num(c.mean);
    x["sd"] = num(c.sd);
    x["se"] = num(c.se);
    x["ci95_low"] = num(c.ci_low);
    x["ci95_high"] = num(c.ci_high);
    x["median"] = num(c.median);
    cells.push_back(x);
  }
  return json{{"factors", d.factors}, {"cells", cells}};
}

json to_json(const std::vector<SimpleEffect>& effects) {
  json a = json::array();
  for (const auto& e : effects)
    a.push_back(p_fields(json{{"factor", e.factor},
                              {"contrast", e.level_1 + " - " + e.level_2},
                              {e.within_factor, e.within_level},
                              {"mean_difference", num(e.test.mean_difference)},
                              {"t", num(e.test.t)},
                              {"df", num(e.test.df)},
                              {"p_holm", num(e.p_holm)},
                              {"hedges_g", num(e.test.effect.g)},
                              {"hedges_g_ci95", {num(e.test.effect.ci_low), num(e.test.effect.ci_high)}}},
                         e.test.p));
  return a;
}

json to_json(const std::vector<ArmTaskRow>& rows) {
  json a = json::array();
  for (const auto& r : rows)
    a.push_back(p_fields(json{{"task", r.task},
                              {r.arm_1, {{"mean", num(r.summary_1.mean)}, {"sd", num(r.summary_1.sd)}, {"n", r.summary_1.n}}},
                              {r.arm_2, {{"mean", num(r.summary_2.mean)}, {"sd", num(r.summary_2.sd)}, {"n", r.summary_2.n}}},
                              {"improvement_percent", num(r.improvement_percent)}},
                         r.p));
  return a;
}

void write_table(std::ostream& os, const TextTable& t, Format format) {
  const size_t nc = t.header.size();
  auto is_num = [&](size_t c) { return c < t.numeric.size() && t.numeric[c]; };
  switch (format) {
    case Format::text: {
      std::vector<size_t> w(nc, 0);
      for (size_t c = 0; c < nc; ++c) w[c] = t.header[c].size();
      for (const auto& r : t.rows)
        for (size_t c = 0; c < nc; ++c) w[c] = std::max(w[c], r[c].size());
      auto line = [&](const std::vector<std::string>& r) {
        std::string s;
        for (size_t c = 0; c < nc; ++c) {
          const std::string pad(w[c] - r[c].size(), ' ');
          s += c ? "  " : "";
          s += is_num(c) ? pad + r[c] : r[c] + pad;
        }
        while (!s.empty() && s.back() == ' ') s.pop_back();
        os << s << '\n';
      };
      if (!t.caption.empty()) os << t.caption << '\n';
      line(t.header);
      size_t total = 0;
      for (size_t c = 0; c < nc; ++c) total += w[c] + (c ? 2 : 0);
      os << std::string(total, '-') << '\n';
      for (const auto& r : t.rows) line(r);
      break;
    }
    case Format::csv: {
      auto line = [&](const std::vector<std::string>& r) {
        for (size_t c = 0; c < nc; ++c) os << (c ? "," : "") << csv_escape(r[c]);
        os << '\n';
      };
      line(t.header);
      for (const auto& r : t.rows) line(r);
      break;
    }
    case Format::markdown: {
      if (!t.caption.empty()) os << "**" << md_escape(t.caption) << "**\n\n";
      os << '|';
      for (const auto& h : t.header) os << ' ' << md_escape(h) << " |";
      os << "\n|";
      for (size_t c = 0; c < nc; ++c) os << (is_num(c) ? " ---: |" : " --- |");
      os << '\n';
      for (const auto& r : t.rows) {
        os << '|';
        for (const auto& x : r) os << ' ' << md_escape(x) << " |";
        os << '\n';
      }
      break;
    }
    case Format::latex: {
      os << "\\begin{table}[ht]\n\\centering\n";
      if (!t.caption.empty()) os << "\\caption{" << latex_escape(t.caption) << "}\n";
      os << "\\begin{tabular}{";
      for (size_t c = 0; c < nc; ++c) os << (is_num(c) ? 'r' : 'l');
      os << "}\n\\toprule\n";
      for (size_t c = 0; c < nc; ++c) os << (c ? " & " : "") << latex_escape(t.header[c]);
      os << " \\\\\n\\midrule\n";
      for (const auto& r : t.rows) {
        for (size_t c = 0; c < nc; ++c) os << (c ? " & " : "") << latex_escape(r[c]);
        os << " \\\\\n";
      }
      os << "\\bottomrule\n\\end{tabular}\n\\end{table}\n";
      break;
    }
    case Format::json: {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& r : t.rows) {
        nlohmann::json o;
        for (size_t c = 0; c < nc; ++c) o[t.header[c]] = r[c];
        a.push_back(o);
      }
      os << a.dump(2) << '\n';
      break;
    }
  }
}

void write_anova(std::ostream& os, const AnovaTable& t, Format format) {
  if (format == Format::json) {
    os << to_json(t).dump(2) << '\n';
    return;
  }
  TextTable tt;
  const std::string design = t.design == "mixed" ? "Mixed ANOVA" : t.design == "within" ? "Repeated-measures ANOVA" : "ANOVA";
  tt.caption = design + " of " + t.dv + " (Type " + std::string(t.ss_type == SsType::type1 ? "I" : t.ss_type == SsType::type2 ? "II" : "III") +
               " sums of squares, " + std::to_string(t.n_subjects) + " subjects)";
  tt.header = {"Effect", "df1", "df2", "SS", "MS", "F", "p", "partial eta^2", "ges", "Error term"};
  tt.numeric = {false, true, true, true, true, true, true, true, true, false};
  for (const auto& e : t.effects)
    tt.rows.push_back({e.name, df_text(e.df1), df_text(e.df2), fmt(e.ss, "%.6g"), fmt(e.ms, "%.6g"),
                       fmt(e.F, "%.4g"), p_cell(e.p), fmt(e.partial_eta_sq, "%.4f"), fmt(e.ges, "%.4f"), e.error_term});
  for (const auto& s : t.strata)
    tt.rows.push_back({"Error: " + s.name, df_text(s.df), "", fmt(s.ss, "%.6g"), fmt(s.ms, "%.6g"), "", "", "", "", ""});
  write_table(os, tt, format);
  if (format == Format::csv) return;
  const bool any_corr = std::any_of(t.effects.begin(), t.effects.end(), [](const Effect& e) { return e.greenhouse_geisser.has_value(); });
  if (any_corr) {
    TextTable ct;
    ct.caption = "Sphericity corrections";
    ct.header = {"Effect", "GG epsilon", "p (GG)", "HF epsilon", "p (HF)"};
    ct.numeric = {false, true, true, true, true};
    for (const auto& e : t.effects)
      if (e.greenhouse_geisser)
        ct.rows.push_back({e.name, fmt(e.greenhouse_geisser->epsilon, "%.4f"), p_cell(e.greenhouse_geisser->p),
                           fmt(e.huynh_feldt->epsilon, "%.4f"), p_cell(e.huynh_feldt->p)});
    os << '\n';
    write_table(os, ct, format);
    if (!t.sphericity.empty()) os << '\n';
    for (const auto& m : t.sphericity)
      os << "Mauchly's test for " << m.effect << ": W = " << fmt(m.W, "%.4f") << ", p = " << p_cell(m.p) << '\n';
  }
  if (format == Format::latex) return;
  os << '\n';
  for (const auto& e : t.effects) os << e.name << ": " << apa_sentence(e) << '\n';
  for (const auto& x : t.excluded) os << "excluded subject " << x.subject << ": " << x.reason << '\n';
  for (const auto& n : t.notes) os << "note: " << n << '\n';
  if (!t.observed.empty()) {
    std::string names;
    for (const auto& o : t.observed) names += (names.empty() ? "" : ", ") + o;
    os << "note: generalized eta squared treats " << names << " as observed (measured, not manipulated)\n";
  }
  for (const auto& e : t.effects) {
    if (e.p.kind == PValue::Kind::underflow) os << "note: p of " << e.name << " is below 1e-300 (underflow), not 0\n";
    if (e.p.kind == PValue::Kind::exact_zero) os << "note: " << e.name << " has zero error variance: F is infinite and p is 0\n";
    if (e.p.kind == PValue::Kind::undefined) os << "note: " << e.name << " has zero effect and zero error variance: F is undefined\n";
  }
}

void write_descriptives(std::ostream& os, const Descriptives& d, Format format) {
  if (format == Format::json) {
    os << to_json(d).dump(2) << '\n';
    return;
  }
  TextTable t;
  t.caption = "Descriptives";
  t.header = d.factors;
  for (const char* h : {"n", "mean", "SD", "SE", "95% CI low", "95% CI high", "median"}) t.header.push_back(h);
  t.numeric.assign(d.factors.size(), false);
  t.numeric.resize(t.header.size(), true);
  for (const auto& c : d.cells) {
    std::vector<std::string> r = c.levels;
    for (const std::string& v : {std::to_string(c.n), fmt(c.mean, "%.6g"), fmt(c.sd, "%.4g"), fmt(c.se, "%.4g"),
                                 fmt(c.ci_low, "%.6g"), fmt(c.ci_high, "%.6g"), fmt(c.median, "%.6g")})
      r.push_back(v);
    t.rows.push_back(std::move(r));
  }
  write_table(os, t, format);
}

void write_simple_effects(std::ostream& os, const std::vector<SimpleEffect>& effects, Format format) {
  if (format == Format::json) {
    os << to_json(effects).dump(2) << '\n';
    return;
  }
  TextTable t;
  t.caption = "Simple effects (Welch t, Holm-corrected)";
  t.header = {"within", "contrast", "difference", "t", "df", "p", "p (Holm)", "Hedges g", "g 95% CI"};
  t.numeric = {false, false, true, true, true, true, true, true, false};
  for (const auto& e : effects)
    t.rows.push_back({e.within_factor + "=" + e.within_level, e.factor + ": " + e.level_1 + " - " + e.level_2,
                      fmt(e.test.mean_difference, "%.4g"), fmt(e.test.t, "%.3f"), fmt(e.test.df, "%.1f"), p_cell(e.test.p),
                      fmt(e.p_holm, "%.4g"), fmt(e.test.effect.g, "%.3f"),
                      "[" + fmt(e.test.effect.ci_low, "%.3f") + ", " + fmt(e.test.effect.ci_high, "%.3f") + "]"});
  write_table(os, t, format);
}

void write_arm_task_table(std::ostream& os, const std::vector<ArmTaskRow>& rows, const std::string& dv, Format format) {
  if (format == Format::json) {
    os << to_json(rows).dump(2) << '\n';
    return;
  }
  if (rows.empty()) return;
  TextTable t;
  t.caption = "Comparison of " + dv + " (mean ± SD)";
  t.header = {"Task", rows[0].arm_1, rows[0].arm_2, "Δ improvement %", "p"};
  t.numeric = {false, true, true, true, true};
  for (const auto& r : rows)
    t.rows.push_back({r.task, fmt(r.summary_1.mean, "%.1f") + " ± " + fmt(r.summary_1.sd, "%.1f"),
                      fmt(r.summary_2.mean, "%.1f") + " ± " + fmt(r.summary_2.sd, "%.1f"),
                      fmt(r.improvement_percent, "%.1f") + "%", p_cell(r.p)});
  write_table(os, t, format);
}

}  // namespace heritage::analysis
