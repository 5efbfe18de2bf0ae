// The hypothesis matrices of lmerTest's Type III ANOVA table
// (lmerTest::get_contrasts_type3 for treatment coding): the coefficients of
// each term's full indicator coding regressed on the model's columns, then
// made orthogonal to the columns of the terms that contain it, highest order
// first, with R's zapsmall() rounding at each step. A model with one term
// (or one column) gets lmerTest's Type I matrices instead (rows of the
// transposed Doolittle factor of X'X), as lmerTest does. The matrices
// matter beyond their row space: lmerTest's multi-df Satterthwaite df is
// built from the eigenvectors of L vcov(beta) L'.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "analysis/models/model_frame.hpp"

namespace heritage::analysis::models {

struct TermContrast {
  std::string term;   // the term's label ("a:b")
  Eigen::MatrixXd L;  // rows: hypotheses on the coefficients (columns of the fixed-effects design)
};

std::vector<TermContrast> type3_contrasts(const ModelFrame& frame, const DataFrame& data);

// R's zapsmall(x, digits = 7): rounds every entry to 7 significant digits of the largest.
Eigen::MatrixXd zapsmall(const Eigen::MatrixXd& x);

}  // namespace heritage::analysis::models
