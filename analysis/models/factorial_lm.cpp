#include "analysis/models/factorial_lm.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace heritage::analysis::models {

std::vector<std::uint32_t> factorial_terms(size_t n_factors) {
  std::vector<std::uint32_t> terms;
  for (std::uint32_t m = 1; m < (1u << n_factors); ++m) terms.push_back(m);
  std::stable_sort(terms.begin(), terms.end(),
                   [](std::uint32_t a, std::uint32_t b) { return std::popcount(a) < std::popcount(b); });
  return terms;
}

std::string term_name(std::uint32_t term, const std::vector<Factor>& factors) {
  std::string name;
  for (size_t f = 0; f < factors.size(); ++f) {
    if (!(term & (1u << f))) continue;
    if (!name.empty()) name += ':';
    name += factors[f].name;
  }
  return name;
}

SequentialQr::SequentialQr(Eigen::MatrixXd A, std::vector<int> column_term) : qr_(std::move(A)) {
  const Eigen::Index m = qr_.rows();
  for (Eigen::Index j = 0; j < qr_.cols(); ++j) {
    const double original = qr_.col(j).norm();
    const auto k = static_cast<Eigen::Index>(kept_.size());
    // Apply the reflectors of the kept columns to column j.
    for (Eigen::Index r = 0; r < k; ++r) {
      const auto src = static_cast<Eigen::Index>(kept_[static_cast<size_t>(r)]);
      auto v = qr_.col(src).segment(r, m - r);
      auto a = qr_.col(j).segment(r, m - r);
      a -= beta_[static_cast<size_t>(r)] * v.dot(a) * v;
    }
    if (k >= m) continue;
    auto a = qr_.col(j).segment(k, m - k);
    const double norm = a.norm();
    if (original == 0.0 || norm < 1e-7 * original) continue;  // aliased with earlier columns
    const double alpha = a[0] >= 0 ? -norm : norm;
    a[0] -= alpha;
    beta_.push_back(2.0 / a.squaredNorm());
    kept_.push_back(static_cast<size_t>(j));
    kept_term_.push_back(column_term[static_cast<size_t>(j)]);
  }
}

Eigen::VectorXd SequentialQr::effects(Eigen::VectorXd y) const {
  const Eigen::Index m = qr_.rows();
  for (size_t r = 0; r < kept_.size(); ++r) {
    const auto ri = static_cast<Eigen::Index>(r);
    auto v = qr_.col(static_cast<Eigen::Index>(kept_[r])).segment(ri, m - ri);
    auto a = y.segment(ri, m - ri);
    a -= beta_[r] * v.dot(a) * v;
  }
  return y;
}

namespace {

// Sum-to-zero coding of one factor: level k < L-1 is e_k, the last is -1.
double contr_sum(std::uint32_t code, size_t column, size_t levels) {
  if (code + 1 == levels) return -1.0;
  return code == column ? 1.0 : 0.0;
}

// The model matrix (intercept, then each term's columns) and each column's
// term index (-1 for the intercept).
Eigen::MatrixXd model_matrix(const std::vector<Factor>& factors, const std::vector<std::uint32_t>& terms,
                             std::vector<int>& column_term) {
  const size_t n = factors.front().codes.size();
  std::vector<Eigen::VectorXd> cols;
  cols.push_back(Eigen::VectorXd::Ones(static_cast<Eigen::Index>(n)));
  column_term.assign(1, -1);
  for (size_t t = 0; t < terms.size(); ++t) {
    std::vector<Eigen::VectorXd> term_cols{Eigen::VectorXd::Ones(static_cast<Eigen::Index>(n))};
    for (size_t f = 0; f < factors.size(); ++f) {
      if (!(terms[t] & (1u << f))) continue;
      const size_t L = factors[f].levels.size();
      std::vector<Eigen::VectorXd> next;
      // R's order: the earlier factor's columns vary fastest.
      for (size_t c = 0; c + 1 < L; ++c)
        for (const auto& prev : term_cols) {
          Eigen::VectorXd v(static_cast<Eigen::Index>(n));
          for (size_t i = 0; i < n; ++i)
            v[static_cast<Eigen::Index>(i)] = prev[static_cast<Eigen::Index>(i)] * contr_sum(factors[f].codes[i], c, L);
          next.push_back(std::move(v));
        }
      term_cols = std::move(next);
    }
    for (auto& c : term_cols) {
      cols.push_back(std::move(c));
      column_term.push_back(static_cast<int>(t));
    }
  }
  Eigen::MatrixXd X(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(cols.size()));
  for (size_t j = 0; j < cols.size(); ++j) X.col(static_cast<Eigen::Index>(j)) = cols[j];
  return X;
}

double residual_ss(const Eigen::VectorXd& effects, size_t rank) {
  const auto r = static_cast<Eigen::Index>(rank);
  return effects.tail(effects.size() - r).squaredNorm();
}

}  // namespace

common::Result<FactorialModel> FactorialModel::make(const std::string& source, const std::vector<Factor>& factors,
                                                    const std::optional<SubjectIds>& subject) {
  if (factors.empty()) return common::bad_input(source, "", "no factor given");
  if (factors.size() > 8) return common::bad_input(source, factors[8].name, "at most eight factors");
  FactorialModel m;
  m.terms_ = factorial_terms(factors.size());
  std::vector<int> column_term;
  const Eigen::MatrixXd X = model_matrix(factors, m.terms_, column_term);
  const Eigen::Index n = X.rows();
  if (!subject) {
    Block full{"residual", {}, SequentialQr(X, column_term)};
    if (full.qr.rank() < static_cast<size_t>(X.cols()))
      return common::bad_input(source, term_name(m.terms_.back(), factors),
                               "empty cells: the full-factorial model has aliased coefficients");
    if (full.qr.rank() >= static_cast<size_t>(n))
      return common::bad_input(source, "", "no residual degrees of freedom (one observation per cell)");
    m.blocks_.push_back(std::move(full));
    for (size_t t = 0; t < m.terms_.size(); ++t) {
      std::vector<Eigen::Index> keep;
      std::vector<int> keep_term;
      int count = 0;
      for (Eigen::Index j = 0; j < X.cols(); ++j) {
        if (column_term[static_cast<size_t>(j)] == static_cast<int>(t)) {
          ++count;
          continue;
        }
        keep.push_back(j);
        keep_term.push_back(column_term[static_cast<size_t>(j)]);
      }
      m.reduced_.emplace_back(X(Eigen::all, keep), keep_term);
      m.term_columns_.push_back(count);
    }
    return m;
  }
  // Error(subject): rotate by the QR of (1, subject dummies).
  const size_t S = subject->size();
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n, static_cast<Eigen::Index>(S));
  E.col(0).setOnes();
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto s = subject->codes[static_cast<size_t>(i)];
    if (s > 0) E(i, static_cast<Eigen::Index>(s)) = 1.0;
  }
  m.error_qr_.emplace(E);
  const Eigen::MatrixXd QtX = m.error_qr_->householderQ().transpose() * X;
  struct Range {
    std::string name;
    Eigen::Index begin, end;
  };
  const std::vector<Range> ranges{{"(Intercept)", 0, 1},
                                  {subject->name, 1, static_cast<Eigen::Index>(S)},
                                  {"Within", static_cast<Eigen::Index>(S), n}};
  for (const auto& r : ranges) {
    if (r.end <= r.begin) continue;
    Block b{r.name, {}, {}};
    for (Eigen::Index i = r.begin; i < r.end; ++i) b.rows.push_back(i);
    const Eigen::MatrixXd A = QtX(b.rows, Eigen::all);
    std::vector<Eigen::Index> cols;
    std::vector<int> cols_term;
    for (Eigen::Index j = 0; j < A.cols(); ++j)
      if (A.col(j).squaredNorm() > 1e-5) {
        cols.push_back(j);
        cols_term.push_back(column_term[static_cast<size_t>(j)]);
      }
    b.qr = SequentialQr(A(Eigen::all, cols), cols_term);
    m.blocks_.push_back(std::move(b));
  }
  return m;
}

std::vector<TermTest> FactorialModel::test(const Eigen::VectorXd& y) const {
  std::vector<TermTest> out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!error_qr_) {
    const Block& full = blocks_.front();
    const Eigen::VectorXd eff = full.qr.effects(y);
    const double rss = residual_ss(eff, full.qr.rank());
    const double df_res = static_cast<double>(full.qr.rows() - full.qr.rank());
    for (size_t t = 0; t < terms_.size(); ++t) {
      const SequentialQr& red = reduced_[t];
      const double rss_t = residual_ss(red.effects(y), red.rank());
      TermTest tt;
      tt.term = terms_[t];
      tt.stratum = "residual";
      tt.df1 = term_columns_[t];
      tt.df2 = df_res;
      tt.ss = std::max(0.0, rss_t - rss);
      tt.ss_error = rss;
      tt.F = (tt.ss / tt.df1) / (rss / df_res);
      out.push_back(tt);
    }
    return out;
  }
  const Eigen::VectorXd qty = error_qr_->householderQ().transpose() * y;
  for (const Block& b : blocks_) {
    const Eigen::VectorXd eff = b.qr.effects(qty(b.rows));
    std::vector<double> ss(terms_.size(), 0.0), df(terms_.size(), 0.0);
    const auto& kt = b.qr.kept_terms();
    for (size_t k = 0; k < kt.size(); ++k) {
      if (kt[k] < 0) continue;  // the intercept
      const double e = eff[static_cast<Eigen::Index>(k)];
      ss[static_cast<size_t>(kt[k])] += e * e;
      df[static_cast<size_t>(kt[k])] += 1.0;
    }
    const double rss = residual_ss(eff, b.qr.rank());
    const double df_res = static_cast<double>(b.qr.rows() - b.qr.rank());
    for (size_t t = 0; t < terms_.size(); ++t) {
      if (df[t] == 0.0) continue;
      TermTest tt;
      tt.term = terms_[t];
      tt.stratum = b.name;
      tt.df1 = df[t];
      tt.df2 = df_res;
      tt.ss = ss[t];
      tt.ss_error = rss;
      tt.F = df_res > 0 ? (ss[t] / df[t]) / (rss / df_res) : nan;
      out.push_back(tt);
    }
  }
  return out;
}

}  // namespace heritage::analysis::models
