#include "analysis/models/studentized_range.hpp"

#include <cmath>

namespace heritage::analysis::models {

namespace {

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Gauss-Legendre nodes and weights on [-1, 1], the non-negative half.
constexpr double kNodes12[6] = {0.981560634246719250690549090149, 0.904117256370474856678465866119,
                                0.769902674194304687036893833213, 0.587317954286617447296702418941,
                                0.367831498998180193752691536644, 0.125233408511468915472441369464};
constexpr double kWeights12[6] = {0.047175336386511827194615961485, 0.106939325995318430960254718194,
                                  0.160078328543346226334652529543, 0.203167426723065921749064455810,
                                  0.233492536538354808760849898925, 0.249147045813402785000562436043};
constexpr double kNodes16[8] = {0.989400934991649932596154173450, 0.944575023073232576077988415535,
                                0.865631202387831743880467897712, 0.755404408355003033895101194847,
                                0.617876244402643748446671764049, 0.458016777657227386342419442984,
                                0.281603550779258913230460501460, 0.950125098376374401853193354250e-1};
constexpr double kWeights16[8] = {0.271524594117540948517805724560e-1, 0.622535239386478928628438369944e-1,
                                  0.951585116824927848099251076022e-1, 0.124628971255533872052476282192,
                                  0.149595988816576732081501730547, 0.169156519395002538189312079030,
                                  0.182603415044923588866763667969, 0.189450610455068496285396723208};

// P(range of cc standard normals < w), Hartley's form integrated over
// (w/2, 8) in two or three pieces (rr = 1 range).
double range_cdf(double w, double cc) {
  const double half = 0.5 * w;
  if (half >= 8.0) return 1.0;
  double pr = 2.0 * normal_cdf(half) - 1.0;
  pr = pr >= std::exp(-50.0 / cc) ? std::pow(pr, cc) : 0.0;
  const double pieces = w > 3.0 ? 2.0 : 3.0;
  double lo = half;
  const double width = (8.0 - half) / pieces;
  double hi = lo + width;
  long double sum = 0.0L;
  const double cc1 = cc - 1.0;
  for (int piece = 0; piece < static_cast<int>(pieces); ++piece) {
    long double part = 0.0L;
    const double mid = 0.5 * (hi + lo), rad = 0.5 * (hi - lo);
    for (int jj = 0; jj < 12; ++jj) {
      const double node = jj < 6 ? -kNodes12[jj] : kNodes12[11 - jj];
      const double weight = jj < 6 ? kWeights12[jj] : kWeights12[11 - jj];
      const double x = mid + rad * node;
      const double x2 = x * x;
      if (x2 > 60.0) break;
      const double inner = normal_cdf(x) - normal_cdf(x - w);
      if (inner >= std::exp(-30.0 / cc1)) part += weight * std::exp(-0.5 * x2) * std::pow(inner, cc1);
    }
    part *= 2.0 * rad * cc / std::sqrt(2.0 * M_PI);
    sum += part;
    lo = hi;
    hi += width;
  }
  pr += static_cast<double>(sum);
  if (pr <= std::exp(-30.0)) return 0.0;
  return pr >= 1.0 ? 1.0 : pr;
}

}  // namespace

double studentized_range_upper(double q, double k, double df) {
  if (!(q > 0)) return 1.0;
  if (std::isinf(q)) return 0.0;
  if (df > 25000.0) return 1.0 - range_cdf(q, k);
  // Integrate range_cdf(q * s) over the density of s = chi_df / sqrt(df).
  const double f2 = 0.5 * df;
  double log_const = f2 * std::log(df) - df * std::log(2.0) - std::lgamma(f2);
  const double f21 = f2 - 1.0, ff4 = 0.25 * df;
  const double len = df <= 100.0 ? 1.0 : df <= 800.0 ? 0.5 : df <= 5000.0 ? 0.25 : 0.125;
  log_const += std::log(len);
  double total = 0.0;
  for (int i = 1; i <= 50; ++i) {
    double part = 0.0;
    const double center = (2 * i - 1) * len;
    for (int jj = 0; jj < 16; ++jj) {
      const double node = jj < 8 ? -kNodes16[jj] : kNodes16[jj - 8];
      const double weight = jj < 8 ? kWeights16[jj] : kWeights16[jj - 8];
      const double t = center + node * len;  // the integration variable (s^2 scale)
      const double log_density = log_const + f21 * std::log(t) - t * ff4;
      if (log_density >= -30.0) part += range_cdf(q * std::sqrt(0.5 * t), k) * weight * std::exp(log_density);
    }
    if (i * len >= 1.0 && part <= 1e-14) break;
    total += part;
  }
  if (total > 1.0) total = 1.0;
  return 1.0 - total;
}

}  // namespace heritage::analysis::models
