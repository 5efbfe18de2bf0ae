// Satterthwaite's degrees of freedom for contrasts of the fixed effects of
// an LMM, computed as lmerTest 3.1 computes them: the Hessian of the
// deviance over varpar = (theta, sigma) and the Jacobian of vcov(beta) over
// varpar, both by numDeriv's Richardson extrapolation (r = 4, v = 2) at
// steps of 1e-3 |x| + 1e-3: lmerTest's default steps (1e-4 |x|) are too
// small for a small theta, where rounding in the deviance then leaves
// percent-level errors in the Hessian and in the df (sleepstudy: 17.00 from
// lmerTest, 17.03 at these steps; see satterthwaite.cpp).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "analysis/models/lmm.hpp"

namespace heritage::analysis::models {

struct VarparCovariance {
  Eigen::VectorXd varpar;                 // (theta, sigma) at the fit
  Eigen::MatrixXd hessian;                // of the deviance over varpar
  Eigen::MatrixXd vcov_varpar;            // 2 H^+ over H's positive eigenvalues
  std::vector<Eigen::MatrixXd> jacobian;  // d vcov(beta) / d varpar[i]
  std::vector<std::string> warnings;      // negative or near-zero eigenvalues of H
};

VarparCovariance varpar_covariance(const LmmFit& fit);

struct ContrastTest {
  double estimate = 0, se = 0, df = 0, t = 0;
};
struct FTest {
  double F = 0, df1 = 0, df2 = 0;
  double F_scaling = 1;  // Kenward-Roger's scale (1 for Satterthwaite)
};

// L beta with Satterthwaite df (lmerTest's contest1D).
ContrastTest satterthwaite_t(const LmmFit& fit, const VarparCovariance& v, const Eigen::RowVectorXd& L);
// The F-test of L beta = 0 (lmerTest's contestMD); df1 is the rank of L vcov(beta) L'.
FTest satterthwaite_f(const LmmFit& fit, const VarparCovariance& v, const Eigen::MatrixXd& L);

}  // namespace heritage::analysis::models
