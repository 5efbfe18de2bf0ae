// Descriptive statistics and follow-up tests: per-cell n, mean, SD, SE,
// Student-t 95 % CI and median; Welch's t-test; Hedges' g with a 95 % CI;
// Holm's step-down correction; the Brown-Forsythe (median-centred Levene)
// test; simple effects of the first between factor within each level of the
// within factor; and the seed paper's Table 1/2 layout. Cells are formed from
// per-subject means when the dataset names a subject (as afex aggregates).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "analysis/dataset.hpp"
#include "analysis/distributions.hpp"
#include "common/result.hpp"

namespace heritage::analysis {

struct CellSummary {
  std::vector<std::string> levels;  // one level per factor, between factors first, then the within factor
  size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;       // NaN when n < 2
  double se = 0.0;       // NaN when n < 2
  double ci_low = 0.0;   // 95 % Student t; NaN when n < 2
  double ci_high = 0.0;
  double median = 0.0;
};

struct Descriptives {
  std::vector<std::string> factors;  // names, in the order of CellSummary::levels
  std::vector<CellSummary> cells;    // non-empty cells only
};

// The data of each cell (per-subject means where a subject is given); the
// values are the dataset's (centred) values plus its offset.
struct CellData {
  std::vector<std::string> factors;
  std::vector<std::vector<std::string>> levels;  // per cell
  std::vector<std::vector<double>> values;       // per cell
};
CellData cell_data(const Dataset& data);

Descriptives describe(const CellData& cells);
CellSummary summarize(std::vector<double> values);

struct HedgesG {
  double g = 0.0;
  double ci_low = 0.0;   // 95 %, normal approximation of Hedges & Olkin (1985)
  double ci_high = 0.0;
};
HedgesG hedges_g(double n1, double mean1, double sd1, double n2, double mean2, double sd2);

struct TTest {
  double mean_difference = 0.0;  // group 1 - group 2
  double t = 0.0;
  double df = 0.0;
  PValue p;
  HedgesG effect;
};
TTest welch_t_test(double n1, double mean1, double sd1, double n2, double mean2, double sd2);
TTest student_t_test(double n1, double mean1, double sd1, double n2, double mean2, double sd2);

// Holm-adjusted p-values, in the input order.
std::vector<double> holm(std::span<const double> p);
// Bonferroni-adjusted p-values (m p, capped at 1), in the input order.
std::vector<double> bonferroni(std::span<const double> p);
// Benjamini-Hochberg (false discovery rate) adjusted p-values, in the input
// order, as R's p.adjust(p, "BH").
std::vector<double> benjamini_hochberg(std::span<const double> p);

struct BrownForsythe {
  double F = 0.0;
  double df1 = 0.0;
  double df2 = 0.0;
  PValue p;
};
// groups: values of each group (every group with at least one value).
BrownForsythe brown_forsythe(const std::vector<std::vector<double>>& groups);

struct SimpleEffect {
  std::string factor;         // e.g. mode
  std::string level_1, level_2;
  std::string within_factor;  // e.g. material
  std::string within_level;   // e.g. embroidery
  TTest test;
  double p_holm = 1.0;
};
// Welch tests of the first between factor (exactly two levels) within each
// level of the within factor (or the second between factor), Holm-corrected.
// cells: describe(cell_data(data)) when the caller has it already.
common::Result<std::vector<SimpleEffect>> simple_effects(const Dataset& data, const Descriptives* cells = nullptr);

// One row of the seed's Table 1/2: mean +- SD per arm within a task, the
// improvement of arm 2 over arm 1 in %, and the Welch p of the difference.
struct ArmTaskRow {
  std::string task;
  std::string arm_1, arm_2;
  CellSummary summary_1, summary_2;
  double improvement_percent = 0.0;  // (mean_1 - mean_2) / mean_1 * 100
  PValue p;
};
common::Result<std::vector<ArmTaskRow>> arm_task_table(const Dataset& data, const Descriptives* cells = nullptr);

}  // namespace heritage::analysis
