#include "analysis/models/kenward_roger.hpp"

#include <cmath>
#include <limits>

namespace heritage::analysis::models {

namespace {

using Eigen::Index;
using Eigen::MatrixXd;

// An n-row matrix held as Z F + X E (F: q x k, E: p x k), closed under V^-1.
struct NRows {
  MatrixXd F, E;
};

class Algebra {
 public:
  Algebra(const LmmFit& fit) : pr_(*fit.problem), s2_(fit.sigma * fit.sigma) {
    const auto& B = pr_.ZtZ();
    C_ = pr_.ZtX();
    XX_ = pr_.X().transpose() * pr_.X();
    const Eigen::SparseMatrix<double> Lambda = pr_.lambda(fit.theta);
    Eigen::SparseMatrix<double> A = Lambda.transpose() * B * Lambda;
    Eigen::SparseMatrix<double> I(A.rows(), A.cols());
    I.setIdentity();
    A += I;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    const MatrixXd Lt = MatrixXd(Lambda.transpose());
    H_ = Lambda * MatrixXd(ldlt.solve(Lt));  // Lambda (Lambda'Z'Z Lambda + I)^-1 Lambda'
  }

  // V^-1 (Z F + X E) = [Z (F - H (B F + C E)) + X E] / sigma^2
  NRows vinv(const NRows& r) const {
    NRows o;
    o.F = (r.F - H_ * zt(r)) / s2_;
    o.E = r.E / s2_;
    return o;
  }
  // Z' (Z F + X E)
  MatrixXd zt(const NRows& r) const { return pr_.ZtZ() * r.F + C_ * r.E; }
  // (Z F1 + X E1)' (Z F2 + X E2)
  MatrixXd cross(const NRows& a, const NRows& b) const {
    return a.F.transpose() * (pr_.ZtZ() * b.F) + a.F.transpose() * C_ * b.E + a.E.transpose() * C_.transpose() * b.F +
           a.E.transpose() * XX_ * b.E;
  }
  const MatrixXd& H() const { return H_; }
  double sigma2() const { return s2_; }

 private:
  const LmmProblem& pr_;
  double s2_;
  MatrixXd C_, XX_, H_;
};

double spur(const MatrixXd& m) { return m.trace(); }

MatrixXd pseudo_inverse(const MatrixXd& m) {
  Eigen::JacobiSVD<MatrixXd> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  const double tol = std::sqrt(std::numeric_limits<double>::epsilon()) * (s.size() ? s(0) : 0.0);
  MatrixXd inv = MatrixXd::Zero(m.cols(), m.rows());
  for (Index i = 0; i < s.size(); ++i)
    if (s(i) > tol) inv += svd.matrixV().col(i) * svd.matrixU().col(i).transpose() / s(i);
  return inv;
}

struct A12 {
  double A1 = 0, A2 = 0;
};

// pbkrtest's A1, A2 for the contrast L (Lb_ddf / .KR_adjust).
A12 a_terms(const KenwardRogerAdjustment& kr, const MatrixXd& L) {
  const MatrixXd Theta = L.transpose() * (L * kr.Phi * L.transpose()).ldlt().solve(L);
  const MatrixXd ThetaPhi = Theta * kr.Phi;
  std::vector<MatrixXd> u;
  for (const auto& P : kr.P) u.push_back(ThetaPhi * P * kr.Phi);
  A12 a;
  const size_t g = u.size();
  for (size_t i = 0; i < g; ++i)
    for (size_t j = i; j < g; ++j) {
      const double e = i == j ? 1.0 : 2.0;
      const double w = kr.W(static_cast<Index>(i), static_cast<Index>(j));
      a.A1 += e * w * spur(u[i]) * spur(u[j]);
      a.A2 += e * w * (u[i].array() * u[j].transpose().array()).sum();
    }
  return a;
}

double div_zero(double x, double y) { return (std::abs(x) < 1e-14 && std::abs(y) < 1e-14) ? 1.0 : x / y; }

struct KrDf {
  double df2 = 0, F_scaling = 1;
};

KrDf kr_df(const A12& a, double q) {
  const double B = (1 / (2 * q)) * (a.A1 + 6 * a.A2);
  const double g = ((q + 1) * a.A1 - (q + 4) * a.A2) / ((q + 2) * a.A2);
  const double c1 = g / (3 * q + 2 * (1 - g));
  const double c2 = (q - g) / (3 * q + 2 * (1 - g));
  const double c3 = (q + 2 - g) / (3 * q + 2 * (1 - g));
  double V0 = 1 + c1 * B;
  const double V1 = 1 - c2 * B;
  const double V2 = 1 - c3 * B;
  if (std::abs(V0) < 1e-10) V0 = 0;
  const double r = div_zero(1 - a.A2 / q, V1);
  const double rho = 1 / q * r * r * V0 / V2;
  KrDf d;
  d.df2 = 4 + (q + 2) / (q * rho - 1);
  d.F_scaling = std::abs(d.df2 - 2) < 1e-2 ? 1.0 : d.df2 * (1 - a.A2 / q) / (d.df2 - 2);
  return d;
}

}  // namespace

common::Result<KenwardRogerAdjustment> kenward_roger_adjustment(const LmmFit& fit) {
  if (!fit.reml)
    return common::bad_input("--df", "kenward-roger", "Kenward-Roger's method needs a REML fit (drop --ml)");
  const LmmProblem& pr = *fit.problem;
  const Algebra alg(fit);
  const auto p = static_cast<Index>(pr.p()), q = static_cast<Index>(pr.q());
  const double n = static_cast<double>(pr.n());
  const double s2 = alg.sigma2();
  KenwardRogerAdjustment kr;
  kr.Phi = fit.vcov_beta;

  // The derivative matrices G_r = Z E_r Z' (one per covariance entry of each term) and G = I for sigma^2.
  std::vector<Eigen::SparseMatrix<double>> E;
  for (const auto& t : pr.terms()) {
    const size_t m = t.effects.size();
    for (size_t j = 0; j < m; ++j)
      for (size_t i = j; i < m; ++i) {
        std::vector<Eigen::Triplet<double>> trip;
        for (size_t l = 0; l < t.levels; ++l) {
          const auto base = static_cast<Index>(t.first_column + l * m);
          trip.emplace_back(base + static_cast<Index>(i), base + static_cast<Index>(j), 1.0);
          if (i != j) trip.emplace_back(base + static_cast<Index>(j), base + static_cast<Index>(i), 1.0);
        }
        Eigen::SparseMatrix<double> e(q, q);
        e.setFromTriplets(trip.begin(), trip.end());
        E.push_back(std::move(e));
      }
  }
  const size_t g = E.size() + 1;  // the last is sigma^2

  NRows X_rows{MatrixXd::Zero(q, p), MatrixXd::Identity(p, p)};
  const NRows T = alg.vinv(X_rows);          // V^-1 X
  const MatrixXd ZtT = alg.zt(T);            // Z' V^-1 X
  std::vector<NRows> O(g), VO(g);
  for (size_t r = 0; r + 1 < g; ++r) O[r] = NRows{E[r] * ZtT, MatrixXd::Zero(p, p)};
  O[g - 1] = T;
  for (size_t r = 0; r < g; ++r) VO[r] = alg.vinv(O[r]);
  kr.P.resize(g);
  for (size_t r = 0; r < g; ++r) {
    const MatrixXd P = -alg.cross(O[r], T);
    kr.P[r] = (P + P.transpose()) / 2;
  }
  // Q[r][s] = O_r' V^-1 O_s for r <= s.
  std::vector<std::vector<MatrixXd>> Q(g, std::vector<MatrixXd>(g));
  for (size_t r = 0; r < g; ++r)
    for (size_t s = r; s < g; ++s) Q[r][s] = alg.cross(O[r], VO[s]);

  // Traces tr(G_r V^-1 G_s V^-1), with B = Z'Z kept sparse (block diagonal
  // for one grouping factor): no q x q x q product.
  const Eigen::SparseMatrix<double>& B = pr.ZtZ();
  const MatrixXd HB = alg.H() * B;
  const MatrixXd M = (MatrixXd(B) - B * HB) / s2;                 // Z' V^-1 Z
  const MatrixXd G1 = MatrixXd::Identity(q, q) - HB;
  const MatrixXd BG1 = B * G1;                                     // Z' V^-2 Z = G1' B G1 / sigma^4
  const double trV2 = (n - 2 * HB.trace() + (HB.array() * HB.transpose().array()).sum()) / (s2 * s2);
  // tr(E_r Z'V^-2 Z) over the stored entries of E_r.
  auto trace_E_N2 = [&](const Eigen::SparseMatrix<double>& e) {
    double t = 0;
    for (Index c = 0; c < e.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(e, c); it; ++it)
        t += it.value() * G1.col(it.row()).dot(BG1.col(c));
    return t / (s2 * s2);
  };
  std::vector<MatrixXd> EM;
  for (const auto& e : E) EM.push_back(e * M);
  MatrixXd K(g, g);
  for (size_t r = 0; r < g; ++r)
    for (size_t s = r; s < g; ++s) {
      double v;
      if (s + 1 < g) v = (EM[r].array() * EM[s].transpose().array()).sum();
      else if (r + 1 < g) v = trace_E_N2(E[r]);
      else v = trV2;
      K(static_cast<Index>(r), static_cast<Index>(s)) = K(static_cast<Index>(s), static_cast<Index>(r)) = v;
    }
  MatrixXd IE2(g, g);
  for (size_t i = 0; i < g; ++i) {
    const MatrixXd PhiPi = kr.Phi * kr.P[i];
    for (size_t j = i; j < g; ++j) {
      const double v = K(static_cast<Index>(i), static_cast<Index>(j)) - 2 * (kr.Phi.array() * Q[i][j].array()).sum() +
                       (PhiPi.array() * (kr.P[j] * kr.Phi).array()).sum();
      IE2(static_cast<Index>(i), static_cast<Index>(j)) = IE2(static_cast<Index>(j), static_cast<Index>(i)) = v;
    }
  }
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(IE2, Eigen::EigenvaluesOnly);
  kr.condition = es.eigenvalues().cwiseAbs().minCoeff();
  kr.W = kr.condition > 1e-10 ? MatrixXd(2 * IE2.inverse()) : MatrixXd(2 * pseudo_inverse(IE2));
  kr.W = (kr.W + kr.W.transpose()) / 2;
  MatrixXd U = MatrixXd::Zero(p, p);
  for (size_t i = 0; i + 1 < g; ++i)
    for (size_t j = i + 1; j < g; ++j)
      U += kr.W(static_cast<Index>(i), static_cast<Index>(j)) * (Q[i][j] - kr.P[i] * kr.Phi * kr.P[j]);
  U = MatrixXd(U + U.transpose());
  for (size_t i = 0; i < g; ++i)
    U += kr.W(static_cast<Index>(i), static_cast<Index>(i)) * (Q[i][i] - kr.P[i] * kr.Phi * kr.P[i]);
  kr.PhiA = kr.Phi + 2 * kr.Phi * U * kr.Phi;
  return kr;
}

ContrastTest kenward_roger_t(const LmmFit& fit, const KenwardRogerAdjustment& kr, const Eigen::RowVectorXd& L) {
  ContrastTest c;
  c.estimate = L * fit.beta;
  c.se = std::sqrt(static_cast<double>(L * kr.PhiA * L.transpose()));
  c.t = c.estimate / c.se;
  c.df = kr_df(a_terms(kr, MatrixXd(L)), 1.0).df2;
  return c;
}

FTest kenward_roger_f(const LmmFit& fit, const KenwardRogerAdjustment& kr, const Eigen::MatrixXd& L) {
  FTest f;
  Eigen::FullPivLU<MatrixXd> lu(L);
  const double q = static_cast<double>(lu.rank());
  const KrDf d = kr_df(a_terms(kr, L), q);
  const Eigen::VectorXd Lb = L * fit.beta;
  const double wald = Lb.dot((L * kr.PhiA * L.transpose()).ldlt().solve(Lb));
  f.df1 = q;
  f.df2 = d.df2;
  f.F_scaling = d.F_scaling;
  f.F = d.F_scaling * wald / q;
  return f;
}

}  // namespace heritage::analysis::models
