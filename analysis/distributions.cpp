#include "analysis/distributions.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/non_central_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <cstdio>

namespace heritage::analysis {

namespace bm = boost::math;

namespace {

PValue classify(double p) {
  if (!(p >= kSmallestReportedP)) return PValue{kSmallestReportedP, PValue::Kind::underflow};
  return PValue{p > 1.0 ? 1.0 : p, PValue::Kind::value};
}

}  // namespace

std::string PValue::text() const {
  char buf[64];
  switch (kind) {
    case Kind::underflow: return "< 1e-300 (underflow)";
    case Kind::exact_zero: return "0 (infinite statistic)";
    case Kind::undefined: return "n/a (0/0)";
    case Kind::value: break;
  }
  if (p >= 1e-4) std::snprintf(buf, sizeof buf, "%.4f", p);
  else std::snprintf(buf, sizeof buf, "%.3g", p);
  return buf;
}

std::string apa_p(const PValue& p) {
  if (p.kind == PValue::Kind::undefined) return "p undefined";
  if (p.kind != PValue::Kind::value || p.p < 0.001) return "p < .001";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", p.p);
  std::string s = buf;
  if (s.rfind("0.", 0) == 0) s.erase(0, 1);
  if (s == "1.000") s = "1";
  return "p = " + s;
}

PValue f_upper(double F, double df1, double df2) {
  if (std::isnan(F)) return PValue{1.0, PValue::Kind::undefined};
  if (std::isinf(F)) return PValue{0.0, PValue::Kind::exact_zero};
  if (F <= 0.0) return PValue{1.0, PValue::Kind::value};
  return classify(bm::cdf(bm::complement(bm::fisher_f(df1, df2), F)));
}

PValue t_two_sided(double t, double df) {
  if (std::isnan(t)) return PValue{1.0, PValue::Kind::undefined};
  if (std::isinf(t)) return PValue{0.0, PValue::Kind::exact_zero};
  return classify(2.0 * bm::cdf(bm::complement(bm::students_t(df), std::fabs(t))));
}

PValue chi_squared_upper(double x, double df) {
  if (std::isnan(x)) return PValue{1.0, PValue::Kind::undefined};
  if (std::isinf(x)) return PValue{0.0, PValue::Kind::exact_zero};
  if (x <= 0.0) return PValue{1.0, PValue::Kind::value};
  return classify(bm::cdf(bm::complement(bm::chi_squared(df), x)));
}

PValue normal_two_sided(double z) {
  if (std::isnan(z)) return PValue{1.0, PValue::Kind::undefined};
  if (std::isinf(z)) return PValue{0.0, PValue::Kind::exact_zero};
  return classify(2.0 * bm::cdf(bm::complement(bm::normal(), std::fabs(z))));
}

double t_quantile_upper(double upper_tail, double df) {
  return bm::quantile(bm::complement(bm::students_t(df), upper_tail));
}

double normal_quantile_upper(double upper_tail) { return bm::quantile(bm::complement(bm::normal(), upper_tail)); }

double f_quantile_upper(double upper_tail, double df1, double df2) {
  return bm::quantile(bm::complement(bm::fisher_f(df1, df2), upper_tail));
}

double noncentral_f_upper(double critical, double df1, double df2, double lambda) {
  if (lambda <= 0.0) return bm::cdf(bm::complement(bm::fisher_f(df1, df2), critical));
  return bm::cdf(bm::complement(bm::non_central_f(df1, df2, lambda), critical));
}

}  // namespace heritage::analysis
