#include "analysis/power.hpp"

#include <cmath>
#include <string>

#include "analysis/distributions.hpp"

namespace heritage::analysis {

namespace {

size_t groups_of(const PowerDesign& d) {
  return std::visit([](const auto& x) { return x.groups; }, d);
}

common::Status validate(const PowerDesign& design, double f, double alpha) {
  if (!(f > 0.0) || !std::isfinite(f)) return common::bad_input("--f", "", "effect size f must be positive");
  if (!(alpha > 0.0 && alpha < 1.0)) return common::bad_input("--alpha", "", "alpha must be in (0, 1)");
  if (groups_of(design) < 1) return common::bad_input("--groups", "", "need at least one group");
  if (const auto* wb = std::get_if<WithinBetweenDesign>(&design)) {
    if (wb->measurements < 2) return common::bad_input("--measurements", "", "need at least 2 repeated measurements");
    if (wb->groups < 2) return common::bad_input("--groups", "", "an interaction needs at least 2 groups");
    if (!(wb->correlation > -1.0 && wb->correlation < 1.0))
      return common::bad_input("--rho", "", "correlation must be in (-1, 1)");
    const double min_eps = 1.0 / static_cast<double>(wb->measurements - 1);
    if (!(wb->epsilon >= min_eps - 1e-12 && wb->epsilon <= 1.0))
      return common::bad_input("--epsilon", "", "epsilon must be in [1/(m-1), 1]");
  } else {
    const auto& b = std::get<BetweenDesign>(design);
    if (!(b.df1 >= 1.0)) return common::bad_input("--df", "", "numerator df must be at least 1");
  }
  return {};
}

}  // namespace

common::Result<PowerResult> power_at(const PowerDesign& design, double f, double alpha, size_t n) {
  HERITAGE_TRY(validate(design, f, alpha));
  PowerResult r;
  r.total_n = n;
  const double N = static_cast<double>(n);
  if (const auto* b = std::get_if<BetweenDesign>(&design)) {
    r.df1 = b->df1;
    r.df2 = N - static_cast<double>(b->groups);
    r.lambda = f * f * N;
  } else {
    const auto& w = std::get<WithinBetweenDesign>(design);
    const double k = static_cast<double>(w.groups), m = static_cast<double>(w.measurements);
    r.df1 = (k - 1.0) * (m - 1.0) * w.epsilon;
    r.df2 = (N - k) * (m - 1.0) * w.epsilon;
    r.lambda = f * f * N * m * w.epsilon / (1.0 - w.correlation);
  }
  if (!(r.df2 > 0.0))
    return common::bad_input("--n", "", "total N = " + std::to_string(n) + " leaves no error degrees of freedom");
  r.critical_F = f_quantile_upper(alpha, r.df1, r.df2);
  r.power = noncentral_f_upper(r.critical_F, r.df1, r.df2, r.lambda);
  return r;
}

common::Result<PowerResult> sample_size_for(const PowerDesign& design, double f, double alpha, double target_power) {
  HERITAGE_TRY(validate(design, f, alpha));
  if (!(target_power > alpha && target_power < 1.0))
    return common::bad_input("--power", "", "target power must be in (alpha, 1)");
  const size_t g = groups_of(design);
  // Power grows with N: bracket by doubling, then bisect over multiples of g.
  size_t lo = 0, hi = 1;  // in units of g; lo always fails
  auto power_units = [&](size_t units) -> double {
    auto r = power_at(design, f, alpha, units * g);
    return r ? r->power : 0.0;
  };
  while (power_units(hi) < target_power) {
    lo = hi;
    hi *= 2;
    if (hi > (size_t{1} << 40)) return common::bad_input("--f", "", "no N below 2^40 reaches the target power");
  }
  while (hi - lo > 1) {
    const size_t mid = lo + (hi - lo) / 2;
    if (power_units(mid) >= target_power) hi = mid;
    else lo = mid;
  }
  return power_at(design, f, alpha, hi * g);
}

}  // namespace heritage::analysis
