// Sphericity of one within term, from its error SSP matrix on orthonormal
// contrasts, as car's summary.Anova.mlm computes it: Mauchly's W and its p
// (with car's w2 term), the Greenhouse-Geisser epsilon from the eigenvalues
// and the Huynh-Feldt epsilon ((dfe+1) p GG - 2) / (p (dfe - p GG)),
// reported uncapped and used capped at 1. The eigenvalues come from Eigen's
// symmetric solver; a matrix whose smallest eigenvalue is below sqrt(eps)
// times its largest is singular (car uses sqrt(eps) absolute on its own
// scaling) and has no test.
#pragma once

#include <optional>
#include <vector>

#include "analysis/distributions.hpp"

namespace heritage::analysis {

struct SphericityTest {
  double mauchly_W = 1.0;
  PValue mauchly_p;
  double gg_epsilon = 1.0;
  double hf_epsilon_uncapped = 1.0;
  double hf_epsilon = 1.0;  // min(1, uncapped); NaN when the uncapped value is not positive
};

// error_ssp: p x p (p >= 2), error_df: the between-subjects residual df,
// within_cells: the number of within cells (car's nrow(P), used in w2).
// nullopt when the matrix is singular or error_df < p.
std::optional<SphericityTest> sphericity_test(const std::vector<std::vector<double>>& error_ssp, double error_df,
                                              size_t within_cells);

}  // namespace heritage::analysis
