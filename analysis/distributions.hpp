// Upper-tail p-values and quantiles from Boost.Math, in one place so that
// every p comes from cdf(complement(...)) (never 1 - cdf) and so that a p
// below the smallest reportable value is flagged as an underflow instead of
// being printed as 0. Not a distribution library of its own.
#pragma once

#include <string>

namespace heritage::analysis {

inline constexpr double kSmallestReportedP = 1e-300;

struct PValue {
  enum class Kind {
    value,      // p holds the probability
    underflow,  // the true p is positive but below kSmallestReportedP; p holds that bound
    exact_zero, // the statistic is infinite (zero error variance): p is exactly 0
    undefined,  // the statistic is 0/0: there is no p
  };
  double p = 1.0;
  Kind kind = Kind::value;

  // "0.0123", "< 1e-300 (underflow)", "0 (F is infinite)", "n/a (0/0)".
  std::string text() const;
};

PValue f_upper(double F, double df1, double df2);       // P(F' > F), F' ~ F(df1, df2)
PValue t_two_sided(double t, double df);                 // P(|T| > |t|), T ~ t(df)
PValue chi_squared_upper(double x, double df);           // P(X > x)
PValue normal_two_sided(double z);                       // P(|Z| > |z|)
double t_quantile_upper(double upper_tail, double df);  // q with P(T > q) = upper_tail
double normal_quantile_upper(double upper_tail);
double f_quantile_upper(double upper_tail, double df1, double df2);
// P(F' > critical) for F' noncentral with parameter lambda.
double noncentral_f_upper(double critical, double df1, double df2, double lambda);

// Formats p the APA way: "< .001" below 0.001, else ".012".
std::string apa_p(const PValue& p);

}  // namespace heritage::analysis
