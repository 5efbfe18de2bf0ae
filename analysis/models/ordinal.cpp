#include "analysis/models/ordinal.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "analysis/distributions.hpp"

namespace heritage::analysis::models {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The link's distribution function F, density f = F' and f'.
struct LinkValues {
  double F = 0.0, f = 0.0, df = 0.0;
};

LinkValues link_at(Link link, double z) {
  if (std::isinf(z)) return {z > 0 ? 1.0 : 0.0, 0.0, 0.0};
  if (link == Link::logit) {
    const double F = z >= 0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z));
    const double f = F * (1.0 - F);
    return {F, f, f * (1.0 - 2.0 * F)};
  }
  const double F = 0.5 * std::erfc(-z / std::sqrt(2.0));
  const double f = std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI);
  return {F, f, -z * f};
}

double link_quantile(Link link, double p) {
  if (link == Link::logit) return std::log(p / (1.0 - p));
  return -normal_quantile_upper(p);
}

// One row's contribution: log p and the per-row scalars of its derivatives
// with respect to the upper and lower linear predictors (see accumulate()).
struct RowTerms {
  double log_p = 0.0;
  double gu = 0.0, gl = 0.0;  // f(u)/p, f(l)/p
  double hu = 0.0, hl = 0.0;  // f'(u)/p, f'(l)/p
  bool valid = true;
};

RowTerms row_terms(Link link, double upper, double lower) {
  RowTerms r;
  const LinkValues U = link_at(link, upper);
  const LinkValues L = link_at(link, lower);
  const double p = U.F - L.F;
  if (!(p > 0.0)) {
    r.valid = false;
    return r;
  }
  r.log_p = std::log(p);
  r.gu = U.f / p;
  r.gl = L.f / p;
  r.hu = U.df / p;
  r.hl = L.df / p;
  return r;
}

// The problem both fits share: thresholds, X, response, and each row's
// extra offset in the linear predictor (the random effect in clmm).
struct Problem {
  const OrdinalData& data;
  Link link;
  size_t J = 0;  // categories
  size_t p = 0;  // columns of X
  size_t nth() const { return J - 1; }
  size_t npar() const { return nth() + p; }

  double upper(const Eigen::VectorXd& psi, std::uint32_t c, double eta) const {
    return c + 1 < J ? psi[c] - eta : kInf;
  }
  double lower(const Eigen::VectorXd& psi, std::uint32_t c, double eta) const {
    return c > 0 ? psi[c - 1] - eta : -kInf;
  }
};

// Negative log-likelihood of the clm, and when asked its gradient and
// Hessian with respect to (theta, beta). Returns +inf where some row has
// probability 0 (thresholds out of order).
double clm_nll(const Problem& pr, const Eigen::VectorXd& psi, const Eigen::VectorXd& offset,
               Eigen::VectorXd* grad, Eigen::MatrixXd* hess) {
  const auto& X = pr.data.X;
  const size_t n = pr.data.y.size();
  const size_t nth = pr.nth();
  const Eigen::VectorXd eta = X * psi.tail(pr.p) + offset;
  double nll = 0.0;
  Eigen::VectorXd w_bb;  // weights of x x' in the beta-beta block
  if (grad) grad->setZero(pr.npar());
  if (hess) {
    hess->setZero(pr.npar(), pr.npar());
    w_bb.setZero(static_cast<Eigen::Index>(n));
  }
  for (size_t i = 0; i < n; ++i) {
    const std::uint32_t c = pr.data.y[i];
    const RowTerms r = row_terms(pr.link, pr.upper(psi, c, eta[i]), pr.lower(psi, c, eta[i]));
    if (!r.valid) return kInf;
    nll -= r.log_p;
    if (!grad && !hess) continue;
    const double dg = r.gu - r.gl;
    if (grad) {
      if (c + 1 < pr.J) (*grad)[c] -= r.gu;
      if (c > 0) (*grad)[c - 1] += r.gl;
      grad->tail(pr.p) += dg * X.row(static_cast<Eigen::Index>(i)).transpose();
    }
    if (hess) {
      // The Hessian of -log p: -(hu a a' - hl b b' - d d') with a, b the
      // derivatives of the upper and lower predictors and d = gu a - gl b.
      auto& H = *hess;
      if (c + 1 < pr.J) H(c, c) -= r.hu - r.gu * r.gu;
      if (c > 0) H(c - 1, c - 1) -= -r.hl - r.gl * r.gl;
      if (c > 0 && c + 1 < pr.J) {
        H(c, c - 1) -= r.gu * r.gl;
        H(c - 1, c) -= r.gu * r.gl;
      }
      const auto x = X.row(static_cast<Eigen::Index>(i));
      for (size_t k = 0; k < pr.p; ++k) {
        const Eigen::Index col = static_cast<Eigen::Index>(nth + k);
        if (c + 1 < pr.J) {
          const double v = -(-r.hu + r.gu * dg) * x[static_cast<Eigen::Index>(k)];
          H(c, col) += v;
          H(col, c) += v;
        }
        if (c > 0) {
          const double v = -(r.hl - r.gl * dg) * x[static_cast<Eigen::Index>(k)];
          H(c - 1, col) += v;
          H(col, c - 1) += v;
        }
      }
      w_bb[static_cast<Eigen::Index>(i)] = -(r.hu - r.hl - dg * dg);
    }
  }
  if (hess && pr.p > 0)
    hess->bottomRightCorner(pr.p, pr.p) += X.transpose() * w_bb.asDiagonal() * X;
  return nll;
}

common::Status check_data(const OrdinalData& d) {
  const size_t n = d.y.size();
  if (d.categories.size() < 2)
    return common::bad_input(d.source, d.response, "an ordinal response needs at least two categories");
  if (static_cast<size_t>(d.X.rows()) != n || d.coefficient_names.size() != static_cast<size_t>(d.X.cols()))
    return common::failure(d.source, d.response, "design matrix and response differ in size");
  std::vector<size_t> count(d.categories.size(), 0);
  for (auto c : d.y) {
    if (c >= count.size()) return common::failure(d.source, d.response, "category index out of range");
    ++count[c];
  }
  for (size_t k = 0; k < count.size(); ++k)
    if (count[k] == 0)
      return common::bad_input(d.source, d.response,
                               "category '" + d.categories[k] + "' has no observation (its threshold is not identified)");
  if (d.X.cols() > 0) {
    Eigen::FullPivHouseholderQR<Eigen::MatrixXd> qr(d.X);
    if (qr.rank() < d.X.cols())
      return common::bad_input(d.source, d.response, "the design matrix is rank deficient (aliased coefficients)");
  }
  return {};
}

Eigen::VectorXd start_values(const Problem& pr) {
  Eigen::VectorXd psi = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(pr.npar()));
  std::vector<double> count(pr.J, 0.0);
  for (auto c : pr.data.y) count[c] += 1.0;
  double cum = 0.0;
  const double n = static_cast<double>(pr.data.y.size());
  for (size_t k = 0; k + 1 < pr.J; ++k) {
    cum += count[k];
    psi[static_cast<Eigen::Index>(k)] = link_quantile(pr.link, cum / n);
  }
  return psi;
}

struct NewtonResult {
  Eigen::VectorXd psi;
  double nll = 0.0;
  Eigen::VectorXd grad;
  Eigen::MatrixXd hess;
  int iterations = 0;
  bool converged = false;
};

// Newton's method with step halving on the clm likelihood (the offset held).
NewtonResult newton_clm(const Problem& pr, Eigen::VectorXd psi, const Eigen::VectorXd& offset,
                        const OrdinalControl& ctl) {
  NewtonResult r;
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
  double f = clm_nll(pr, psi, offset, &g, &H);
  int it = 0;
  for (; it < ctl.max_iterations; ++it) {
    if (g.cwiseAbs().maxCoeff() < ctl.gradient_tolerance) {
      r.converged = true;
      break;
    }
    Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
    Eigen::VectorXd step;
    if (ldlt.info() == Eigen::Success && ldlt.isPositive() && (ldlt.vectorD().array() > 0).all()) {
      step = ldlt.solve(g);
    } else {
      // Not positive definite: shift the diagonal until it is.
      double lambda = 1e-6 * std::max(1.0, H.diagonal().cwiseAbs().maxCoeff());
      Eigen::MatrixXd Hs = H;
      for (int k = 0; k < 60; ++k) {
        Hs = H + lambda * Eigen::MatrixXd::Identity(H.rows(), H.cols());
        Eigen::LLT<Eigen::MatrixXd> llt(Hs);
        if (llt.info() == Eigen::Success) {
          step = llt.solve(g);
          break;
        }
        lambda *= 10.0;
      }
      if (step.size() == 0) break;
    }
    double f_new = kInf;
    Eigen::VectorXd psi_new;
    for (int halving = 0; halving < 60; ++halving) {
      psi_new = psi - step;
      f_new = clm_nll(pr, psi_new, offset, nullptr, nullptr);
      if (std::isfinite(f_new) && f_new <= f + 1e-12 * std::abs(f)) break;
      step *= 0.5;
    }
    if (!std::isfinite(f_new) || f_new > f + 1e-12 * std::abs(f)) break;  // no descent possible
    psi = psi_new;
    f = clm_nll(pr, psi, offset, &g, &H);
  }
  if (!r.converged && g.cwiseAbs().maxCoeff() < ctl.gradient_tolerance) r.converged = true;
  r.psi = psi;
  r.nll = f;
  r.grad = g;
  r.hess = H;
  r.iterations = it;
  return r;
}

std::vector<std::string> threshold_names(const std::vector<std::string>& cats) {
  std::vector<std::string> out;
  for (size_t k = 0; k + 1 < cats.size(); ++k) out.push_back(cats[k] + "|" + cats[k + 1]);
  return out;
}

// Fills thresholds, fixed rows, SEs and the Hessian's condition number.
void fill_coefficients(OrdinalFit& fit, const Problem& pr, const Eigen::VectorXd& psi,
                       const Eigen::MatrixXd& hess) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(hess);
  const auto ev = es.eigenvalues();
  fit.hessian_condition = ev.minCoeff() > 0 ? ev.maxCoeff() / ev.minCoeff() : kInf;
  Eigen::MatrixXd vcov;
  if (ev.minCoeff() > 0) {
    vcov = es.eigenvectors() * ev.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  } else {
    fit.warnings.push_back("the Hessian is not positive definite: standard errors are not available");
    vcov = Eigen::MatrixXd::Constant(hess.rows(), hess.cols(), std::numeric_limits<double>::quiet_NaN());
  }
  if (fit.hessian_condition > 1e8 && ev.minCoeff() > 0) {
    std::ostringstream s;
    s << "the Hessian is ill-conditioned (condition number " << fit.hessian_condition
      << "): the model may not be identifiable";
    fit.warnings.push_back(s.str());
  }
  const auto names = threshold_names(pr.data.categories);
  for (size_t k = 0; k < pr.nth(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    OrdinalCoefficient c{names[k], psi[i], std::sqrt(vcov(i, i)), 0.0, 1.0};
    c.z = c.estimate / c.se;
    c.p = normal_two_sided(c.z).p;
    fit.thresholds.push_back(c);
  }
  for (size_t k = 0; k < pr.p; ++k) {
    const auto i = static_cast<Eigen::Index>(pr.nth() + k);
    OrdinalCoefficient c{pr.data.coefficient_names[k], psi[i], std::sqrt(vcov(i, i)), 0.0, 1.0};
    c.z = c.estimate / c.se;
    c.p = normal_two_sided(c.z).p;
    fit.fixed.push_back(c);
  }
}

// ---- clmm: the Laplace approximation ------------------------------------

struct Groups {
  std::vector<std::vector<std::uint32_t>> rows;  // rows of each group
};

struct Laplace {
  const Problem& pr;
  const Groups& groups;
  mutable Eigen::VectorXd modes;  // warm starts of the conditional modes
  mutable long evaluations = 0;
  mutable bool inner_failed = false;
  int max_inner = 100;

  // -log of the Laplace-approximated marginal likelihood at
  // par = (theta, beta, log sd).
  double nll(const Eigen::VectorXd& par) const {
    ++evaluations;
    const size_t q = pr.npar();
    const Eigen::VectorXd psi = par.head(static_cast<Eigen::Index>(q));
    const double sd = std::exp(par[static_cast<Eigen::Index>(q)]);
    const Eigen::VectorXd eta = pr.data.X * psi.tail(pr.p);
    double total = 0.0;
    for (size_t g = 0; g < groups.rows.size(); ++g) {
      const auto& rows = groups.rows[g];
      // h(u) = sum log p_i(eta_i + sd u) - u^2 / 2, maximised by Newton.
      auto eval = [&](double u, double* d1, double* d2) {
        double h = -0.5 * u * u, h1 = -u, h2 = -1.0;
        for (auto i : rows) {
          const double e = eta[i] + sd * u;
          const std::uint32_t c = pr.data.y[i];
          const RowTerms r = row_terms(pr.link, pr.upper(psi, c, e), pr.lower(psi, c, e));
          if (!r.valid) return -kInf;
          const double dg = r.gu - r.gl;
          h += r.log_p;
          h1 -= sd * dg;
          h2 += sd * sd * (r.hu - r.hl - dg * dg);
        }
        if (d1) *d1 = h1;
        if (d2) *d2 = h2;
        return h;
      };
      double u = modes[static_cast<Eigen::Index>(g)];
      double h1 = 0.0, h2 = -1.0;
      double h = eval(u, &h1, &h2);
      if (!std::isfinite(h)) {
        u = 0.0;
        h = eval(u, &h1, &h2);
        if (!std::isfinite(h)) return kInf;
      }
      int it = 0;
      for (; it < max_inner; ++it) {
        double step = -h1 / h2;  // h2 < 0: both links are log-concave
        double u_new = u + step, h_new = -kInf, n1 = 0.0, n2 = -1.0;
        for (int halving = 0; halving < 50; ++halving) {
          h_new = eval(u_new, &n1, &n2);
          if (std::isfinite(h_new) && h_new >= h - 1e-14 * std::abs(h)) break;
          step *= 0.5;
          u_new = u + step;
        }
        if (!std::isfinite(h_new)) break;
        const bool small = std::abs(step) < 1e-13 * std::max(1.0, std::abs(u));
        u = u_new;
        h = h_new;
        h1 = n1;
        h2 = n2;
        if (small || std::abs(h1) < 1e-13) break;
      }
      if (it >= max_inner) inner_failed = true;
      modes[static_cast<Eigen::Index>(g)] = u;
      total += h - 0.5 * std::log(-h2);
    }
    return -total;
  }
};

// BOBYQA searches over the first threshold and the logs of the gaps
// between consecutive thresholds, so that every point it tries has ordered
// thresholds (crossed thresholds have no likelihood, and the 1e300 that
// stood for them stopped BOBYQA early where two categories are close).
struct OrderedSearch {
  const Laplace& lp;
  size_t thresholds = 0;
  Eigen::VectorXd to_par(const Eigen::VectorXd& z) const {
    Eigen::VectorXd par = z;
    for (size_t j = 1; j < thresholds; ++j) {
      const auto k = static_cast<Eigen::Index>(j);
      par[k] = par[k - 1] + std::exp(z[k]);
    }
    return par;
  }
  Eigen::VectorXd from_par(const Eigen::VectorXd& par) const {
    Eigen::VectorXd z = par;
    for (size_t j = 1; j < thresholds; ++j) {
      const auto k = static_cast<Eigen::Index>(j);
      z[k] = std::log(std::max(par[k] - par[k - 1], 1e-12));
    }
    return z;
  }
};

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;  // BOBYQA is derivative-free
  const auto* search = static_cast<const OrderedSearch*>(data);
  const Eigen::VectorXd z = Eigen::Map<const Eigen::VectorXd>(x, static_cast<Eigen::Index>(n));
  const double v = search->lp.nll(search->to_par(z));
  return std::isfinite(v) ? v : 1e300;
}

// Gradient (and, with hessian, the Hessian) of f by central differences
// with one Richardson step; H is left as it is without hessian.
void numeric_derivatives(const Laplace& lp, const Eigen::VectorXd& x, Eigen::VectorXd& g, Eigen::MatrixXd& H,
                         bool hessian) {
  const Eigen::Index n = x.size();
  g.setZero(n);
  auto f = [&](const Eigen::VectorXd& v) { return lp.nll(v); };
  const double f0 = hessian ? f(x) : 0.0;
  auto hessian_at = [&](double scale, Eigen::VectorXd& gg, Eigen::MatrixXd& HH) {
    gg.setZero(n);
    HH.setZero(n, n);
    std::vector<double> h(static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) h[static_cast<size_t>(i)] = scale * std::max(1.0, std::abs(x[i]));
    for (Eigen::Index i = 0; i < n; ++i) {
      const double hi = h[static_cast<size_t>(i)];
      Eigen::VectorXd xp = x, xm = x;
      xp[i] += hi;
      xm[i] -= hi;
      const double fp = f(xp), fm = f(xm);
      gg[i] = (fp - fm) / (2 * hi);
      if (!hessian) continue;
      HH(i, i) = (fp - 2 * f0 + fm) / (hi * hi);
      for (Eigen::Index j = 0; j < i; ++j) {
        const double hj = h[static_cast<size_t>(j)];
        Eigen::VectorXd a = x, b = x, c = x, d = x;
        a[i] += hi, a[j] += hj;
        b[i] += hi, b[j] -= hj;
        c[i] -= hi, c[j] += hj;
        d[i] -= hi, d[j] -= hj;
        HH(i, j) = HH(j, i) = (f(a) - f(b) - f(c) + f(d)) / (4 * hi * hj);
      }
    }
  };
  Eigen::VectorXd g1, g2;
  Eigen::MatrixXd H1, H2;
  hessian_at(2e-4, g1, H1);
  hessian_at(1e-4, g2, H2);
  g = (4.0 * g2 - g1) / 3.0;
  if (hessian) H = (4.0 * H2 - H1) / 3.0;
}

}  // namespace

const char* link_name(Link link) { return link == Link::logit ? "logit" : "probit"; }

common::Result<OrdinalFit> fit_clm(const OrdinalData& data, Link link, const OrdinalControl& control) {
  if (auto st = check_data(data); !st) return st.error();
  Problem pr{data, link, data.categories.size(), static_cast<size_t>(data.X.cols())};
  const Eigen::VectorXd offset = Eigen::VectorXd::Zero(data.X.rows());
  NewtonResult nr = newton_clm(pr, start_values(pr), offset, control);
  OrdinalFit fit;
  fit.model = "clm";
  fit.link = link;
  fit.n_observations = data.y.size();
  fit.iterations = nr.iterations;
  fit.loglik = -nr.nll;
  fit.aic = 2.0 * nr.nll + 2.0 * static_cast<double>(pr.npar());
  fit.max_abs_gradient = nr.grad.cwiseAbs().maxCoeff();
  if (!nr.converged) {
    std::ostringstream s;
    s << "clm did not converge: max |gradient| = " << fit.max_abs_gradient << " after " << nr.iterations
      << " Newton iterations";
    fit.warnings.push_back(s.str());
  }
  fill_coefficients(fit, pr, nr.psi, nr.hess);
  return fit;
}

common::Result<OrdinalFit> fit_clmm(const OrdinalData& data, Link link, const OrdinalControl& control) {
  if (auto st = check_data(data); !st) return st.error();
  if (data.group.size() != data.y.size() || data.group_levels.empty())
    return common::bad_input(data.source, data.group_name, "clmm needs a grouping factor for every row");
  Groups groups;
  groups.rows.resize(data.group_levels.size());
  for (size_t i = 0; i < data.group.size(); ++i) {
    if (data.group[i] >= groups.rows.size()) return common::failure(data.source, data.group_name, "group index out of range");
    groups.rows[data.group[i]].push_back(static_cast<std::uint32_t>(i));
  }
  if (groups.rows.size() < 2)
    return common::bad_input(data.source, data.group_name, "a random intercept needs at least two groups");
  Problem pr{data, link, data.categories.size(), static_cast<size_t>(data.X.cols())};
  const size_t q = pr.npar();
  // Start from the clm fit and sd = 1.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(data.X.rows());
  NewtonResult start = newton_clm(pr, start_values(pr), zero, control);
  Eigen::VectorXd par(static_cast<Eigen::Index>(q + 1));
  par.head(static_cast<Eigen::Index>(q)) = start.psi;
  par[static_cast<Eigen::Index>(q)] = 0.0;
  Laplace lp{pr, groups, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(groups.rows.size())), 0, false,
             control.max_iterations};

  nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, static_cast<unsigned>(q + 1));
  const OrderedSearch search{lp, pr.nth()};
  nlopt_set_min_objective(opt, nlopt_objective, const_cast<OrderedSearch*>(&search));
  nlopt_set_xtol_rel(opt, control.relative_x_tolerance);
  nlopt_set_ftol_rel(opt, 1e-15);
  nlopt_set_maxeval(opt, control.max_evaluations);
  std::vector<double> lb(q + 1, -HUGE_VAL), ub(q + 1, HUGE_VAL);
  lb[q] = -20.0;  // sd >= 2e-9: the boundary a zero variance ends on
  ub[q] = 10.0;
  nlopt_set_lower_bounds(opt, lb.data());
  nlopt_set_upper_bounds(opt, ub.data());
  std::vector<double> step(q + 1, 0.5);
  nlopt_set_initial_step(opt, step.data());
  const Eigen::VectorXd z0 = search.from_par(par);
  std::vector<double> x(z0.data(), z0.data() + z0.size());
  double fmin = 0.0;
  const nlopt_result rc = nlopt_optimize(opt, x.data(), &fmin);
  nlopt_destroy(opt);

  OrdinalFit fit;
  fit.model = "clmm";
  fit.link = link;
  fit.group_name = data.group_name;
  fit.n_groups = groups.rows.size();
  fit.n_observations = data.y.size();
  if (rc < 0) {
    fit.warnings.push_back("BOBYQA stopped with NLopt code " + std::to_string(static_cast<int>(rc)));
  } else if (rc == NLOPT_MAXEVAL_REACHED) {
    fit.warnings.push_back("BOBYQA reached its evaluation limit before converging");
  }
  par = search.to_par(Eigen::Map<Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())));
  // Polish with Newton steps on the numerical derivatives, then take the
  // Hessian for the standard errors at the final estimate.
  // The Hessian is taken again only if the polish moved the estimate.
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
  double f = lp.nll(par);
  numeric_derivatives(lp, par, g, H, true);
  double moved = 0.0;
  for (int it = 0; it < 5 && par[static_cast<Eigen::Index>(q)] > -19.0; ++it) {
    Eigen::LLT<Eigen::MatrixXd> llt(H);
    if (llt.info() != Eigen::Success) break;
    const Eigen::VectorXd cand = par - llt.solve(g);
    const double fc = lp.nll(cand);
    if (!(fc <= f)) break;
    const double step_size = (cand - par).cwiseAbs().maxCoeff();
    moved = std::max(moved, step_size);
    par = cand;
    f = fc;
    numeric_derivatives(lp, par, g, H, false);
    if (step_size < 1e-10) break;
  }
  if (moved > 1e-7) numeric_derivatives(lp, par, g, H, true);
  fit.iterations = static_cast<int>(lp.evaluations);
  if (lp.inner_failed) fit.warnings.push_back("the inner Newton iterations (conditional modes) did not all converge");
  fit.loglik = -f;
  fit.aic = 2.0 * f + 2.0 * static_cast<double>(q + 1);
  fit.max_abs_gradient = g.cwiseAbs().maxCoeff();
  fit.random_sd = std::exp(par[static_cast<Eigen::Index>(q)]);
  fit.random_variance = fit.random_sd * fit.random_sd;
  if (par[static_cast<Eigen::Index>(q)] <= -19.0) {
    fit.warnings.push_back("the random-intercept variance of " + data.group_name +
                           " is estimated at zero (a singular fit)");
    H = H.topLeftCorner(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(q)).eval();
  } else if (fit.max_abs_gradient > 1e-4) {
    std::ostringstream s;
    s << "clmm may not have converged: max |gradient| = " << fit.max_abs_gradient;
    fit.warnings.push_back(s.str());
  }
  fill_coefficients(fit, pr, par.head(static_cast<Eigen::Index>(q)), H);
  return fit;
}

}  // namespace heritage::analysis::models
