// Least squares for a full-factorial design of categorical factors, built
// once and applied to many responses (the aligned rank transform fits one
// response per effect on the same design). Two analyses:
//  - no error strata: Type III tests with sum-to-zero coding, as
//    car::Anova(lm(y ~ A*B), type = 3) with contr.sum;
//  - Error(subject): R's aov with one error term. The response and the
//    design are rotated by the QR decomposition of (1, subject), split into
//    the subject stratum and the within stratum, and each stratum's effects
//    are sequential (Type I) sums of squares of the columns that are not
//    zero there, aliased columns dropped as LINPACK's dqrdc2 drops them.
// Terms are bitmasks over the factors, in R's order (main effects, then
// two-way interactions, ...; within an order, as A*B*C expands).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/dataset.hpp"
#include "common/result.hpp"

namespace heritage::analysis::models {

// The non-empty subsets of n factors as bitmasks in R's term order.
std::vector<std::uint32_t> factorial_terms(size_t n_factors);
std::string term_name(std::uint32_t term, const std::vector<Factor>& factors);

// Householder QR of a block's columns in order, a column dropped when its
// norm after the earlier reflections is below 1e-7 of its original norm.
class SequentialQr {
 public:
  SequentialQr() = default;
  SequentialQr(Eigen::MatrixXd A, std::vector<int> column_term);
  size_t rows() const { return static_cast<size_t>(qr_.rows()); }
  size_t rank() const { return kept_.size(); }
  // Q'y: the effects, one per row; the first rank() belong to kept columns.
  Eigen::VectorXd effects(Eigen::VectorXd y) const;
  const std::vector<int>& kept_terms() const { return kept_term_; }  // term of each kept column
 private:
  Eigen::MatrixXd qr_;             // reflectors below the diagonal of the kept columns
  std::vector<double> beta_;       // Householder scalars
  std::vector<size_t> kept_;       // original column index of each kept column
  std::vector<int> kept_term_;
};

struct TermTest {
  std::uint32_t term = 0;
  std::string stratum;   // "residual" (lm), the subject name or "Within" (aov)
  double df1 = 0.0, df2 = 0.0;
  double ss = 0.0, ss_error = 0.0;
  double F = 0.0;        // NaN where the stratum has no residual df
};

class FactorialModel {
 public:
  // factors: all crossed; subject: the Error() term, or none for lm.
  static common::Result<FactorialModel> make(const std::string& source, const std::vector<Factor>& factors,
                                             const std::optional<SubjectIds>& subject);
  // Every term's test for the response y (one row per term and stratum).
  std::vector<TermTest> test(const Eigen::VectorXd& y) const;
  const std::vector<std::uint32_t>& terms() const { return terms_; }
  bool strata() const { return !blocks_.empty() && blocks_.front().name != "residual"; }

 private:
  struct Block {
    std::string name;
    std::vector<Eigen::Index> rows;  // rows of the rotated problem in this stratum
    SequentialQr qr;
  };
  std::vector<std::uint32_t> terms_;
  // aov: the rotation Q of (1, subject); lm: none.
  std::optional<Eigen::HouseholderQR<Eigen::MatrixXd>> error_qr_;
  std::vector<Block> blocks_;                 // aov strata, or the full lm fit
  std::vector<SequentialQr> reduced_;         // lm: the fit without each term
  std::vector<int> term_columns_;             // lm: columns of each term
};

}  // namespace heritage::analysis::models
