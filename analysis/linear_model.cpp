#include "analysis/linear_model.hpp"

#include <cmath>

#include "common/check.hpp"

namespace heritage::analysis {

namespace {

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  CompensatedSum s;
  for (size_t i = 0; i < a.size(); ++i) s.add(a[i] * b[i]);
  return s.value();
}

}  // namespace

CellFit fit_cells(const DesignColumns& columns, std::span<const double> weights, std::span<const double> y) {
  const size_t m = y.size();
  CHECK_EQ(weights.size(), m);
  std::vector<double> sw(m);
  for (size_t c = 0; c < m; ++c) sw[c] = std::sqrt(weights[c]);
  std::vector<std::vector<double>> q;
  for (const auto& col : columns) {
    CHECK_EQ(col.size(), m);
    std::vector<double> v(m);
    for (size_t c = 0; c < m; ++c) v[c] = sw[c] * col[c];
    const double norm0 = std::sqrt(dot(v, v));
    if (norm0 == 0.0) continue;
    for (int pass = 0; pass < 2; ++pass)
      for (const auto& qk : q) {
        const double r = dot(qk, v);
        for (size_t c = 0; c < m; ++c) v[c] -= r * qk[c];
      }
    const double norm = std::sqrt(dot(v, v));
    if (norm <= 1e-9 * norm0) continue;
    for (double& x : v) x /= norm;
    q.push_back(std::move(v));
  }
  std::vector<double> yw(m);
  for (size_t c = 0; c < m; ++c) yw[c] = sw[c] * y[c];
  CellFit fit;
  fit.rank = q.size();
  fit.fitted_weighted.assign(m, 0.0);
  // Project twice: the second pass picks up what rounding left in the residual.
  std::vector<double> resid = yw;
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& qk : q) {
      const double r = dot(qk, resid);
      for (size_t c = 0; c < m; ++c) {
        fit.fitted_weighted[c] += r * qk[c];
        resid[c] -= r * qk[c];
      }
    }
  return fit;
}

double ss_between_fits(const CellFit& bigger, const CellFit& smaller) {
  CHECK_EQ(bigger.fitted_weighted.size(), smaller.fitted_weighted.size());
  CompensatedSum s;
  for (size_t c = 0; c < bigger.fitted_weighted.size(); ++c) {
    const double d = bigger.fitted_weighted[c] - smaller.fitted_weighted[c];
    s.add(d * d);
  }
  return s.value();
}

}  // namespace heritage::analysis
