// Weighted least squares on cell means, the core of the between-subjects
// ANOVA: a model with only categorical predictors fits each cell's mean, so
// all sums of squares between nested models follow from the cell means
// weighted by the cell sizes. Columns are orthogonalised by modified
// Gram-Schmidt with re-orthogonalisation; a column that adds nothing (an empty
// cell makes interaction columns dependent) is dropped and lowers the rank.
// Also the compensated (Neumaier) sum used throughout the module.
#pragma once

#include <span>
#include <vector>

namespace heritage::analysis {

// Neumaier's improvement of Kahan summation.
class CompensatedSum {
 public:
  void add(double x) {
    const double t = sum_ + x;
    if (abs_(sum_) >= abs_(x)) comp_ += (sum_ - t) + x;
    else comp_ += (x - t) + sum_;
    sum_ = t;
  }
  double value() const { return sum_ + comp_; }

 private:
  static double abs_(double v) { return v < 0 ? -v : v; }
  double sum_ = 0.0;
  double comp_ = 0.0;
};

// Columns of a design matrix over cells: columns[k][c] is column k at cell c.
using DesignColumns = std::vector<std::vector<double>>;

struct CellFit {
  std::vector<double> fitted_weighted;  // sqrt(w_c) * fitted_c
  size_t rank = 0;
};

// Fits y (cell means) on the columns with weights w (cell sizes).
CellFit fit_cells(const DesignColumns& columns, std::span<const double> weights, std::span<const double> y);

// Weighted squared distance between two fits: the SS between nested models.
double ss_between_fits(const CellFit& bigger, const CellFit& smaller);

}  // namespace heritage::analysis
