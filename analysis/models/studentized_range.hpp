// The studentized range distribution's upper tail, for Tukey-adjusted
// pairwise comparisons (emmeans' adjust = "tukey"): P(Q > q) with Q the range
// of k standard normal means divided by an independent chi/sqrt(df) scale.
// The algorithm is Copenhaver and Holland's (1988, AS 190 revised), the one
// R's ptukey uses: Gauss-Legendre quadrature over the range's density and
// over the chi distribution of the scale.
#pragma once

namespace heritage::analysis::models {

// P(Q > q) for k means (k >= 2) and df >= 2 (df may be +inf).
double studentized_range_upper(double q, double k, double df);

}  // namespace heritage::analysis::models
