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

void remove_component(std::vector<double>& v, const std::vector<double>& q, double r) {
  for (size_t c = 0; c < v.size(); ++c) v[c] -= r * q[c];
}

// Appends the part of each column (weighted) that `q` does not span yet.
void orthonormalise(const DesignColumns& columns, const std::vector<double>& sqrt_w,
                    std::vector<std::vector<double>>& into, const std::vector<std::vector<double>>& also_against) {
  const size_t m = sqrt_w.size();
  for (const auto& col : columns) {
    CHECK_EQ(col.size(), m);
    std::vector<double> v(m);
    for (size_t c = 0; c < m; ++c) v[c] = sqrt_w[c] * col[c];
    const double norm0 = std::sqrt(dot(v, v));
    if (norm0 == 0.0) continue;
    for (int pass = 0; pass < 2; ++pass) {
      for (const auto& q : also_against) remove_component(v, q, dot(q, v));
      for (const auto& q : into) remove_component(v, q, dot(q, v));
    }
    const double norm = std::sqrt(dot(v, v));
    if (norm <= 1e-9 * norm0) continue;
    for (double& x : v) x /= norm;
    into.push_back(std::move(v));
  }
}

}  // namespace

CellContrast::CellContrast(const DesignColumns& base, const DesignColumns& extra, std::span<const double> weights) {
  sqrt_w_.resize(weights.size());
  for (size_t c = 0; c < weights.size(); ++c) sqrt_w_[c] = std::sqrt(weights[c]);
  orthonormalise(base, sqrt_w_, base_, {});
  orthonormalise(extra, sqrt_w_, extra_, base_);
}

double CellContrast::ss(std::span<const double> y) const {
  const size_t m = sqrt_w_.size();
  CHECK_EQ(y.size(), m);
  std::vector<double> r(m);
  for (size_t c = 0; c < m; ++c) r[c] = sqrt_w_[c] * y[c];
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& q : base_) remove_component(r, q, dot(q, r));
  CompensatedSum ss;
  std::vector<double> coef(extra_.size(), 0.0);
  // Project twice: the second pass picks up what rounding left in the residual.
  for (int pass = 0; pass < 2; ++pass)
    for (size_t k = 0; k < extra_.size(); ++k) {
      const double c = dot(extra_[k], r);
      coef[k] += c;
      remove_component(r, extra_[k], c);
    }
  for (double c : coef) ss.add(c * c);
  return ss.value();
}

}  // namespace heritage::analysis
