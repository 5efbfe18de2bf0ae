// Everything one analysis of one dependent variable produces: the ANOVA of
// its design, the cell descriptives, and for a two-level first between
// factor the seed's arm x task table and the simple effects (Welch t and
// Hedges' g per within level), the Brown-Forsythe test of equal variances,
// and for a between-only design with two levels the Welch t-test. Used by
// `heritage anova` (a CSV) and by the study's analyses (study/dataset).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "analysis/anova.hpp"
#include "analysis/descriptives.hpp"
#include "analysis/report.hpp"

namespace heritage::analysis {

struct TwoGroupTest {
  std::string factor, level_1, level_2;  // the difference is level_1 - level_2
  TTest test;
};

struct AnalysisOutput {
  AnovaTable anova;
  std::string input;        // exact_decimal | double
  std::string offset_text;  // the decimal offset removed before rounding (exact input)
  Descriptives descriptives;
  std::optional<std::vector<ArmTaskRow>> arm_table;
  std::optional<std::vector<SimpleEffect>> simple;
  std::optional<BrownForsythe> levene;
  std::optional<TwoGroupTest> welch;  // between-only design, one factor with two levels
};

// Bad input as factorial_anova reports it.
common::Result<AnalysisOutput> analyse(const Dataset& data, const AnovaOptions& options);

// Descriptives with every location and spread multiplied by `scale`
// (NASA-TLX on the seed's 0-10 from 0-100: 0.1).
Descriptives rescaled(Descriptives d, double scale);

nlohmann::json to_json(const TwoGroupTest& w);
nlohmann::json to_json(const AnalysisOutput& a);
void write_output(std::ostream& os, const AnalysisOutput& a, Format format);

}  // namespace heritage::analysis
