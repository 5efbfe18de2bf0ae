// One-way ANOVA on groups of doubles with a choice of summation algorithm,
// the accuracy knob of the NIST StRD benchmark: naive sums of squares, two
// passes, two passes on data shifted by its first value, each with
// compensated sums. Exact-decimal input is the two-pass algorithm on a
// dataset centred by centre_exactly(). Certified NIST values are in FACTS.md.
#pragma once

#include <span>
#include <vector>

#include "analysis/distributions.hpp"

namespace heritage::analysis {

enum class SumAlgorithm {
  naive,             // sum(y^2) - sum(y)^2 / n: the textbook formula that cancels
  two_pass,          // mean first, then squared deviations
  shifted_two_pass,  // two passes on y - y[0]
};

struct OneWayResult {
  double df_between = 0.0, df_within = 0.0;
  double ss_between = 0.0, ss_within = 0.0;
  double ms_between = 0.0, ms_within = 0.0;
  double F = 0.0;
  PValue p;
  double r_squared = 0.0;
  double residual_sd = 0.0;
};

// values[i] belongs to group groups[i] (0-based, every group non-empty).
OneWayResult oneway_anova(std::span<const double> values, std::span<const std::uint32_t> groups, size_t n_groups,
                          SumAlgorithm algorithm);

}  // namespace heritage::analysis
