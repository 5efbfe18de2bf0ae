#include "analysis/models/glmm.hpp"

#include <nlopt.h>

#include <Eigen/SparseCholesky>
#include <cmath>
#include <limits>
#include <vector>

namespace heritage::analysis::models {

const char* family_name(Family f) { return f == Family::binomial ? "binomial" : "poisson"; }

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Eigen::VectorXd;

// Gauss-Hermite rule for the standard normal density (Golub-Welsch on the
// Jacobi matrix of the probabilists' Hermite polynomials): weights sum to 1.
void gauss_hermite(int k, VectorXd& z, VectorXd& w) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(k, k);
  for (int i = 1; i < k; ++i) J(i, i - 1) = J(i - 1, i) = std::sqrt(static_cast<double>(i));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(J);
  z = es.eigenvalues();
  w = es.eigenvectors().row(0).transpose().array().square();
}

double softplus(double x) { return x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x)); }

// The GLMM of one frame: the deviance at (theta, beta).
struct Glmm {
  std::shared_ptr<const LmmProblem> pb;
  Family family;
  VectorXd y, wt;
  VectorXd ll_const;   // per row: the log-likelihood's constant (log choose, -log y!)
  VectorXd ll_sat;     // per row: the saturated model's log-likelihood
  int nagq = 1;
  VectorXd gh_z, gh_w;
  std::vector<std::uint32_t> group;  // AGQ: each row's level of the one scalar term
  int evaluations = 0;
  // The symbolic factorisation of A'WA + I: its pattern is that of Z'Z
  // under Lambda's pattern, so it is analysed once per pattern, not per step.
  mutable Eigen::SimplicialLLT<SpMat> llt;
  mutable std::vector<int> analysed_outer, analysed_inner;  // the pattern analysed

  // Log-likelihood of row i at eta, without its constant, and the working quantities.
  double loglik_row(Eigen::Index i, double eta, double& resid, double& weight) const {
    if (family == Family::binomial) {
      const double mu = 1.0 / (1.0 + std::exp(-eta));
      resid = wt(i) * (y(i) - mu);
      weight = wt(i) * mu * (1.0 - mu);
      return wt(i) * (y(i) * eta - softplus(eta));
    }
    const double mu = std::exp(eta);
    resid = wt(i) * (y(i) - mu);
    weight = wt(i) * mu;
    return wt(i) * (y(i) * eta - mu);
  }

  struct State {
    VectorXd u, resid, weight;
    double ll = 0;     // sum of loglik_row
    double ldL2 = 0;
    SpMat A;           // Z Lambda
    VectorXd offset;   // X beta
  };

  // The sum is compensated (Neumaier): its rounding error, ~sqrt(n) ulps of
  // the total when summed plainly (2e-11 for 2400 rows), would enter the
  // deviance Hessian's second differences (steps of 1e-4) times 1e8.
  double eval_rows(const State& s, const VectorXd& u, VectorXd& resid, VectorXd& weight) const {
    const VectorXd eta = s.offset + s.A * u;
    double ll = 0, carry = 0;
    for (Eigen::Index i = 0; i < eta.size(); ++i) {
      const double term = loglik_row(i, eta(i), resid(i), weight(i));
      const double sum = ll + term;
      carry += std::abs(ll) >= std::abs(term) ? (ll - sum) + term : (term - sum) + ll;
      ll = sum;
    }
    return ll + carry;
  }

  // PIRLS for u given (theta, beta); false when it did not converge.
  bool pirls(const VectorXd& theta, const VectorXd& beta, State& s) const {
    s.A = pb->Z() * pb->lambda(theta);
    s.offset = pb->X() * beta;
    const Eigen::Index q = s.A.cols(), n = s.A.rows();
    s.u = VectorXd::Zero(q);
    s.resid.resize(n);
    s.weight.resize(n);
    s.ll = eval_rows(s, s.u, s.resid, s.weight);
    SpMat I(q, q);
    I.setIdentity();
    bool converged = false;
    double unchecked_decrement = HUGE_VAL;  // of the last Newton step taken unchecked
    VectorXd r2(n), w2(n);
    const auto factorize = [&] {
      const SpMat M = SpMat(s.A.transpose() * s.weight.asDiagonal() * s.A) + I;
      const std::vector<int> outer(M.outerIndexPtr(), M.outerIndexPtr() + M.outerSize() + 1);
      const std::vector<int> inner(M.innerIndexPtr(), M.innerIndexPtr() + M.nonZeros());
      if (outer != analysed_outer || inner != analysed_inner) {
        llt.analyzePattern(M);
        analysed_outer = outer;
        analysed_inner = inner;
      }
      llt.factorize(M);
      return llt.info() == Eigen::Success;
    };
    for (int it = 0; it < 60; ++it) {
      if (!factorize()) return false;
      const VectorXd grad = s.A.transpose() * s.resid - s.u;
      const VectorXd delta = llt.solve(grad);
      const double decrement = grad.dot(delta);
      if (decrement < 1e-20 * (1.0 + std::abs(s.ll))) {
        converged = true;
        break;
      }
      const double f0 = -2 * s.ll + s.u.squaredNorm();
      // A decrease this small is below what f0 resolves (its rounding error
      // grows with the rows), so step halving would judge the Newton step by
      // noise and creep to the mode in fractions of it, stopping ~1e-8 short:
      // enough to move log det(LL') by 1e-10 and lme4's Hessian of the
      // deviance (steps of 1e-4) by 1e-2, the SEs by 1e-4. This deep in
      // Newton's quadratic region full steps are taken unchecked until the
      // decrement stops falling: the mode at round-off.
      if (decrement < 1e-10 * (1.0 + std::abs(f0))) {
        if (decrement >= unchecked_decrement) {
          converged = true;
          break;
        }
        unchecked_decrement = decrement;
        s.u += delta;
        s.ll = eval_rows(s, s.u, s.resid, s.weight);
        continue;
      }
      double step = 1.0;
      bool improved = false;
      for (int h = 0; h < 30; ++h, step /= 2) {
        const VectorXd u2 = s.u + step * delta;
        const double ll2 = eval_rows(s, u2, r2, w2);
        if (-2 * ll2 + u2.squaredNorm() <= f0) {
          s.u = u2;
          s.ll = ll2;
          s.resid = r2;
          s.weight = w2;
          improved = true;
          break;
        }
      }
      if (!improved) {  // no descent left at round-off level: the mode
        converged = decrement < 1e-10 * (1.0 + std::abs(s.ll));
        break;
      }
    }
    if (!factorize()) return false;
    s.ldL2 = 2 * SpMat(llt.matrixL()).diagonal().array().log().sum();
    return converged;
  }

  // Adaptive Gauss-Hermite deviance around the modes in s (one scalar term),
  // from deviance residuals as lme4's glmerAGQ.
  double agq(const State& s) const {
    const Eigen::Index q = s.u.size();
    VectorXd h = VectorXd::Ones(q);  // diagonal of A'WA + I
    VectorXd a(s.A.rows());          // each row's single entry of A
    a.setZero();
    for (Eigen::Index c = 0; c < s.A.outerSize(); ++c)
      for (SpMat::InnerIterator it(s.A, c); it; ++it) {
        a(it.row()) = it.value();
        h(c) += it.value() * it.value() * s.weight(it.row());
      }
    const VectorXd sd = h.array().rsqrt();
    const Eigen::Index k = gh_z.size();
    Eigen::MatrixXd dev = Eigen::MatrixXd::Zero(q, k);  // per level and node: deviance residuals + u^2 - z^2
    double r = 0, w = 0;
    for (Eigen::Index j = 0; j < k; ++j) {
      for (Eigen::Index l = 0; l < q; ++l) {
        const double u = s.u(l) + sd(l) * gh_z(j);
        dev(l, j) = u * u - gh_z(j) * gh_z(j);
      }
      for (Eigen::Index i = 0; i < s.A.rows(); ++i) {
        const auto l = static_cast<Eigen::Index>(group[static_cast<size_t>(i)]);
        const double u = s.u(l) + sd(l) * gh_z(j);
        dev(l, j) += -2 * (loglik_row(i, s.offset(i) + a(i) * u, r, w) + ll_const(i) - ll_sat(i));
      }
    }
    double total = 0;
    for (Eigen::Index l = 0; l < q; ++l) {
      const double m = dev.row(l).minCoeff();
      double sum = 0;
      for (Eigen::Index j = 0; j < k; ++j) sum += gh_w(j) * std::exp(-(dev(l, j) - m) / 2);
      total += m - 2 * std::log(sum * sd(l));
    }
    return total;
  }

  double deviance(const VectorXd& theta, const VectorXd& beta, State* out = nullptr, bool* converged = nullptr) {
    ++evaluations;
    State s;
    const bool ok = pirls(theta, beta, s);
    if (converged) *converged = ok;
    const double d = nagq > 1 ? agq(s) : -2 * (s.ll + ll_const.sum()) + s.u.squaredNorm() + s.ldL2;
    if (out) *out = std::move(s);
    return std::isfinite(d) ? d : std::numeric_limits<double>::max();
  }
  double deviance(const VectorXd& x) {
    const auto k = static_cast<Eigen::Index>(pb->n_theta());
    return deviance(x.head(k), x.tail(x.size() - k));
  }
};

double objective(unsigned k, const double* x, double*, void* data) {
  auto* m = static_cast<Glmm*>(data);
  return m->deviance(Eigen::Map<const VectorXd>(x, k));
}

// The GLM fit without random effects (IRLS), the start for beta.
VectorXd glm_start(const Glmm& m) {
  const Eigen::MatrixXd& X = m.pb->X();
  VectorXd beta = VectorXd::Zero(X.cols());
  VectorXd r(X.rows()), w(X.rows());
  for (int it = 0; it < 50; ++it) {
    const VectorXd eta = X * beta;
    for (Eigen::Index i = 0; i < eta.size(); ++i) m.loglik_row(i, eta(i), r(i), w(i));
    const Eigen::MatrixXd XtWX = X.transpose() * w.asDiagonal() * X;
    const VectorXd step = XtWX.ldlt().solve(X.transpose() * r);
    beta += step;
    if (!step.allFinite()) return VectorXd::Zero(X.cols());
    if (step.norm() < 1e-10) break;
  }
  return beta;
}

// lme4's deriv12: central second differences of f at x with step delta.
Eigen::MatrixXd hessian(Glmm& m, const VectorXd& x, double fx, double delta = 1e-4) {
  const Eigen::Index k = x.size();
  Eigen::MatrixXd H(k, k);
  for (Eigen::Index j = 0; j < k; ++j) {
    VectorXd xa = x, xs = x;
    xa(j) += delta;
    xs(j) -= delta;
    H(j, j) = (m.deviance(xa) - 2 * fx + m.deviance(xs)) / (delta * delta);
    for (Eigen::Index i = 0; i < j; ++i) {
      VectorXd aa = xa, as = xa, sa = xs, ss = xs;
      aa(i) += delta;
      as(i) -= delta;
      sa(i) += delta;
      ss(i) -= delta;
      H(i, j) = H(j, i) = (m.deviance(aa) - m.deviance(as) - m.deviance(sa) + m.deviance(ss)) / (4 * delta * delta);
    }
  }
  return H;
}

const char* stop_reason(nlopt_result r) {
  if (r == NLOPT_MAXEVAL_REACHED) return "the evaluation limit was reached";
  if (r == NLOPT_ROUNDOFF_LIMITED) return "round-off limited the progress";
  return "the optimizer failed";
}

}  // namespace

common::Result<GlmmFit> fit_glmm(const ModelFrame& frame, Family family, const GlmmOptions& options) {
  if (frame.random.empty())
    return common::bad_input("--formula", "", "no random-effects term such as (1|participant): a mixed model needs one");
  if (options.nagq < 1 || options.nagq > 25)
    return common::bad_input("--nagq", "", "nAGQ must be 1 (Laplace) to 25, not " + std::to_string(options.nagq));
  if (options.nagq > 1 && (frame.random.size() != 1 || frame.random[0].effects.names.size() != 1))
    return common::bad_input("--nagq", "", "nAGQ > 1 needs a single scalar random-effects term such as (1|g)");
  const auto n = static_cast<Eigen::Index>(frame.y.size());
  if (!options.weights.empty() && options.weights.size() != static_cast<size_t>(frame.y.size()))
    return common::bad_input(frame.source, "weights", "one prior weight per observation is needed");
  auto problem = LmmProblem::create(frame);
  if (!problem) return problem.error();

  Glmm m{*problem, family, frame.y, VectorXd::Ones(n), VectorXd::Zero(n), VectorXd::Zero(n), options.nagq, {}, {}, {}, 0, {}, {}, {}};
  if (!options.weights.empty()) m.wt = Eigen::Map<const VectorXd>(options.weights.data(), n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double y = m.y(i), w = m.wt(i);
    const size_t row = frame.rows[static_cast<size_t>(i)];
    const std::string where = "row " + std::to_string(row + 1);
    if (!(w >= 0)) return common::bad_input(frame.source, frame.response, where + ": a negative number of trials");
    if (family == Family::binomial) {
      if (!(y >= 0 && y <= 1))
        return common::bad_input(frame.source, frame.response,
                                 where + ": a binomial response must be 0/1 or given as cbind(successes, failures)");
      const double s = std::round(w * y), f = std::round(w) - s;
      m.ll_const(i) = std::lgamma(s + f + 1) - std::lgamma(s + 1) - std::lgamma(f + 1);
      m.ll_sat(i) = (s > 0 ? s * std::log(y) : 0) + (f > 0 ? f * std::log(1 - y) : 0) + m.ll_const(i);
    } else {
      if (!(y >= 0)) return common::bad_input(frame.source, frame.response, where + ": a Poisson count must be >= 0");
      m.ll_const(i) = -std::lgamma(y + 1);
      m.ll_sat(i) = (y > 0 ? y * std::log(y) - y : 0) + m.ll_const(i);
    }
  }
  if (options.nagq > 1) {
    gauss_hermite(options.nagq, m.gh_z, m.gh_w);
    m.group = frame.random[0].group.codes;
  }

  const auto k = static_cast<Eigen::Index>(m.pb->n_theta()), p = static_cast<Eigen::Index>(m.pb->p());
  VectorXd x(k + p);
  x << m.pb->initial_theta(), glm_start(m);
  VectorXd lb = VectorXd::Constant(k + p, -HUGE_VAL);
  lb.head(k) = m.pb->lower_bounds();
  nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, static_cast<unsigned>(k + p));
  nlopt_set_min_objective(opt, objective, &m);
  nlopt_set_lower_bounds(opt, lb.data());
  nlopt_set_ftol_abs(opt, options.ftol_abs);
  nlopt_set_xtol_abs1(opt, options.xtol_abs);
  nlopt_set_maxeval(opt, options.max_evaluations);
  VectorXd step = VectorXd::Constant(k + p, 0.1);
  nlopt_set_initial_step(opt, step.data());
  double fmin = 0;
  const nlopt_result r = nlopt_optimize(opt, x.data(), &fmin);
  nlopt_destroy(opt);

  GlmmFit fit;
  if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED)
    return common::failure(frame.source, "", std::string("the optimizer (BOBYQA) failed: ") + stop_reason(r));
  if (r == NLOPT_MAXEVAL_REACHED || r == NLOPT_ROUNDOFF_LIMITED)
    fit.warnings.push_back(std::string("the optimizer stopped before converging: ") + stop_reason(r));
  fit.family = family;
  fit.nagq = options.nagq;
  fit.response = frame.response;
  fit.fixed_names = frame.fixed.names;
  fit.n = static_cast<size_t>(n);
  fit.theta = x.head(k);
  fit.beta = x.tail(p);
  Glmm::State s;
  bool converged = true;
  fit.deviance = m.deviance(fit.theta, fit.beta, &s, &converged);
  if (!converged) fit.warnings.push_back("PIRLS did not converge for the conditional modes at the optimum");
  fit.evaluations = m.evaluations;
  fit.loglik = -fit.deviance / 2;
  fit.n_parameters = static_cast<size_t>(k + p);
  fit.aic = fit.deviance + 2.0 * static_cast<double>(fit.n_parameters);
  fit.bic = fit.deviance + std::log(static_cast<double>(n)) * static_cast<double>(fit.n_parameters);
  if (options.nagq > 1)
    fit.warnings.push_back("nAGQ > 1: loglik and aic are lme4's, from deviance residuals (without the saturated "
                           "log-likelihood), not comparable with a Laplace fit's");

  // vcov: lme4's default, from the Hessian of the deviance in (theta, beta).
  const Eigen::MatrixXd H = hessian(m, x, fit.deviance);
  Eigen::LLT<Eigen::MatrixXd> hl(H / 2);
  if (hl.info() == Eigen::Success) {
    fit.vcov_beta = Eigen::MatrixXd(hl.solve(Eigen::MatrixXd::Identity(k + p, k + p))).bottomRightCorner(p, p);
  } else {
    fit.vcov_from_hessian = false;
    fit.warnings.push_back("the Hessian of the deviance is not positive definite: standard errors from the PIRLS "
                           "information instead");
    const Eigen::MatrixXd& X = m.pb->X();
    const Eigen::MatrixXd XtWX = X.transpose() * s.weight.asDiagonal() * X;
    const Eigen::MatrixXd AtWX = s.A.transpose() * s.weight.asDiagonal() * X;
    SpMat I(s.A.cols(), s.A.cols());
    I.setIdentity();
    Eigen::SimplicialLLT<SpMat> llt(SpMat(s.A.transpose() * s.weight.asDiagonal() * s.A) + I);
    const Eigen::MatrixXd info = XtWX - AtWX.transpose() * llt.solve(AtWX);
    fit.vcov_beta = info.ldlt().solve(Eigen::MatrixXd::Identity(p, p));
  }
  fit.evaluations = m.evaluations;

  const VectorXd lower = m.pb->lower_bounds();
  for (size_t t = 0; t < m.pb->terms().size(); ++t) {
    const auto& lay = m.pb->terms()[t];
    const Eigen::MatrixXd T = m.pb->term_factor(fit.theta, t);
    fit.random.push_back({lay.group, lay.effects, lay.levels, T * T.transpose()});
  }
  for (Eigen::Index i = 0; i < k; ++i)
    if (lower(i) == 0 && fit.theta(i) < 1e-4) fit.singular = true;
  if (fit.singular)
    fit.warnings.push_back("boundary (singular) fit: a random-effects covariance matrix is singular (see lme4's ?isSingular)");
  return fit;
}

}  // namespace heritage::analysis::models
