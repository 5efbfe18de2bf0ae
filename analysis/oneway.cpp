#include "analysis/oneway.hpp"

#include <cmath>
#include <cstdint>

#include "analysis/linear_model.hpp"
#include "common/check.hpp"

namespace heritage::analysis {

namespace {

OneWayResult finish(double ss_between, double ss_within, double n, double k) {
  OneWayResult r;
  r.df_between = k - 1.0;
  r.df_within = n - k;
  r.ss_between = ss_between;
  r.ss_within = ss_within;
  r.ms_between = ss_between / r.df_between;
  r.ms_within = ss_within / r.df_within;
  r.F = r.ms_within > 0.0 ? r.ms_between / r.ms_within
                          : (r.ms_between > 0.0 ? HUGE_VAL : std::nan(""));
  r.p = f_upper(r.F, r.df_between, r.df_within);
  r.r_squared = ss_between / (ss_between + ss_within);
  r.residual_sd = std::sqrt(r.ms_within);
  return r;
}

OneWayResult two_pass(std::span<const double> values, std::span<const std::uint32_t> groups, size_t k,
                      double shift) {
  std::vector<CompensatedSum> sums(k);
  std::vector<double> counts(k, 0.0);
  CompensatedSum total;
  for (size_t i = 0; i < values.size(); ++i) {
    const double y = values[i] - shift;
    sums[groups[i]].add(y);
    counts[groups[i]] += 1.0;
    total.add(y);
  }
  const double n = static_cast<double>(values.size());
  const double grand = total.value() / n;
  std::vector<double> means(k);
  for (size_t g = 0; g < k; ++g) means[g] = sums[g].value() / counts[g];
  CompensatedSum within, between;
  for (size_t i = 0; i < values.size(); ++i) {
    const double d = (values[i] - shift) - means[groups[i]];
    within.add(d * d);
  }
  for (size_t g = 0; g < k; ++g) {
    const double d = means[g] - grand;
    between.add(counts[g] * d * d);
  }
  return finish(between.value(), within.value(), n, static_cast<double>(k));
}

}  // namespace

OneWayResult oneway_anova(std::span<const double> values, std::span<const std::uint32_t> groups, size_t n_groups,
                          SumAlgorithm algorithm) {
  CHECK_EQ(values.size(), groups.size());
  CHECK(!values.empty());
  switch (algorithm) {
    case SumAlgorithm::naive: {
      std::vector<double> sum(n_groups, 0.0), sum_sq(n_groups, 0.0), count(n_groups, 0.0);
      double all = 0.0;
      for (size_t i = 0; i < values.size(); ++i) {
        sum[groups[i]] += values[i];
        sum_sq[groups[i]] += values[i] * values[i];
        count[groups[i]] += 1.0;
        all += values[i];
      }
      double within = 0.0, fitted = 0.0;
      for (size_t g = 0; g < n_groups; ++g) {
        within += sum_sq[g] - sum[g] * sum[g] / count[g];
        fitted += sum[g] * sum[g] / count[g];
      }
      const double n = static_cast<double>(values.size());
      return finish(fitted - all * all / n, within, n, static_cast<double>(n_groups));
    }
    case SumAlgorithm::two_pass: return two_pass(values, groups, n_groups, 0.0);
    case SumAlgorithm::shifted_two_pass: return two_pass(values, groups, n_groups, values[0]);
  }
  CHECK(false);
  return {};
}

}  // namespace heritage::analysis
