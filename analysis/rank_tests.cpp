#include "analysis/rank_tests.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace heritage::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Midranks (1-based) of values, ties averaged, in input order.
std::vector<double> midranks(const std::vector<double>& v) {
  std::vector<size_t> order(v.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double rank = (static_cast<double>(i) + static_cast<double>(j)) / 2.0 + 1.0;
    for (size_t k = i; k <= j; ++k) r[order[k]] = rank;
    i = j + 1;
  }
  return r;
}

}  // namespace

RankTest brunner_munzel(std::span<const double> x, std::span<const double> y) {
  RankTest out;
  const size_t n1 = x.size(), n2 = y.size();
  if (n1 < 2 || n2 < 2) {
    out.statistic = out.df = out.estimate = kNaN;
    out.p = PValue{kNaN, PValue::Kind::undefined};
    return out;
  }
  std::vector<double> all(x.begin(), x.end());
  all.insert(all.end(), y.begin(), y.end());
  const auto r = midranks(all);
  const auto r1 = midranks(std::vector<double>(x.begin(), x.end()));
  const auto r2 = midranks(std::vector<double>(y.begin(), y.end()));
  const double a = static_cast<double>(n1), b = static_cast<double>(n2);
  double m1 = 0.0, m2 = 0.0;
  for (size_t i = 0; i < n1; ++i) m1 += r[i];
  for (size_t i = 0; i < n2; ++i) m2 += r[n1 + i];
  m1 /= a;
  m2 /= b;
  double v1 = 0.0, v2 = 0.0;
  for (size_t i = 0; i < n1; ++i) v1 += std::pow(r[i] - r1[i] - m1 + (a + 1.0) / 2.0, 2);
  for (size_t i = 0; i < n2; ++i) v2 += std::pow(r[n1 + i] - r2[i] - m2 + (b + 1.0) / 2.0, 2);
  v1 /= a - 1.0;
  v2 /= b - 1.0;
  out.estimate = (m2 - (b + 1.0) / 2.0) / a;
  const double s = a * v1 + b * v2;
  if (!(s > 0.0)) {
    out.statistic = out.df = kNaN;
    out.p = PValue{kNaN, PValue::Kind::undefined};
    return out;
  }
  out.statistic = a * b * (m2 - m1) / (a + b) / std::sqrt(s);
  out.df = s * s / ((a * v1) * (a * v1) / (a - 1.0) + (b * v2) * (b * v2) / (b - 1.0));
  out.p = t_two_sided(out.statistic, out.df);
  return out;
}

}  // namespace heritage::analysis
