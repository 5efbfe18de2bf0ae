#include "analysis/r_script.hpp"

namespace heritage::analysis {

std::string r_string_literal(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

namespace {

std::string q(const std::string& s) { return r_string_literal(s); }
std::string r_vector(const std::vector<std::string>& v) {
  std::string s = "c(";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + q(v[i]);
  return s + ")";
}

// `name` as an R formula term.
std::string term(const std::string& s) { return "`" + s + "`"; }

}  // namespace

void write_r_script(std::ostream& os, const RScriptSpec& spec) {
  const int type = static_cast<int>(spec.ss_type);
  os << "# Reproduces the Heritage ANOVA of " << spec.dv << " with afex and car.\n"
     << "# Run: Rscript analysis.R   (needs install.packages(c(\"afex\", \"car\")))\n"
     << "suppressPackageStartupMessages({ library(afex); library(car) })\n"
     << "options(contrasts = c(\"contr.sum\", \"contr.poly\"))  # Type III as SPSS SSTYPE(3)\n"
     << "d <- read.csv(" << q(spec.csv_path) << ", na.strings = c(\"\", \"NA\"), check.names = FALSE)\n";
  if (spec.filter_column && spec.filter_value)
    os << "d <- d[d[[" << q(*spec.filter_column) << "]] == " << q(*spec.filter_value) << ", ]\n";
  std::vector<std::string> factors = spec.between;
  factors.insert(factors.end(), spec.within.begin(), spec.within.end());
  if (spec.subject) factors.push_back(*spec.subject);
  for (const auto& f : factors) os << "d[[" << q(f) << "]] <- factor(d[[" << q(f) << "]])\n";
  os << "d <- d[!is.na(d[[" << q(spec.dv) << "]]), ]\n";
  std::string id = spec.subject ? *spec.subject : ".row";
  if (!spec.subject) os << "d$.row <- factor(seq_len(nrow(d)))\n";
  os << "\n# afex: each effect against its own error stratum; subjects missing a within level are excluded.\n"
     << "fit <- aov_ez(id = " << q(id) << ", dv = " << q(spec.dv) << ", data = d";
  if (!spec.between.empty()) os << ", between = " << r_vector(spec.between);
  if (spec.within.size() == 1) os << ", within = " << q(spec.within[0]);
  else if (!spec.within.empty()) os << ", within = " << r_vector(spec.within);
  const std::string observed = spec.observed.empty() ? "" : ", observed = " + r_vector(spec.observed);
  os << ", type = " << (type == 1 ? 2 : type) << ", fun_aggregate = mean" << observed << ",\n"
     << "              anova_table = list(es = c(\"pes\", \"ges\"), correction = \"none\"))\n"
     << "print(nice(fit, es = c(\"pes\", \"ges\"), correction = \"none\", sig_symbols = rep(\"\", 4)" << observed << "))\n"
     << "print(anova(fit, es = c(\"pes\", \"ges\"), correction = \"none\"" << observed << "), digits = 10)\n";
  if (!spec.within.empty()) os << "print(summary(fit))  # Mauchly's test and Greenhouse-Geisser / Huynh-Feldt corrections\n";
  if (spec.within.empty() && !spec.between.empty()) {
    std::string rhs;
    for (size_t i = 0; i < spec.between.size(); ++i) rhs += (i ? " * " : "") + term(spec.between[i]);
    os << "\n# car / base R on the subject-level data (one row per subject).\n"
       << "agg <- aggregate(d[[" << q(spec.dv) << "]], by = d[" << r_vector(factors) << "], FUN = mean)\n"
       << "names(agg)[ncol(agg)] <- " << q(spec.dv) << "\n"
       << "m <- lm(" << term(spec.dv) << " ~ " << rhs << ", data = agg)\n";
    if (type == 1) os << "print(anova(m), digits = 10)  # Type I (sequential)\n";
    else os << "print(car::Anova(m, type = " << type << "), digits = 10)\n";
  }
  if (spec.between.size() == 1 && spec.within.size() == 1) {
    os << "\n# Simple effects of " << spec.between[0] << " within each level of " << spec.within[0]
       << " (Welch t, Holm-corrected), on subject means.\n"
       << "agg <- aggregate(d[[" << q(spec.dv) << "]], by = d[" << r_vector(factors) << "], FUN = mean)\n"
       << "names(agg)[ncol(agg)] <- " << q(spec.dv) << "\n"
       << "lv <- levels(agg[[" << q(spec.within[0]) << "]])\n"
       << "p <- sapply(lv, function(l) t.test(as.formula(paste0(\"`\", " << q(spec.dv) << ", \"` ~ `\", "
       << q(spec.between[0]) << ", \"`\")), data = agg[agg[[" << q(spec.within[0]) << "]] == l, ])$p.value)\n"
       << "print(data.frame(level = lv, p = p, p_holm = p.adjust(p, \"holm\")))\n";
  }
}

}  // namespace heritage::analysis
