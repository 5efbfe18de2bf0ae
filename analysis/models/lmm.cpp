#include "analysis/models/lmm.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace heritage::analysis::models {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

std::string nlopt_reason(nlopt_result r) {
  switch (r) {
    case NLOPT_MAXEVAL_REACHED: return "the evaluation limit was reached";
    case NLOPT_MAXTIME_REACHED: return "the time limit was reached";
    case NLOPT_ROUNDOFF_LIMITED: return "round-off limited the progress";
    case NLOPT_FAILURE: return "generic failure";
    case NLOPT_INVALID_ARGS: return "invalid arguments";
    case NLOPT_OUT_OF_MEMORY: return "out of memory";
    case NLOPT_FORCED_STOP: return "forced stop";
    default: return "code " + std::to_string(static_cast<int>(r));
  }
}

}  // namespace

common::Result<std::shared_ptr<const LmmProblem>> LmmProblem::create(const ModelFrame& frame) {
  std::shared_ptr<LmmProblem> pr(new LmmProblem());
  const auto n = static_cast<Eigen::Index>(frame.y.size());
  pr->X_ = frame.fixed.X;
  size_t column = 0;
  for (const auto& block : frame.random) {
    TermLayout t;
    t.group = block.group.label;
    t.effects = block.effects.names;
    t.levels = block.group.levels.size();
    t.first_column = column;
    t.first_theta = pr->n_theta_;
    const size_t q_t = t.effects.size() * t.levels;
    if (t.levels < 2)
      return common::bad_input(frame.source, t.group,
                               "the grouping factor '" + t.group + "' has only one level; a random effect needs two or more");
    if (t.levels >= static_cast<size_t>(n))
      return common::bad_input(frame.source, t.group,
                               "the grouping factor '" + t.group + "' has " + std::to_string(t.levels) +
                                   " levels for " + std::to_string(n) + " observations; it must have fewer levels than observations");
    if (q_t >= static_cast<size_t>(n))
      return common::bad_input(frame.source, t.group,
                               "the term " + block.term.text() + " has " + std::to_string(q_t) +
                                   " random effects for " + std::to_string(n) +
                                   " observations; the random-effects and residual variances are unidentifiable");
    column += q_t;
    pr->n_theta_ += t.n_theta();
    pr->terms_.push_back(std::move(t));
  }
  std::vector<Eigen::Triplet<double>> trip;
  for (size_t k = 0; k < frame.random.size(); ++k) {
    const auto& block = frame.random[k];
    const auto& t = pr->terms_[k];
    const size_t q_t = t.effects.size();
    for (Eigen::Index i = 0; i < n; ++i) {
      const size_t base = t.first_column + block.group.codes[static_cast<size_t>(i)] * q_t;
      for (size_t j = 0; j < q_t; ++j) {
        const double v = block.effects.X(i, static_cast<Eigen::Index>(j));
        if (v != 0) trip.emplace_back(i, static_cast<Eigen::Index>(base + j), v);
      }
    }
  }
  pr->Z_.resize(n, static_cast<Eigen::Index>(column));
  pr->Z_.setFromTriplets(trip.begin(), trip.end());
  pr->ZtZ_ = (pr->Z_.transpose() * pr->Z_).pruned();
  pr->ZtX_ = pr->Z_.transpose() * pr->X_;
  pr->XtX_ = pr->X_.transpose() * pr->X_;
  const Eigen::VectorXd& y = frame.y;
  pr->beta0_ = pr->X_.cols() > 0 ? Eigen::VectorXd(pr->XtX_.ldlt().solve(pr->X_.transpose() * y))
                                 : Eigen::VectorXd(0);
  const Eigen::VectorXd yc = pr->X_.cols() > 0 ? Eigen::VectorXd(y - pr->X_ * pr->beta0_) : y;
  pr->Zty_ = pr->Z_.transpose() * yc;
  pr->Xty_ = pr->X_.transpose() * yc;
  pr->yc_ = yc;

  // The workspace: the patterns, where each value of Lambda and Lambda' comes
  // from (a Lambda whose values are theta's indices), and the product plans.
  Workspace& w = pr->ws_;
  Eigen::VectorXd index(static_cast<Eigen::Index>(pr->n_theta_));
  for (Eigen::Index k = 0; k < index.size(); ++k) index(k) = static_cast<double>(k);
  w.Lambda = pr->lambda(index);
  w.Lt = w.Lambda.transpose();
  for (Eigen::Index i = 0; i < w.Lambda.nonZeros(); ++i) w.lambda_theta.push_back(static_cast<int>(w.Lambda.valuePtr()[i]));
  for (Eigen::Index i = 0; i < w.Lt.nonZeros(); ++i) w.lt_theta.push_back(static_cast<int>(w.Lt.valuePtr()[i]));
  w.LtB = w.Lt * pr->ZtZ_;
  const Eigen::SparseMatrix<double> product = w.LtB * w.Lambda;
  Eigen::SparseMatrix<double> I(product.rows(), product.cols());
  I.setIdentity();
  w.A = product + I;  // the pattern of A + I: the product's and the diagonal
  w.lt_b = ProductPlan::of(w.Lt, pr->ZtZ_, w.LtB);
  w.ltb_l = ProductPlan::of(w.LtB, w.Lambda, w.A);
  // A diagonal entry the product stores gets 1 added at each solve; one it
  // lacks (an effect whose column of Z is all zero, such as a slope on a
  // covariate that is 0 in every row of a level) is 1, and no plan writes it.
  auto position = [](const Eigen::SparseMatrix<double>& m, Eigen::Index j) -> const int* {
    const int* begin = m.innerIndexPtr() + m.outerIndexPtr()[j];
    const int* end = m.innerIndexPtr() + m.outerIndexPtr()[j + 1];
    const int* at = std::lower_bound(begin, end, static_cast<int>(j));
    return at != end && *at == j ? at : nullptr;
  };
  for (Eigen::Index j = 0; j < w.A.outerSize(); ++j) {
    const auto at = static_cast<int>(position(w.A, j) - w.A.innerIndexPtr());
    if (position(product, j)) w.a_diagonal.push_back(at);
    else w.A.valuePtr()[at] = 1.0;
  }
  return std::shared_ptr<const LmmProblem>(std::move(pr));
}

LmmProblem::ProductPlan LmmProblem::ProductPlan::of(const Eigen::SparseMatrix<double>& L,
                                                    const Eigen::SparseMatrix<double>& R,
                                                    const Eigen::SparseMatrix<double>& C) {
  // Eigen's conservative_sparse_sparse_product_impl: column j of C is the sum,
  // over the stored (k, j) of R in order, of column k of L times R(k, j).
  ProductPlan plan;
  std::vector<char> seen(static_cast<size_t>(L.rows()), 0);
  std::vector<int> touched;
  for (Eigen::Index j = 0; j < R.outerSize(); ++j) {
    const int* c_begin = C.innerIndexPtr() + C.outerIndexPtr()[j];
    const int* c_end = C.innerIndexPtr() + C.outerIndexPtr()[j + 1];
    for (int rb = R.outerIndexPtr()[j]; rb < R.outerIndexPtr()[j + 1]; ++rb) {
      const int k = R.innerIndexPtr()[rb];
      for (int la = L.outerIndexPtr()[k]; la < L.outerIndexPtr()[k + 1]; ++la) {
        const int i = L.innerIndexPtr()[la];
        plan.target.push_back(static_cast<int>(std::lower_bound(c_begin, c_end, i) - C.innerIndexPtr()));
        plan.lhs.push_back(la);
        plan.rhs.push_back(rb);
        plan.first.push_back(seen[static_cast<size_t>(i)] ? 0 : 1);
        if (!seen[static_cast<size_t>(i)]) touched.push_back(i);
        seen[static_cast<size_t>(i)] = 1;
      }
    }
    for (int i : touched) seen[static_cast<size_t>(i)] = 0;
    touched.clear();
  }
  return plan;
}

void LmmProblem::ProductPlan::run(const double* l, const double* r, double* c) const {
  for (size_t o = 0; o < target.size(); ++o) {
    const double x = l[lhs[o]] * r[rhs[o]];
    if (first[o]) c[target[o]] = x;
    else c[target[o]] += x;
  }
}

void LmmProblem::set_lambda(const Eigen::VectorXd& theta) const {
  Workspace& w = ws_;
  for (size_t i = 0; i < w.lambda_theta.size(); ++i) w.Lambda.valuePtr()[i] = theta(w.lambda_theta[i]);
  for (size_t i = 0; i < w.lt_theta.size(); ++i) w.Lt.valuePtr()[i] = theta(w.lt_theta[i]);
  w.lt_b.run(w.Lt.valuePtr(), ZtZ_.valuePtr(), w.LtB.valuePtr());
  w.ltb_l.run(w.LtB.valuePtr(), w.Lambda.valuePtr(), w.A.valuePtr());
  for (int d : w.a_diagonal) w.A.valuePtr()[d] += 1.0;
}

Eigen::VectorXd LmmProblem::initial_theta() const {
  Eigen::VectorXd th = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n_theta_));
  for (const auto& t : terms_) {
    size_t k = t.first_theta;
    for (size_t j = 0; j < t.effects.size(); ++j)
      for (size_t i = j; i < t.effects.size(); ++i, ++k)
        if (i == j) th(static_cast<Eigen::Index>(k)) = 1.0;
  }
  return th;
}

Eigen::VectorXd LmmProblem::lower_bounds() const {
  Eigen::VectorXd lb = initial_theta();
  for (Eigen::Index k = 0; k < lb.size(); ++k) lb(k) = lb(k) == 1.0 ? 0.0 : -std::numeric_limits<double>::infinity();
  return lb;
}

Eigen::MatrixXd LmmProblem::term_factor(const Eigen::VectorXd& theta, size_t term) const {
  const auto& t = terms_[term];
  const auto q_t = static_cast<Eigen::Index>(t.effects.size());
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(q_t, q_t);
  auto k = static_cast<Eigen::Index>(t.first_theta);
  for (Eigen::Index j = 0; j < q_t; ++j)
    for (Eigen::Index i = j; i < q_t; ++i) T(i, j) = theta(k++);
  return T;
}

Eigen::SparseMatrix<double> LmmProblem::lambda(const Eigen::VectorXd& theta) const {
  std::vector<Eigen::Triplet<double>> trip;
  for (size_t k = 0; k < terms_.size(); ++k) {
    const auto& t = terms_[k];
    const Eigen::MatrixXd T = term_factor(theta, k);
    const auto q_t = static_cast<Eigen::Index>(t.effects.size());
    for (size_t l = 0; l < t.levels; ++l) {
      const auto base = static_cast<Eigen::Index>(t.first_column + l * t.effects.size());
      for (Eigen::Index j = 0; j < q_t; ++j)
        for (Eigen::Index i = j; i < q_t; ++i) trip.emplace_back(base + i, base + j, T(i, j));  // zeros too: a fixed pattern
    }
  }
  Eigen::SparseMatrix<double> L(static_cast<Eigen::Index>(q()), static_cast<Eigen::Index>(q()));
  L.setFromTriplets(trip.begin(), trip.end());
  return L;
}

LmmProblem::Solution LmmProblem::solve(const Eigen::VectorXd& theta, bool want_modes) const {
  Solution s;
  set_lambda(theta);
  const Eigen::SparseMatrix<double>& Lambda = ws_.Lambda;
  const Eigen::SparseMatrix<double>& Lt = ws_.Lt;
  const Eigen::SparseMatrix<double>& A = ws_.A;
  // The pattern of A does not depend on theta, so the fill-reducing order
  // and symbolic factor are computed once.
  if (!ldlt_) {
    ldlt_ = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>();
    ldlt_->analyzePattern(A);
  }
  ldlt_->factorize(A);
  const auto& ldlt = *ldlt_;
  const Eigen::VectorXd D = ldlt.vectorD();
  const Eigen::ArrayXd inv_sqrt_D = D.array().sqrt().inverse();
  Eigen::VectorXd cu = ldlt.permutationP() * (Lt * Zty_);
  ldlt.matrixL().solveInPlace(cu);
  cu.array() *= inv_sqrt_D;
  Eigen::MatrixXd RZX = ldlt.permutationP() * (Lt * ZtX_);
  ldlt.matrixL().solveInPlace(RZX);
  RZX.array().colwise() *= inv_sqrt_D;
  s.RXtRX = XtX_ - RZX.transpose() * RZX;
  Eigen::LLT<Eigen::MatrixXd> rx(s.RXtRX);
  const Eigen::VectorXd cbeta = rx.matrixL().solve(Xty_ - RZX.transpose() * cu);
  const Eigen::VectorXd beta_c = rx.matrixU().solve(cbeta);
  s.beta = beta_c + beta0_;
  s.ldL2 = D.array().log().sum();
  s.ldRX2 = 0;
  for (Eigen::Index i = 0; i < s.RXtRX.rows(); ++i) s.ldRX2 += 2.0 * std::log(rx.matrixLLT()(i, i));
  Eigen::VectorXd v = (cu - RZX * beta_c).array() * inv_sqrt_D;
  ldlt.matrixU().solveInPlace(v);
  const Eigen::VectorXd u = ldlt.permutationPinv() * v;
  Eigen::VectorXd b = Lambda * u;
  // pwrss from the residuals, as lme4 computes it: at the minimiser over
  // (beta, u) rounding errors in the solution enter only to second order,
  // where yty - |cu|^2 - |cbeta|^2 would carry the cancellation error of
  // its terms (enough to spoil the finite-difference Hessian of the df).
  const Eigen::VectorXd r = yc_ - X_ * beta_c - Z_ * b;
  s.pwrss = r.squaredNorm() + u.squaredNorm();
  if (want_modes) s.b = std::move(b);
  return s;
}

double LmmProblem::objective(const Solution& s, bool reml) const {
  const double n_eff = static_cast<double>(reml ? n() - p() : n());
  double dev = s.ldL2 + n_eff * (1.0 + std::log(kTwoPi * s.pwrss / n_eff));
  if (reml) dev += s.ldRX2;
  return dev;
}

double LmmProblem::deviance(const Solution& s, double sigma, bool reml) const {
  const double s2 = sigma * sigma;
  double dev = s.ldL2 + s.pwrss / s2 + static_cast<double>(n()) * std::log(kTwoPi * s2);
  if (reml) dev += s.ldRX2 - static_cast<double>(p()) * std::log(kTwoPi * s2);
  return dev;
}

Eigen::MatrixXd LmmProblem::vcov_beta(const Solution& s, double sigma) const {
  const auto p_ = static_cast<Eigen::Index>(p());
  return sigma * sigma * s.RXtRX.llt().solve(Eigen::MatrixXd::Identity(p_, p_));
}

namespace {

struct ObjectiveData {
  const LmmProblem* problem = nullptr;
  bool reml = true;
  int evaluations = 0;
};

double nlopt_objective(unsigned k, const double* x, double* grad, void* data) {
  (void)grad;  // derivative-free
  auto* d = static_cast<ObjectiveData*>(data);
  ++d->evaluations;
  const Eigen::VectorXd theta = Eigen::Map<const Eigen::VectorXd>(x, static_cast<Eigen::Index>(k));
  return d->problem->objective(theta, d->reml);
}

// lme4's checkConv: the gradient scaled by the Hessian (central differences,
// step 1e-4) over the parameters that are not on their bound.
// f0: the criterion at theta.
void check_convergence(const LmmProblem& pr, const Eigen::VectorXd& theta, double f0, bool reml,
                       std::vector<std::string>& warnings) {
  const Eigen::VectorXd lb = pr.lower_bounds();
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < theta.size(); ++i)
    if (!(lb(i) == 0 && theta(i) < 1e-4)) free.push_back(i);
  const auto m = static_cast<Eigen::Index>(free.size());
  if (m == 0) return;
  const double h = 1e-4;
  Eigen::VectorXd g(m);
  Eigen::MatrixXd H(m, m);
  auto at = [&](Eigen::Index a, double da, Eigen::Index b, double db) {
    Eigen::VectorXd t = theta;
    t(free[static_cast<size_t>(a)]) += da;
    if (b >= 0) t(free[static_cast<size_t>(b)]) += db;
    return pr.objective(t, reml);
  };
  for (Eigen::Index i = 0; i < m; ++i) {
    const double fp = at(i, h, -1, 0), fm = at(i, -h, -1, 0);
    g(i) = (fp - fm) / (2 * h);
    H(i, i) = (fp - 2 * f0 + fm) / (h * h);
    for (Eigen::Index j = 0; j < i; ++j) {
      H(i, j) = H(j, i) = (at(i, h, j, h) - at(i, h, j, -h) - at(i, -h, j, h) + at(i, -h, j, -h)) / (4 * h * h);
    }
  }
  Eigen::LLT<Eigen::MatrixXd> llt(H);
  if (llt.info() != Eigen::Success) {
    warnings.push_back("Model is nearly unidentifiable: the Hessian of the profiled deviance is not positive definite");
    return;
  }
  const double scaled = llt.solve(g).cwiseAbs().maxCoeff();
  if (scaled > 0.002)
    warnings.push_back("Model failed to converge with max|grad| = " + fmt(scaled) + " (tol = 0.002)");
}

}  // namespace

common::Result<LmmFit> fit_lmm(const ModelFrame& frame, const LmmOptions& options) {
  if (frame.random.empty())
    return common::bad_input("--formula", "", "no random-effects term such as (1|participant): a mixed model needs one");
  auto created = LmmProblem::create(frame);
  if (!created) return created.error();
  LmmFit fit;
  fit.problem = std::move(*created);
  const LmmProblem& pr = *fit.problem;
  fit.reml = options.reml;
  fit.response = frame.response;
  fit.fixed_names = frame.fixed.names;
  fit.term_of_column = frame.fixed.term_of_column;
  fit.terms = frame.fixed.terms;
  fit.intercept = frame.fixed.intercept;
  if (options.reml && pr.n() <= pr.p())
    return common::bad_input(frame.source, "", "as many fixed effects as observations: REML is undefined");
  if (!frame.fixed.dropped.empty()) {
    std::string names;
    for (const auto& d : frame.fixed.dropped) names += (names.empty() ? "" : ", ") + d;
    fit.warnings.push_back("fixed-effect model matrix is rank deficient so dropping " +
                           std::to_string(frame.fixed.dropped.size()) + " column(s): " + names);
  }

  const auto k = static_cast<unsigned>(pr.n_theta());
  std::vector<double> x(k), lb(k);
  const Eigen::VectorXd th0 = pr.initial_theta(), lower = pr.lower_bounds();
  for (unsigned i = 0; i < k; ++i) {
    x[i] = th0(i);
    lb[i] = lower(i);
  }
  ObjectiveData data{&pr, options.reml, 0};
  nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, k);
  nlopt_set_min_objective(opt, nlopt_objective, &data);
  nlopt_set_lower_bounds(opt, lb.data());
  nlopt_set_ftol_abs(opt, options.ftol_abs);
  nlopt_set_xtol_abs1(opt, options.xtol_abs);
  nlopt_set_maxeval(opt, options.max_evaluations);
  double fmin = 0;
  const nlopt_result r = nlopt_optimize(opt, x.data(), &fmin);
  nlopt_destroy(opt);
  fit.evaluations = data.evaluations;
  if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED)
    return common::failure(frame.source, "", "the optimizer (BOBYQA) failed: " + nlopt_reason(r));
  if (r == NLOPT_MAXEVAL_REACHED || r == NLOPT_MAXTIME_REACHED || r == NLOPT_ROUNDOFF_LIMITED)
    fit.warnings.push_back("the optimizer stopped before converging: " + nlopt_reason(r));

  fit.theta = Eigen::Map<const Eigen::VectorXd>(x.data(), k);
  const LmmProblem::Solution s = pr.solve(fit.theta, true);
  const double n = static_cast<double>(pr.n()), p = static_cast<double>(pr.p());
  fit.sigma = std::sqrt(s.pwrss / (options.reml ? n - p : n));
  fit.beta = s.beta;
  fit.vcov_beta = pr.vcov_beta(s, fit.sigma);
  fit.criterion = pr.objective(s, options.reml);
  fit.loglik = -fit.criterion / 2;
  fit.n_parameters = pr.p() + pr.n_theta() + 1;
  fit.aic = fit.criterion + 2.0 * static_cast<double>(fit.n_parameters);
  fit.bic = fit.criterion + std::log(n) * static_cast<double>(fit.n_parameters);
  for (size_t t = 0; t < pr.terms().size(); ++t) {
    const auto& lay = pr.terms()[t];
    RandomTermFit rt;
    rt.group = lay.group;
    rt.effects = lay.effects;
    rt.levels = lay.levels;
    const Eigen::MatrixXd T = pr.term_factor(fit.theta, t);
    rt.covariance = fit.sigma * fit.sigma * T * T.transpose();
    fit.random.push_back(std::move(rt));
  }
  for (Eigen::Index i = 0; i < fit.theta.size(); ++i)
    if (lower(i) == 0 && fit.theta(i) < 1e-4) fit.singular = true;
  if (fit.singular) fit.warnings.push_back("boundary (singular) fit: a random-effects covariance matrix is singular (see lme4's ?isSingular)");
  check_convergence(pr, fit.theta, fit.criterion, options.reml, fit.warnings);
  return fit;
}

}  // namespace heritage::analysis::models
