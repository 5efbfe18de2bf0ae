// Rank tests of two independent samples for ordinal data (a 7-point rating):
// the Brunner-Munzel test (Brunner & Munzel 2000; as lawstat's and R
// brunnermunzel's brunner.munzel.test: midranks, t approximation with
// Satterthwaite df), which does not assume equal variances or shapes.
#pragma once

#include <span>

#include "analysis/distributions.hpp"

namespace heritage::analysis {

struct RankTest {
  const char* name = "Brunner-Munzel";
  double statistic = 0.0;  // W: positive when the second sample tends to be larger; NaN when undefined
  double df = 0.0;
  double estimate = 0.0;   // P(X < Y) + P(X = Y) / 2, X from the first sample, Y from the second
  PValue p;                // undefined when the statistic is (both samples without rank variance)
};

// Needs at least two values per sample; otherwise every field is undefined.
RankTest brunner_munzel(std::span<const double> x, std::span<const double> y);

}  // namespace heritage::analysis
