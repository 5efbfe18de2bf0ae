#include "analysis/measure_analysis.hpp"

#include <cmath>

namespace heritage::analysis {


common::Result<AnalysisOutput> analyse(const Dataset& data, const AnovaOptions& options) {
  auto table = factorial_anova(data, options);
  if (!table) return table.error();
  AnalysisOutput out;
  out.anova = std::move(*table);
  out.input = data.input == NumericInput::exact_decimal ? "exact_decimal" : "double";
  out.offset_text = data.dv_offset_text;
  const CellData cells = cell_data(data);
  out.descriptives = describe(cells);
  const bool two_level_arm = !data.between.empty() && data.between[0].levels.size() == 2;
  if (two_level_arm && (!data.within.empty() || data.between.size() == 2)) {
    auto rows = arm_task_table(data, &out.descriptives);
    if (rows) out.arm_table = std::move(*rows);
    auto se = simple_effects(data, &out.descriptives);
    if (se) out.simple = std::move(*se);
  }
  if (two_level_arm && data.within.empty() && data.between.size() == 1 && out.descriptives.cells.size() == 2) {
    const CellSummary& a = out.descriptives.cells[0];
    const CellSummary& b = out.descriptives.cells[1];
    out.welch = TwoGroupTest{data.between[0].name, a.levels[0], b.levels[0],
                             welch_t_test(static_cast<double>(a.n), a.mean, a.sd, static_cast<double>(b.n), b.mean, b.sd)};
  }
  if (cells.values.size() >= 2) {
    bool all_two = true;
    for (const auto& v : cells.values) all_two = all_two && v.size() >= 2;
    if (all_two) out.levene = brown_forsythe(cells.values);
  }
  return out;
}

Descriptives rescaled(Descriptives d, double scale) {
  for (auto& c : d.cells)
    for (double* v : {&c.mean, &c.sd, &c.se, &c.ci_low, &c.ci_high, &c.median}) *v *= scale;
  return d;
}

nlohmann::json to_json(const TwoGroupTest& w) {
  nlohmann::json j{{"factor", w.factor},
                   {"groups", {w.level_1, w.level_2}},
                   {"mean_difference", json_number(w.test.mean_difference)},
                   {"t", json_number(w.test.t)},
                   {"df", json_number(w.test.df)},
                   {"p", to_json(w.test.p)},
                   {"hedges_g", json_number(w.test.effect.g)},
                   {"hedges_g_ci95", {json_number(w.test.effect.ci_low), json_number(w.test.effect.ci_high)}}};
  return j;
}

nlohmann::json to_json(const AnalysisOutput& a) {
  nlohmann::json j = analysis::to_json(a.anova);
  j["input"] = {{"numbers", a.input}, {"dv_offset", a.offset_text}};
  j["descriptives"] = analysis::to_json(a.descriptives);
  if (a.arm_table) j["arm_task_table"] = analysis::to_json(*a.arm_table);
  if (a.simple) j["simple_effects"] = analysis::to_json(*a.simple);
  if (a.levene) {
    nlohmann::json l{{"F", json_number(a.levene->F)}, {"df1", json_number(a.levene->df1)}, {"df2", json_number(a.levene->df2)}};
    l["p"] = analysis::to_json(a.levene->p);
    j["brown_forsythe"] = l;
  }
  if (a.welch) j["welch"] = to_json(*a.welch);
  return j;
}

void write_output(std::ostream& os, const AnalysisOutput& a, Format format) {
  if (format == Format::json) {
    os << to_json(a).dump(2) << '\n';
    return;
  }
  write_anova(os, a.anova, format);
  if (format == Format::csv) return;  // one table per CSV stream
  os << '\n';
  write_descriptives(os, a.descriptives, format);
  if (a.arm_table && !a.arm_table->empty()) {
    os << '\n';
    write_arm_task_table(os, *a.arm_table, a.anova.dv, format);
  }
  if (a.simple && !a.simple->empty()) {
    os << '\n';
    write_simple_effects(os, *a.simple, format);
  }
  if (a.welch) {
    const TTest& t = a.welch->test;
    os << "\nWelch t-test " << a.welch->factor << ": " << a.welch->level_1 << " - " << a.welch->level_2 << " = "
       << number_text(t.mean_difference, "%.4g") << ", t(" << number_text(t.df, "%.1f") << ") = " << number_text(t.t, "%.3f")
       << ", p = " << t.p.text() << ", Hedges' g = " << number_text(t.effect.g, "%.3f") << " [" << number_text(t.effect.ci_low, "%.3f")
       << ", " << number_text(t.effect.ci_high, "%.3f") << "]\n";
  }
  if (a.levene && format != Format::latex)
    os << "\nBrown-Forsythe test of equal variances: F(" << number_text(a.levene->df1, "%g") << ", "
       << number_text(a.levene->df2, "%g") << ") = " << number_text(a.levene->F, "%.4g") << ", p = " << a.levene->p.text() << '\n';
}

}  // namespace heritage::analysis
