#include "analysis/models/glmm_frame.hpp"

#include <cmath>
#include <algorithm>
#include <cctype>

namespace heritage::analysis::models {

common::Result<GlmmFrame> glmm_frame(std::string_view text, const CsvTable& table,
                                     const std::vector<std::string>& as_factor, bool binomial) {
  const std::string all(text);
  const size_t tilde = all.find('~');
  std::string lhs = tilde == std::string::npos ? "" : all.substr(0, tilde);
  std::string successes, failures, trials;  // failures, or trials for cbind(s, n - s)
  if (lhs.find("cbind") != std::string::npos) {
    // cbind ( s , f ) or cbind ( s , n - s ), spaces anywhere between the tokens.
    std::string compact;
    for (char c : lhs)
      if (!std::isspace(static_cast<unsigned char>(c))) compact += c;
    auto is_name = [](const std::string& t) {
      if (t.empty() || std::isdigit(static_cast<unsigned char>(t[0]))) return false;
      return std::all_of(t.begin(), t.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_'; });
    };
    const size_t comma = compact.find(',');
    const bool shape = compact.rfind("cbind(", 0) == 0 && compact.back() == ')' && comma != std::string::npos;
    const std::string first = shape ? compact.substr(6, comma - 6) : "";
    const std::string second = shape ? compact.substr(comma + 1, compact.size() - comma - 2) : "";
    const size_t minus = second.find('-');
    successes = first;
    if (minus == std::string::npos) {
      failures = second;
    } else {
      trials = second.substr(0, minus);
      const std::string sub = second.substr(minus + 1);
      if (sub != successes && is_name(sub))
        return common::bad_input("--formula", "", "in cbind(" + successes + ", " + trials + " - " + sub +
                                                      ") the subtracted column must be " + successes);
      if (sub != successes) trials.clear();
    }
    if (!is_name(successes) || !(is_name(failures) || is_name(trials)))
      return common::bad_input("--formula", "",
                               "expected cbind(successes, failures) or cbind(successes, n - successes) before '~', got '" + lhs + "'");
    if (!binomial) return common::bad_input("--formula", "", "cbind() on the response needs --family binomial");
  }
  GlmmFrame g;
  auto formula = parse_formula(successes.empty() ? all : successes + " " + all.substr(tilde));
  if (!formula) return formula.error();
  g.formula = *formula;
  g.lme4_formula = formula->lme4_text();
  std::vector<std::string> vars = formula->variables();
  const std::string extra = trials.empty() ? failures : trials;
  if (!extra.empty()) {
    const std::string cb = trials.empty() ? "cbind(" + successes + ", " + failures + ")"
                                          : "cbind(" + successes + ", " + trials + " - " + successes + ")";
    g.lme4_formula = cb + g.lme4_formula.substr(g.lme4_formula.find(" ~ "));
    vars.push_back(extra);
  }
  auto data = data_frame_from_csv(table, vars, as_factor);
  if (!data) return data.error();
  g.data = std::move(*data);
  auto frame = build_model_frame(g.formula, g.data);
  if (!frame) return frame.error();
  g.frame = std::move(*frame);
  if (extra.empty()) return g;
  const DataColumn* col = g.data.find(extra);
  if (col == nullptr || col->is_factor)
    return common::bad_input(g.data.source, extra, "the column '" + extra + "' in cbind() must be numeric counts");
  g.weights.resize(g.frame.rows.size());
  for (size_t i = 0; i < g.frame.rows.size(); ++i) {
    const size_t row = g.frame.rows[i];
    const double s = g.frame.y(static_cast<Eigen::Index>(i)), v = col->values[row];
    const double f = trials.empty() ? v : v - s;
    const std::string line = row < g.data.lines.size() ? " on line " + std::to_string(g.data.lines[row]) : "";
    if (std::isnan(v)) return common::bad_input(g.data.source, extra, "a missing count" + line);
    if (s < 0 || f < 0)
      return common::bad_input(g.data.source, extra, "negative successes or failures" + line);
    g.weights[i] = s + f;
    g.frame.y(static_cast<Eigen::Index>(i)) = s + f > 0 ? s / (s + f) : 0.0;
  }
  return g;
}

}  // namespace heritage::analysis::models
