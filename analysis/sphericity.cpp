#include "analysis/sphericity.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace heritage::analysis {

std::optional<SphericityTest> sphericity_test(const std::vector<std::vector<double>>& error_ssp, double error_df,
                                              size_t within_cells) {
  const size_t p = error_ssp.size();
  if (p < 2 || error_df < static_cast<double>(p)) return std::nullopt;
  Eigen::MatrixXd E(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p));
  for (size_t i = 0; i < p; ++i)
    for (size_t j = 0; j < p; ++j) E(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = error_ssp[i][j];
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(E, Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success) return std::nullopt;
  const Eigen::VectorXd& lambda = solver.eigenvalues();  // ascending
  const double largest = lambda(lambda.size() - 1);
  if (!(largest > 0.0) || !(lambda(0) > std::sqrt(std::numeric_limits<double>::epsilon()) * largest))
    return std::nullopt;

  const double pd = static_cast<double>(p);
  double sum = 0.0, sum_sq = 0.0, sum_log = 0.0;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    sum += lambda(i);
    sum_sq += lambda(i) * lambda(i);
    sum_log += std::log(lambda(i));
  }
  SphericityTest t;
  t.gg_epsilon = (sum / pd) * (sum / pd) / (sum_sq / pd);
  t.hf_epsilon_uncapped = ((error_df + 1.0) * pd * t.gg_epsilon - 2.0) / (pd * (error_df - pd * t.gg_epsilon));
  t.hf_epsilon = t.hf_epsilon_uncapped > 0.0 ? std::min(1.0, t.hf_epsilon_uncapped)
                                             : std::numeric_limits<double>::quiet_NaN();

  // Mauchly (car): logW = log det - p log(trace / p); chi-squared with the
  // second-order term w2, whose "3 p" is car's nrow(P), the within cells.
  const double log_w = sum_log - pd * std::log(sum / pd);
  t.mauchly_W = std::exp(log_w);
  const double n = error_df;
  const double cells = static_cast<double>(within_cells);
  const double rho = 1.0 - (2.0 * pd * pd + pd + 2.0) / (6.0 * pd * n);
  const double w2 = (pd + 2.0) * (pd - 1.0) * (pd - 2.0) * (2.0 * pd * pd * pd + 6.0 * pd * pd + 3.0 * cells + 2.0) /
                    (288.0 * (n * pd * rho) * (n * pd * rho));
  const double z = -n * rho * log_w;
  const double f = pd * (pd + 1.0) / 2.0 - 1.0;
  const PValue p1 = chi_squared_upper(z, f);
  const PValue p2 = chi_squared_upper(z, f + 4.0);
  if (p1.kind != PValue::Kind::value) {
    t.mauchly_p = p1;
  } else {
    const double p2v = p2.kind == PValue::Kind::value ? p2.p : 0.0;
    t.mauchly_p = PValue{std::clamp(p1.p + w2 * (p2v - p1.p), 0.0, 1.0), PValue::Kind::value};
    if (t.mauchly_p.p < kSmallestReportedP) t.mauchly_p = PValue{kSmallestReportedP, PValue::Kind::underflow};
  }
  return t;
}

}  // namespace heritage::analysis
