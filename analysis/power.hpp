// Power and sample size from the noncentral F distribution (Boost.Math), with
// the conventions of G*Power: effect size f (Cohen), noncentrality
// lambda = f^2 N. Two designs: "ANOVA: fixed effects, special, main effects
// and interactions" (a between effect with df1 numerator df in a design with
// `groups` cells) and "repeated measures, within-between interaction".
#pragma once

#include <cstddef>
#include <variant>

#include "common/result.hpp"

namespace heritage::analysis {

struct BetweenDesign {
  double df1 = 1.0;      // numerator df of the tested effect
  size_t groups = 2;     // number of cells of the design
};

struct WithinBetweenDesign {
  size_t groups = 2;        // k, between-subjects groups
  size_t measurements = 2;  // m, levels of the within factor
  double correlation = 0.5; // rho among the repeated measures
  double epsilon = 1.0;     // nonsphericity correction
};

using PowerDesign = std::variant<BetweenDesign, WithinBetweenDesign>;

struct PowerResult {
  double power = 0.0;
  double lambda = 0.0;
  double df1 = 0.0;
  double df2 = 0.0;
  double critical_F = 0.0;
  size_t total_n = 0;
};

// Power at total sample size n. Bad input: f <= 0, alpha outside (0, 1),
// or n too small for a positive error df.
common::Result<PowerResult> power_at(const PowerDesign& design, double f, double alpha, size_t n);

// The smallest total N with power >= target (N is a multiple of the number of
// groups, so that the cells are equal, as G*Power reports it).
common::Result<PowerResult> sample_size_for(const PowerDesign& design, double f, double alpha, double target_power);

}  // namespace heritage::analysis
