#include "analysis/models/contrasts.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace heritage::analysis::models {

namespace {

// lmerTest's doolittle(): L U without pivoting, entries below 1e-6 zeroed.
Eigen::MatrixXd doolittle_lower(const Eigen::MatrixXd& x) {
  const Eigen::Index n = x.rows();
  const double eps = 1e-6;
  Eigen::MatrixXd L = Eigen::MatrixXd::Identity(n, n), U = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      U(i, j) = x(i, j);
      for (Eigen::Index k = 0; k < i; ++k) U(i, j) -= L(i, k) * U(k, j);
    }
    for (Eigen::Index j = i + 1; j < n; ++j) {
      L(j, i) = x(j, i);
      for (Eigen::Index k = 0; k < i; ++k) L(j, i) -= L(j, k) * U(k, i);
      L(j, i) = std::abs(U(i, i)) < eps ? 0.0 : L(j, i) / U(i, i);
    }
  }
  for (Eigen::Index i = 0; i < L.size(); ++i)
    if (std::abs(L.data()[i]) < eps) L.data()[i] = 0;
  return L;
}

std::vector<Eigen::Index> columns_of(const ModelFrame& f, int term) {
  std::vector<Eigen::Index> c;
  for (size_t j = 0; j < f.fixed.term_of_column.size(); ++j)
    if (f.fixed.term_of_column[j] == term) c.push_back(static_cast<Eigen::Index>(j));
  return c;
}

Eigen::MatrixXd select_columns(const Eigen::MatrixXd& m, const std::vector<Eigen::Index>& cols) {
  Eigen::MatrixXd out(m.rows(), static_cast<Eigen::Index>(cols.size()));
  for (size_t k = 0; k < cols.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = m.col(cols[k]);
  return out;
}

Eigen::MatrixXd nonzero_rows(const Eigen::MatrixXd& L) {
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < L.rows(); ++i)
    if (L.row(i).cwiseAbs().sum() > 1e-8) keep.push_back(i);
  Eigen::MatrixXd out(static_cast<Eigen::Index>(keep.size()), L.cols());
  for (size_t k = 0; k < keep.size(); ++k) out.row(static_cast<Eigen::Index>(k)) = L.row(keep[k]);
  return out;
}

bool is_numeric(const DataFrame& data, const std::string& v) {
  const DataColumn* c = data.find(v);
  return c && !c->is_factor;
}

// lmerTest's term_contain(): F2 has every variable of F1 and more, and the same numeric variables.
bool contains(const Term& f1, const Term& f2, const DataFrame& data) {
  const auto& a = f1.variables;
  const auto& b = f2.variables;
  for (const auto& v : a)
    if (std::find(b.begin(), b.end(), v) == b.end()) return false;
  if (b.size() <= a.size()) return false;
  std::vector<std::string> na, nb;
  for (const auto& v : a)
    if (is_numeric(data, v)) na.push_back(v);
  for (const auto& v : b)
    if (is_numeric(data, v)) nb.push_back(v);
  std::sort(na.begin(), na.end());
  std::sort(nb.begin(), nb.end());
  return na == nb;
}

}  // namespace

Eigen::MatrixXd zapsmall(const Eigen::MatrixXd& x) {
  const double mx = x.size() ? x.cwiseAbs().maxCoeff() : 0.0;
  const int digits = mx > 0 ? std::max(0, 7 - static_cast<int>(std::ceil(std::log10(mx)))) : 7;
  const double scale = std::pow(10.0, digits);
  return x.unaryExpr([scale](double v) { return std::round(v * scale) / scale; });
}

std::vector<TermContrast> type3_contrasts(const ModelFrame& frame, const DataFrame& data) {
  const DesignMatrix& d = frame.fixed;
  const Eigen::Index p = d.X.cols();
  std::vector<TermContrast> out;
  if (p <= 1 || d.terms.size() <= 1) {  // Type I, as lmerTest falls back to
    if (p == 0 || (p == 1 && d.intercept)) return out;
    const Eigen::MatrixXd Lt =
        p == 1 ? Eigen::MatrixXd::Ones(1, 1) : Eigen::MatrixXd(doolittle_lower(d.X.transpose() * d.X).transpose());
    for (size_t t = 0; t < d.terms.size(); ++t) {
      const auto rows = columns_of(frame, static_cast<int>(t));
      Eigen::MatrixXd L(static_cast<Eigen::Index>(rows.size()), p);
      for (size_t k = 0; k < rows.size(); ++k) L.row(static_cast<Eigen::Index>(k)) = Lt.row(rows[k]);
      out.push_back({d.terms[t].label(), L});
    }
    return out;
  }
  // The rank-deficient design: every term in full indicator coding (R's ~ 0 + term).
  std::vector<std::string> rd_names;
  std::vector<Eigen::MatrixXd> pieces;
  if (d.intercept) {
    rd_names.push_back("(Intercept)");
    pieces.push_back(Eigen::MatrixXd::Ones(d.X.rows(), 1));
  }
  for (const auto& term : d.terms) {
    TermList one;
    one.intercept = false;
    one.terms.push_back(term);
    auto m = design_matrix(one, data, frame.rows, false);
    if (!m) continue;  // every variable was found when the frame was built
    rd_names.insert(rd_names.end(), m->names.begin(), m->names.end());
    pieces.push_back(std::move(m->X));
  }
  Eigen::Index m_cols = 0;
  for (const auto& pc : pieces) m_cols += pc.cols();
  Eigen::MatrixXd rdX(d.X.rows(), m_cols);
  Eigen::Index at = 0;
  for (const auto& pc : pieces) {
    rdX.middleCols(at, pc.cols()) = pc;
    at += pc.cols();
  }
  // L = t(ginv(X) rdX): X has full column rank, so ginv(X) rdX is the least-squares solution.
  Eigen::MatrixXd L = zapsmall(d.X.colPivHouseholderQr().solve(rdX).transpose());  // m x p
  std::map<std::string, std::vector<Eigen::Index>> cols;
  for (size_t t = 0; t < d.terms.size(); ++t) cols[d.terms[t].label()] = columns_of(frame, static_cast<int>(t));
  // Highest order first (a stable order, as R's order(decreasing = TRUE)).
  std::vector<size_t> order(d.terms.size());
  for (size_t t = 0; t < order.size(); ++t) order[t] = t;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return d.terms[a].variables.size() > d.terms[b].variables.size(); });
  for (size_t t : order) {
    std::vector<Eigen::Index> container_cols;
    for (size_t u = 0; u < d.terms.size(); ++u)
      if (contains(d.terms[t], d.terms[u], data)) {
        const auto& c = cols[d.terms[u].label()];
        container_cols.insert(container_cols.end(), c.begin(), c.end());
      }
    if (container_cols.empty()) continue;
    const auto& own = cols[d.terms[t].label()];
    const Eigen::MatrixXd A = select_columns(L, container_cols);
    const Eigen::MatrixXd B = select_columns(L, own);
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    qr.setThreshold(1e-7);
    const Eigen::MatrixXd resid = zapsmall(B - A * qr.solve(B));
    for (size_t k = 0; k < own.size(); ++k) L.col(own[k]) = resid.col(static_cast<Eigen::Index>(k));
  }
  // Keep the rows of the model's own coefficients.
  Eigen::MatrixXd Lx(p, p);
  for (Eigen::Index j = 0; j < p; ++j) {
    const auto it = std::find(rd_names.begin(), rd_names.end(), d.names[static_cast<size_t>(j)]);
    Lx.row(j) = it == rd_names.end() ? Eigen::RowVectorXd::Zero(p) : Eigen::RowVectorXd(L.row(it - rd_names.begin()));
  }
  for (size_t t = 0; t < d.terms.size(); ++t) {
    const auto& own = cols[d.terms[t].label()];
    Eigen::MatrixXd Lt(static_cast<Eigen::Index>(own.size()), p);
    for (size_t k = 0; k < own.size(); ++k) Lt.row(static_cast<Eigen::Index>(k)) = Lx.col(own[k]).transpose();
    out.push_back({d.terms[t].label(), nonzero_rows(Lt)});
  }
  return out;
}

}  // namespace heritage::analysis::models
