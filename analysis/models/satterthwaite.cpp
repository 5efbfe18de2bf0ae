#include "analysis/models/satterthwaite.hpp"

#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <sstream>
#include <utility>

namespace heritage::analysis::models {

namespace {

constexpr int kRichardsonSteps = 4;  // numDeriv's r
// numDeriv's step h = d |x| + eps (|x| < zero.tol), with d = eps = 1e-3 and
// zero.tol = 1 rather than numDeriv's 1e-4, 1e-4 and 1.8e-5: at lmerTest's
// steps a small theta (sleepstudy's covariance factor 0.015) is perturbed
// by 1.5e-6, down to 1.9e-7 at the last Richardson level, so a rounding
// error of 1e-13 in the deviance moves that Hessian entry by several units.
// Richardson's four levels keep the truncation error negligible at 1e-3.
constexpr double kD = 1e-3, kEps = 1e-3, kZeroTol = 1.0;

Eigen::VectorXd initial_steps(const Eigen::VectorXd& x) {
  Eigen::VectorXd h(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) h(i) = std::abs(kD * x(i)) + kEps * (std::abs(x(i)) < kZeroTol ? 1 : 0);
  return h;
}

// numDeriv's Richardson table: a[k] from step h/2^k, extrapolated in place.
template <typename T>
T richardson(std::vector<T> a) {
  for (int m = 1; m < kRichardsonSteps; ++m) {
    const double f = std::pow(4.0, m);
    for (int k = 0; k < kRichardsonSteps - m; ++k) a[static_cast<size_t>(k)] = (a[static_cast<size_t>(k) + 1] * f - a[static_cast<size_t>(k)]) / (f - 1);
  }
  return a[0];
}

// numDeriv::hessian (genD) of a scalar function.
Eigen::MatrixXd hessian(const std::function<double(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x) {
  const Eigen::Index n = x.size();
  const double f0 = f(x);
  const Eigen::VectorXd h0 = initial_steps(x);
  Eigen::VectorXd hdiag(n);
  Eigen::MatrixXd H(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    std::vector<double> a;
    double h = h0(i);
    for (int k = 0; k < kRichardsonSteps; ++k, h /= 2) {
      Eigen::VectorXd xp = x, xm = x;
      xp(i) += h;
      xm(i) -= h;
      a.push_back((f(xp) - 2 * f0 + f(xm)) / (h * h));
    }
    hdiag(i) = H(i, i) = richardson(a);
  }
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < i; ++j) {
      std::vector<double> a;
      double hi = h0(i), hj = h0(j);
      for (int k = 0; k < kRichardsonSteps; ++k, hi /= 2, hj /= 2) {
        Eigen::VectorXd xp = x, xm = x;
        xp(i) += hi;
        xp(j) += hj;
        xm(i) -= hi;
        xm(j) -= hj;
        a.push_back((f(xp) - 2 * f0 + f(xm) - hdiag(i) * hi * hi - hdiag(j) * hj * hj) / (2 * hi * hj));
      }
      H(i, j) = H(j, i) = richardson(a);
    }
  return H;
}

// numDeriv::jacobian (Richardson) of a matrix-valued function, one matrix per coordinate.
std::vector<Eigen::MatrixXd> jacobian(const std::function<Eigen::MatrixXd(const Eigen::VectorXd&)>& f,
                                      const Eigen::VectorXd& x) {
  std::vector<Eigen::MatrixXd> out;
  const Eigen::VectorXd h0 = initial_steps(x);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    std::vector<Eigen::MatrixXd> a;
    double h = h0(i);
    for (int k = 0; k < kRichardsonSteps; ++k, h /= 2) {
      Eigen::VectorXd xp = x, xm = x;
      xp(i) += h;
      xm(i) -= h;
      a.push_back((f(xp) - f(xm)) / (2 * h));
    }
    out.push_back(richardson(a));
  }
  return out;
}

// The solutions at the thetas the derivatives visit. Only theta needs a
// solve (sigma enters the deviance and vcov(beta) in closed form), and the
// steps in sigma, alone or with one theta, revisit the thetas of the other
// steps bit for bit: with three thetas 49 solves serve the 113 evaluations.
class SolutionCache {
 public:
  explicit SolutionCache(const LmmProblem& pr) : pr_(pr) {}
  const LmmProblem::Solution& at(const Eigen::VectorXd& theta) {
    for (const auto& [t, s] : entries_)
      if (t == theta) return s;
    return entries_.emplace_back(theta, pr_.solve(theta)).second;
  }

 private:
  const LmmProblem& pr_;
  std::deque<std::pair<Eigen::VectorXd, LmmProblem::Solution>> entries_;  // stable references
};

std::string eigen_list(const std::vector<double>& v) {
  std::ostringstream os;
  os.precision(1);
  os << std::scientific;
  for (size_t i = 0; i < v.size(); ++i) os << (i ? " " : "") << v[i];
  return os.str();
}

double qform(const Eigen::RowVectorXd& l, const Eigen::MatrixXd& m) { return l * m * l.transpose(); }

// lmerTest's get_Fstat_ddf.
double f_ddf(const std::vector<double>& nu) {
  if (nu.size() == 1) return nu[0];
  bool equal = true;
  for (size_t i = 1; i < nu.size(); ++i)
    if (std::abs(nu[i] - nu[i - 1]) >= 1e-8) equal = false;
  if (equal) {
    double s = 0;
    for (double v : nu) s += v;
    return s / static_cast<double>(nu.size());
  }
  double E = 0;
  for (double v : nu) {
    if (v <= 2) return 2;
    E += v / (v - 2);
  }
  return 2 * E / (E - static_cast<double>(nu.size()));
}

}  // namespace

VarparCovariance varpar_covariance(const LmmFit& fit) {
  VarparCovariance v;
  const LmmProblem& pr = *fit.problem;
  const Eigen::Index k = fit.theta.size();
  v.varpar.resize(k + 1);
  v.varpar << fit.theta, fit.sigma;
  const bool reml = fit.reml;
  SolutionCache solutions(pr);
  v.hessian = hessian([&](const Eigen::VectorXd& x) { return pr.deviance(solutions.at(x.head(k)), x(k), reml); }, v.varpar);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(v.hessian);
  const double tol = 1e-8;
  std::vector<double> neg, zero;
  Eigen::MatrixXd inv = Eigen::MatrixXd::Zero(k + 1, k + 1);
  for (Eigen::Index i = 0; i <= k; ++i) {
    const double e = es.eigenvalues()(i);
    if (e < -tol) neg.push_back(e);
    else if (e < tol) zero.push_back(e);
    else inv += es.eigenvectors().col(i) * es.eigenvectors().col(i).transpose() / e;
  }
  if (!neg.empty())
    v.warnings.push_back("Model failed to converge with " + std::to_string(neg.size()) +
                         " negative eigenvalue(s) of the deviance Hessian: " + eigen_list(neg));
  if (!zero.empty())
    v.warnings.push_back("Model may not have converged with " + std::to_string(zero.size()) +
                         " eigenvalue(s) of the deviance Hessian close to zero: " + eigen_list(zero));
  v.vcov_varpar = 2 * inv;
  v.jacobian = jacobian([&](const Eigen::VectorXd& x) { return pr.vcov_beta(solutions.at(x.head(k)), x(k)); }, v.varpar);
  return v;
}

ContrastTest satterthwaite_t(const LmmFit& fit, const VarparCovariance& v, const Eigen::RowVectorXd& L) {
  ContrastTest c;
  c.estimate = L * fit.beta;
  const double var = qform(L, fit.vcov_beta);
  c.se = std::sqrt(var);
  c.t = c.estimate / c.se;
  Eigen::VectorXd g(static_cast<Eigen::Index>(v.jacobian.size()));
  for (size_t i = 0; i < v.jacobian.size(); ++i) g(static_cast<Eigen::Index>(i)) = qform(L, v.jacobian[i]);
  c.df = 2 * var * var / (g.transpose() * v.vcov_varpar * g);
  return c;
}

FTest satterthwaite_f(const LmmFit& fit, const VarparCovariance& v, const Eigen::MatrixXd& L) {
  FTest f;
  if (L.rows() == 1) {
    const ContrastTest c = satterthwaite_t(fit, v, L.row(0));
    f.F = c.t * c.t;
    f.df1 = 1;
    f.df2 = c.df;
    return f;
  }
  const Eigen::MatrixXd VL = L * fit.vcov_beta * L.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(VL);
  // Decreasing order, as R's eigen().
  const Eigen::Index m = VL.rows();
  const double d1 = es.eigenvalues()(m - 1);
  const double tol = std::max(std::sqrt(std::numeric_limits<double>::epsilon()) * d1, 0.0);
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> d;
  for (Eigen::Index i = m - 1; i >= 0; --i)
    if (es.eigenvalues()(i) > tol) {
      rows.push_back(es.eigenvectors().col(i).transpose() * L);
      d.push_back(es.eigenvalues()(i));
    }
  const auto q = rows.size();
  f.df1 = static_cast<double>(q);
  if (q == 0) return f;
  if (q == 1) {
    const ContrastTest c = satterthwaite_t(fit, v, rows[0]);
    f.F = c.t * c.t;
    f.df2 = c.df;
    return f;
  }
  std::vector<double> nu;
  double sum_t2 = 0;
  for (size_t j = 0; j < q; ++j) {
    const double est = rows[j] * fit.beta;
    sum_t2 += est * est / d[j];
    Eigen::VectorXd g(static_cast<Eigen::Index>(v.jacobian.size()));
    for (size_t i = 0; i < v.jacobian.size(); ++i) g(static_cast<Eigen::Index>(i)) = qform(rows[j], v.jacobian[i]);
    nu.push_back(2 * d[j] * d[j] / (g.transpose() * v.vcov_varpar * g));
  }
  f.F = sum_t2 / static_cast<double>(q);
  f.df2 = f_ddf(nu);
  return f;
}

}  // namespace heritage::analysis::models
