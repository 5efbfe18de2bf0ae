// Cumulative link models for an ordered response (issue 16 item 3), as R's
// ordinal::clm and ordinal::clmm: P(Y <= j | x) = F(theta_j - x'beta) with
// flexible thresholds theta_1 < ... < theta_{J-1} and a logit or probit link.
// clm is fitted by maximum likelihood with Newton's method on the analytic
// gradient and Hessian, halving the step until the likelihood improves, as
// clm does. clmm adds one random intercept per group, sd * u_g with u_g
// standard normal: the marginal likelihood is the Laplace approximation
// (each group's conditional mode found by Newton), maximised over the
// thresholds, beta and log(sd) with NLopt's BOBYQA. Standard errors come from
// the inverse Hessian of the negative log-likelihood (analytic for clm, by
// central differences of the Laplace likelihood for clmm).
//
// The core takes plain matrices: the design X without an intercept column
// (named columns, R's treatment coding is the caller's), the response as
// category indices 0..J-1, and for clmm the group index of each row. Bad
// input (a category with no observation, fewer than two categories, a
// rank-deficient X) returns an Error naming the field.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "common/result.hpp"

namespace heritage::analysis::models {

enum class Link { logit, probit };

struct OrdinalData {
  std::string source;                      // file name for messages
  std::string response;                    // the response column's name
  std::vector<std::string> categories;     // ordered response levels
  std::vector<std::uint32_t> y;            // category index of each row
  Eigen::MatrixXd X;                       // n x p, no intercept
  std::vector<std::string> coefficient_names;
  // For clmm: the group of each row (0..groups-1) and the groups' names.
  std::string group_name;
  std::vector<std::uint32_t> group;
  std::vector<std::string> group_levels;
};

struct OrdinalCoefficient {
  std::string term;   // "tempwarm"; thresholds are named "1|2", "2|3", ...
  double estimate = 0.0;
  double se = 0.0;
  double z = 0.0;
  double p = 1.0;
};

struct OrdinalFit {
  std::string model;    // "clm" or "clmm"
  Link link = Link::logit;
  std::vector<OrdinalCoefficient> thresholds;
  std::vector<OrdinalCoefficient> fixed;
  // clmm only: the random intercept's variance and sd.
  std::string group_name;
  double random_variance = 0.0;
  double random_sd = 0.0;
  size_t n_groups = 0;
  size_t n_observations = 0;
  double loglik = 0.0;
  double aic = 0.0;
  double max_abs_gradient = 0.0;  // at the returned estimate
  double hessian_condition = 0.0; // ratio of the largest to smallest eigenvalue (clm's cond.H)
  int iterations = 0;             // Newton iterations (clm); Laplace evaluations (clmm)
  std::vector<std::string> warnings;  // non-convergence, a singular Hessian, a zero variance
};

struct OrdinalControl {
  int max_iterations = 100;       // Newton iterations (clm) or inner Newton (clmm)
  double gradient_tolerance = 1e-10;
  int max_evaluations = 20000;    // BOBYQA evaluations (clmm)
  double relative_x_tolerance = 1e-12;
};

common::Result<OrdinalFit> fit_clm(const OrdinalData& data, Link link, const OrdinalControl& control = {});
common::Result<OrdinalFit> fit_clmm(const OrdinalData& data, Link link, const OrdinalControl& control = {});

const char* link_name(Link link);  // "logit" | "probit"

}  // namespace heritage::analysis::models
