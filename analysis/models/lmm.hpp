// Linear mixed models fitted as lme4 fits them (Bates, Maechler, Bolker and
// Walker 2015, "Fitting Linear Mixed-Effects Models Using lme4", JSS 67(1)):
// y = X beta + Z b + e, b = Lambda(theta) u, u ~ N(0, sigma^2 I),
// e ~ N(0, sigma^2 I). For a given relative covariance factor theta the
// penalized least-squares problem is solved through the sparse Cholesky
// factor of Lambda' Z'Z Lambda + I (Eigen's SimplicialLDLT, fill-reducing
// AMD order) and the dense Cholesky factor RX of the fixed-effects part;
// sigma and beta are profiled out and the profiled deviance (REML criterion
// or -2 log-likelihood) is minimised over theta with NLopt's BOBYQA, as
// lme4's default lmer optimizer (nloptwrap) does. theta holds, for each
// random-effects term, the lower triangle of its factor column by column
// (diagonal entries bounded below by 0).
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>
#include <string>
#include <vector>

#include "analysis/models/model_frame.hpp"
#include "common/result.hpp"

namespace heritage::analysis::models {

// The penalized least-squares machinery of one model frame: everything
// that depends on theta is computed by solve().
class LmmProblem {
 public:
  struct TermLayout {
    std::string group;                 // "Subject", "g1:g2"
    std::vector<std::string> effects;  // "(Intercept)", "Days"
    size_t levels = 0;
    size_t first_column = 0;           // of Z (and of b): level l, effect j at first_column + l * effects.size() + j
    size_t first_theta = 0;
    size_t n_theta() const { return effects.size() * (effects.size() + 1) / 2; }
  };

  struct Solution {
    Eigen::VectorXd beta;
    Eigen::VectorXd b;                 // the conditional modes Lambda u
    double pwrss = 0;                  // penalized weighted residual sum of squares
    double ldL2 = 0;                   // log det(Lambda' Z'Z Lambda + I)
    double ldRX2 = 0;                  // log det(RX' RX)
    Eigen::MatrixXd RXtRX;             // RX' RX (X' V^-1 X times sigma^2)
  };

  // Bad input: a grouping factor with one level, or as many levels (times
  // effects) as observations, as lme4 refuses.
  static common::Result<std::shared_ptr<const LmmProblem>> create(const ModelFrame& frame);

  size_t n() const { return static_cast<size_t>(X_.rows()); }
  size_t p() const { return static_cast<size_t>(X_.cols()); }
  size_t q() const { return static_cast<size_t>(Z_.cols()); }
  size_t n_theta() const { return n_theta_; }
  const std::vector<TermLayout>& terms() const { return terms_; }
  const Eigen::MatrixXd& X() const { return X_; }
  const Eigen::SparseMatrix<double>& Z() const { return Z_; }
  const Eigen::SparseMatrix<double>& ZtZ() const { return ZtZ_; }
  const Eigen::MatrixXd& ZtX() const { return ZtX_; }

  Eigen::VectorXd initial_theta() const;  // 1 on the diagonals, 0 elsewhere
  Eigen::VectorXd lower_bounds() const;   // 0 on the diagonals, -inf elsewhere
  Eigen::SparseMatrix<double> lambda(const Eigen::VectorXd& theta) const;
  Eigen::MatrixXd term_factor(const Eigen::VectorXd& theta, size_t term) const;  // the term's lower-triangular block

  Solution solve(const Eigen::VectorXd& theta, bool want_modes = false) const;
  // The profiled criterion BOBYQA minimises: REML criterion or -2 log L.
  double objective(const Eigen::VectorXd& theta, bool reml) const { return objective(solve(theta), reml); }
  // The deviance at (theta, sigma), sigma not profiled (lmerTest's devfun_vp).
  double deviance(const Eigen::VectorXd& theta, double sigma, bool reml) const { return deviance(solve(theta), sigma, reml); }
  // sigma^2 (RX'RX)^-1 at theta (lmerTest's get_covbeta).
  Eigen::MatrixXd vcov_beta(const Eigen::VectorXd& theta, double sigma) const { return vcov_beta(solve(theta), sigma); }
  // The same from the solution at theta, so that callers evaluating several
  // of them (or several sigmas) at one theta solve once.
  double objective(const Solution& s, bool reml) const;
  double deviance(const Solution& s, double sigma, bool reml) const;
  Eigen::MatrixXd vcov_beta(const Solution& s, double sigma) const;

 private:
  LmmProblem() = default;
  Eigen::MatrixXd X_;
  Eigen::SparseMatrix<double> Z_, ZtZ_;
  Eigen::MatrixXd ZtX_, XtX_;
  Eigen::VectorXd beta0_;    // least-squares start; yc_ = y - X beta0, and the cross-products are of yc_
  Eigen::VectorXd yc_, Zty_, Xty_;
  std::vector<TermLayout> terms_;
  size_t n_theta_ = 0;
  // C = L R of sparse matrices with fixed patterns, as Eigen's conservative
  // sparse product computes it: the same products summed in the same order
  // (so the same bits) without its allocations and index sorting.
  struct ProductPlan {
    std::vector<int> target, lhs, rhs;  // C.value[target] = (or +=) L.value[lhs] * R.value[rhs]
    std::vector<char> first;            // 1: assign, 0: add
    static ProductPlan of(const Eigen::SparseMatrix<double>& L, const Eigen::SparseMatrix<double>& R,
                          const Eigen::SparseMatrix<double>& C);
    void run(const double* l, const double* r, double* c) const;
  };
  // solve()'s sparse matrices at the theta of the last solve, their patterns
  // fixed by create() (lambda() stores explicit zeros): Lambda, Lambda',
  // Lambda' Z'Z and A = Lambda' Z'Z Lambda + I, with the theta index of each
  // stored value of Lambda and Lambda'.
  struct Workspace {
    Eigen::SparseMatrix<double> Lambda, Lt, LtB, A;
    std::vector<int> lambda_theta, lt_theta;
    ProductPlan lt_b, ltb_l;
    std::vector<int> a_diagonal;        // the stored positions of the diagonal entries the product has
  };
  void set_lambda(const Eigen::VectorXd& theta) const;  // Lambda, Lt and A of ws_ at theta
  // The workspace and the symbolic factorisation, reused by every solve(): a problem is not for concurrent use.
  mutable Workspace ws_;
  mutable std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> ldlt_;
};

struct LmmOptions {
  bool reml = true;
  double ftol_abs = 1e-12;       // BOBYQA stopping rules (lme4's nloptwrap uses 1e-8 for both)
  double xtol_abs = 1e-10;
  int max_evaluations = 100000;
};

struct RandomTermFit {
  std::string group;
  std::vector<std::string> effects;
  size_t levels = 0;
  Eigen::MatrixXd covariance;    // sigma^2 T T'
};

struct LmmFit {
  std::shared_ptr<const LmmProblem> problem;
  bool reml = true;
  std::string response;
  std::vector<std::string> fixed_names;
  std::vector<int> term_of_column;     // fixed-effects column -> index into terms (-1: intercept)
  std::vector<Term> terms;             // the fixed-effects terms
  bool intercept = true;
  Eigen::VectorXd beta;
  Eigen::MatrixXd vcov_beta;
  Eigen::VectorXd theta;
  double sigma = 0;
  double criterion = 0;                // REML criterion or deviance (-2 log L)
  double loglik = 0;
  double aic = 0;
  double bic = 0;
  size_t n_parameters = 0;             // p + length(theta) + 1, as lme4 counts
  std::vector<RandomTermFit> random;
  int evaluations = 0;
  bool singular = false;
  std::vector<std::string> warnings;   // singular fit, convergence problems, dropped columns
};

common::Result<LmmFit> fit_lmm(const ModelFrame& frame, const LmmOptions& options = {});

}  // namespace heritage::analysis::models
