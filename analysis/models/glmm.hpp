// Generalized linear mixed models fitted as lme4::glmer fits them (Bates,
// Maechler, Bolker and Walker 2015, JSS 67(1), section 5 of lme4's
// "glmer" documentation): binomial with the logit link and Poisson with the
// log link, eta = X beta + Z Lambda(theta) u, u ~ N(0, I).
//
// For given (theta, beta) penalized iteratively reweighted least squares
// (PIRLS, Newton steps with step halving on the convex penalized deviance
// -2 log p(y|u) + |u|^2) finds the conditional modes u; the deviance is
// then the Laplace approximation -2 log p(y|u) + |u|^2 + log det(L L')
// with L L' = Lambda' Z' W Z Lambda + I, or, with nAGQ > 1 and one scalar
// random-effects term, adaptive Gauss-Hermite quadrature per grouping level
// around the mode. The deviance is minimised over (theta, beta) together
// with NLopt's BOBYQA (lme4's nAGQ > 0 second stage; the start is the GLM
// fit and theta = 1 instead of lme4's nAGQ = 0 first stage). Standard
// errors come, as lme4's default vcov(), from the Hessian of the deviance
// in (theta, beta), by lme4's central differences (deriv12, step 1e-4):
// vcov(beta) = the beta block of (H/2)^-1; where that Hessian is not
// positive definite, from the PIRLS information (X'WX - X'WZL (LL')^-1
// L'Z'WX)^-1, with a warning.
//
// With nAGQ > 1 the deviance, as lme4's, is built from deviance residuals:
// it leaves out the saturated model's log-likelihood, so loglik and aic
// are lme4's numbers but not comparable with the Laplace fit's.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "analysis/models/lmm.hpp"
#include "analysis/models/model_frame.hpp"
#include "common/result.hpp"

namespace heritage::analysis::models {

enum class Family { binomial, poisson };
const char* family_name(Family f);  // "binomial", "poisson"

struct GlmmOptions {
  int nagq = 1;                      // 1: Laplace; > 1: adaptive Gauss-Hermite points (one scalar random effect)
  // Prior weights: for the binomial family the number of trials of each row,
  // with frame.y the proportion of successes (as glmer reads cbind(s, f));
  // empty: 1 for every row.
  std::vector<double> weights;
  double ftol_abs = 1e-12;           // BOBYQA stopping rules
  double xtol_abs = 1e-10;
  int max_evaluations = 100000;
};

struct GlmmFit {
  Family family = Family::binomial;
  int nagq = 1;
  std::string response;
  std::vector<std::string> fixed_names;
  Eigen::VectorXd beta;
  Eigen::MatrixXd vcov_beta;
  bool vcov_from_hessian = true;     // false: from the PIRLS information
  Eigen::VectorXd theta;
  std::vector<RandomTermFit> random; // covariance T T' (the scale is 1)
  double deviance = 0;               // the criterion minimised (lme4's -2 logLik)
  double loglik = 0;
  double aic = 0;
  double bic = 0;
  size_t n_parameters = 0;           // p + length(theta)
  size_t n = 0;
  int evaluations = 0;
  bool singular = false;
  std::vector<std::string> warnings;
};

// Bad input: no random-effects term, a response outside the family's range
// (binomial: proportions in [0, 1]; Poisson: counts >= 0), nAGQ > 1 with
// other than one scalar random-effects term, nAGQ < 1 or > 25.
common::Result<GlmmFit> fit_glmm(const ModelFrame& frame, Family family, const GlmmOptions& options = {});

}  // namespace heritage::analysis::models
