// Kenward and Roger's (1997) adjusted covariance of the fixed effects and
// their df and F scaling, computed as pbkrtest 0.5 computes them
// (vcovAdj, Lb_ddf, KRmodcomp) but without its dense n x n matrices: with
// V = Z Sigma_b Z' + sigma^2 I, every product pbkrtest forms (V^-1 X,
// G_r V^-1 X, traces of G_r V^-1 G_s V^-1) is reduced by the Woodbury
// identity to q x q and q x p algebra on Z'Z and Z'X (q random effects).
// The variance parameters are pbkrtest's: each term's covariance entries
// (lower triangle) and sigma^2. Needs a REML fit.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "analysis/models/lmm.hpp"
#include "analysis/models/satterthwaite.hpp"
#include "common/result.hpp"

namespace heritage::analysis::models {

struct KenwardRogerAdjustment {
  Eigen::MatrixXd Phi;             // vcov(beta)
  Eigen::MatrixXd PhiA;            // the adjusted covariance
  std::vector<Eigen::MatrixXd> P;  // -X' V^-1 G_r V^-1 X
  Eigen::MatrixXd W;               // 2 times the inverse expected information of the variance parameters
  double condition = 0;            // min |eigenvalue| of the information (pbkrtest's condi)
};

common::Result<KenwardRogerAdjustment> kenward_roger_adjustment(const LmmFit& fit);

// L beta with the adjusted standard error and pbkrtest's Lb_ddf df (lmerTest's summary with KR).
ContrastTest kenward_roger_t(const LmmFit& fit, const KenwardRogerAdjustment& kr, const Eigen::RowVectorXd& L);
// KRmodcomp's scaled F for L beta = 0 (F = F_scaling * Wald(PhiA) / q).
FTest kenward_roger_f(const LmmFit& fit, const KenwardRogerAdjustment& kr, const Eigen::MatrixXd& L);

}  // namespace heritage::analysis::models
