// Weighted least squares on cell means, the core of every ANOVA here: a
// model with only categorical predictors fits each cell's mean, so the sum
// of squares between two nested models follows from the cell means weighted
// by the cell sizes. CellContrast holds an orthonormal (weighted) basis of
// what the bigger model adds to the smaller one, built once per design and
// applied to as many responses as needed (one per within contrast). Columns
// are orthogonalised by modified Gram-Schmidt with re-orthogonalisation; a
// column that adds nothing (an empty cell makes interaction columns
// dependent) is dropped and lowers the df. Also the compensated (Neumaier)
// sum used throughout the module.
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

class CellContrast {
 public:
  // The model spanned by `base` against the one spanned by base and `extra`,
  // over cells with weights (cell sizes) `weights`.
  CellContrast(const DesignColumns& base, const DesignColumns& extra, std::span<const double> weights);

  size_t df() const { return extra_.size(); }  // rank(base + extra) - rank(base)

  // RSS(base) - RSS(base + extra) for cell means y: the weighted squared
  // length of y's projection on what extra adds. y is first freed of its
  // base part (twice), so a large common offset does not cancel.
  double ss(std::span<const double> y) const;

 private:
  std::vector<double> sqrt_w_;
  std::vector<std::vector<double>> base_, extra_;  // orthonormal in the weighted inner product
};

}  // namespace heritage::analysis
