// Two-way between-subjects ANOVA, Types I/II/III, checked against values the
// test computes by another route: Types I and II from row-level least
// squares with treatment (dummy) coding solved by Gaussian elimination in
// long double; Type III from the cell-means model's contrast hypotheses
// SS = (L mu)' (L D^-1 L')^-1 (L mu), D = diag(cell sizes). Neither route
// shares code with analysis/linear_model.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <sstream>

#include "analysis/anova.hpp"
#include "analysis/csv.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis {
namespace {

using LMatrix = std::vector<std::vector<long double>>;

struct Obs {
  int a, b;
  double y;
};

// Unbalanced 2 x 3 data: cell sizes 3,5,2 / 4,2,6.
std::vector<Obs> unbalanced() {
  const int sizes[2][3] = {{3, 5, 2}, {4, 2, 6}};
  const double base[2][3] = {{10, 14, 9}, {12, 11, 16}};
  std::vector<Obs> out;
  int k = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 3; ++b)
      for (int i = 0; i < sizes[a][b]; ++i) out.push_back({a, b, base[a][b] + ((k++ * 37) % 11) / 4.0 - 1.2});
  return out;
}

Dataset to_dataset(const std::vector<Obs>& obs, double offset = 0.0) {
  std::ostringstream csv;
  csv.precision(17);
  csv << "id,A,B,y\n";
  for (size_t i = 0; i < obs.size(); ++i)
    csv << "s" << i << ",a" << obs[i].a << ",b" << obs[i].b << "," << (obs[i].y + offset) << "\n";
  auto t = parse_csv(csv.str(), "twoway.csv");
  EXPECT_TRUE(t.ok());
  auto ds = dataset_from_csv(*t, DatasetSpec{"y", "id", {"A", "B"}, {}, NumericInput::exact_decimal});
  EXPECT_TRUE(ds.ok());
  return *ds;
}

// Residual SS of y on the dummy-coded columns given by `cols` (column
// builders evaluated per observation), by normal equations in long double.
long double rss(const std::vector<Obs>& obs, const std::vector<std::function<long double(const Obs&)>>& cols) {
  const size_t p = cols.size();
  LMatrix A(p, std::vector<long double>(p + 1, 0.0L));
  for (const auto& o : obs) {
    std::vector<long double> x(p);
    for (size_t j = 0; j < p; ++j) x[j] = cols[j](o);
    for (size_t i = 0; i < p; ++i) {
      for (size_t j = 0; j < p; ++j) A[i][j] += x[i] * x[j];
      A[i][p] += x[i] * o.y;
    }
  }
  for (size_t c = 0; c < p; ++c) {
    size_t piv = c;
    for (size_t r = c + 1; r < p; ++r)
      if (std::fabs(A[r][c]) > std::fabs(A[piv][c])) piv = r;
    std::swap(A[c], A[piv]);
    for (size_t r = 0; r < p; ++r) {
      if (r == c) continue;
      const long double f = A[r][c] / A[c][c];
      for (size_t k = c; k <= p; ++k) A[r][k] -= f * A[c][k];
    }
  }
  long double s = 0.0L;
  for (const auto& o : obs) {
    long double fit = 0.0L;
    for (size_t j = 0; j < p; ++j) fit += cols[j](o) * (A[j][p] / A[j][j]);
    s += (o.y - fit) * (o.y - fit);
  }
  return s;
}

using Col = std::function<long double(const Obs&)>;
const Col one = [](const Obs&) { return 1.0L; };
const Col a1 = [](const Obs& o) { return o.a == 1 ? 1.0L : 0.0L; };
const Col b1 = [](const Obs& o) { return o.b == 1 ? 1.0L : 0.0L; };
const Col b2 = [](const Obs& o) { return o.b == 2 ? 1.0L : 0.0L; };
const Col ab1 = [](const Obs& o) { return o.a == 1 && o.b == 1 ? 1.0L : 0.0L; };
const Col ab2 = [](const Obs& o) { return o.a == 1 && o.b == 2 ? 1.0L : 0.0L; };

// (L mu)' (L D^-1 L')^-1 (L mu) for L with up to 2 rows.
long double contrast_ss(const std::vector<std::vector<long double>>& L, const std::vector<long double>& mu,
                        const std::vector<long double>& n) {
  const size_t q = L.size();
  std::vector<long double> Lm(q, 0.0L);
  LMatrix M(q, std::vector<long double>(q, 0.0L));
  for (size_t i = 0; i < q; ++i)
    for (size_t c = 0; c < mu.size(); ++c) {
      Lm[i] += L[i][c] * mu[c];
      for (size_t j = 0; j < q; ++j) M[i][j] += L[i][c] * L[j][c] / n[c];
    }
  if (q == 1) return Lm[0] * Lm[0] / M[0][0];
  const long double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
  const long double i00 = M[1][1] / det, i11 = M[0][0] / det, i01 = -M[0][1] / det;
  return Lm[0] * (i00 * Lm[0] + i01 * Lm[1]) + Lm[1] * (i01 * Lm[0] + i11 * Lm[1]);
}

double ss_of(const AnovaTable& t, const std::string& name) {
  for (const auto& e : t.effects)
    if (e.name == name) return e.ss;
  ADD_FAILURE() << "no effect " << name;
  return 0.0;
}

class TwoWayTest : public testing::HeritageTest {};

TEST_F(TwoWayTest, TypesOneAndTwoMatchRowLevelDummyRegression) {
  const auto obs = unbalanced();
  const Dataset ds = to_dataset(obs);
  const long double r1 = rss(obs, {one});
  const long double ra = rss(obs, {one, a1});
  const long double rb = rss(obs, {one, b1, b2});
  const long double rab = rss(obs, {one, a1, b1, b2});
  const long double rfull = rss(obs, {one, a1, b1, b2, ab1, ab2});

  auto t1 = between_anova(ds, SsType::type1);
  ASSERT_TRUE(t1.ok()) << t1.error().message();
  EXPECT_NEAR(ss_of(*t1, "A"), static_cast<double>(r1 - ra), 1e-10);
  EXPECT_NEAR(ss_of(*t1, "B"), static_cast<double>(ra - rab), 1e-10);
  EXPECT_NEAR(ss_of(*t1, "A:B"), static_cast<double>(rab - rfull), 1e-10);
  EXPECT_NEAR(t1->strata[0].ss, static_cast<double>(rfull), 1e-10);
  EXPECT_EQ(t1->strata[0].df, 16.0);

  auto t2 = between_anova(ds, SsType::type2);
  ASSERT_TRUE(t2.ok());
  EXPECT_NEAR(ss_of(*t2, "A"), static_cast<double>(rb - rab), 1e-10);
  EXPECT_NEAR(ss_of(*t2, "B"), static_cast<double>(ra - rab), 1e-10);
  EXPECT_NEAR(ss_of(*t2, "A:B"), static_cast<double>(rab - rfull), 1e-10);
  // Unbalanced: Type I and II differ for A.
  EXPECT_GT(std::fabs(ss_of(*t1, "A") - ss_of(*t2, "A")), 1e-3);
}

TEST_F(TwoWayTest, TypeThreeMatchesCellMeansContrasts) {
  const auto obs = unbalanced();
  const Dataset ds = to_dataset(obs);
  std::vector<long double> sum(6, 0.0L), n(6, 0.0L);
  for (const auto& o : obs) {
    sum[static_cast<size_t>(o.a * 3 + o.b)] += o.y;
    n[static_cast<size_t>(o.a * 3 + o.b)] += 1.0L;
  }
  std::vector<long double> mu(6);
  for (size_t c = 0; c < 6; ++c) mu[c] = sum[c] / n[c];
  // Cells ordered (a0b0, a0b1, a0b2, a1b0, a1b1, a1b2).
  const long double t = 1.0L / 3.0L;
  const long double ssA = contrast_ss({{t, t, t, -t, -t, -t}}, mu, n);
  const long double ssB = contrast_ss({{0.5L, -0.5L, 0, 0.5L, -0.5L, 0}, {0.5L, 0, -0.5L, 0.5L, 0, -0.5L}}, mu, n);
  const long double ssAB = contrast_ss({{1, -1, 0, -1, 1, 0}, {1, 0, -1, -1, 0, 1}}, mu, n);
  auto t3 = between_anova(ds, SsType::type3);
  ASSERT_TRUE(t3.ok());
  EXPECT_NEAR(ss_of(*t3, "A"), static_cast<double>(ssA), 1e-10);
  EXPECT_NEAR(ss_of(*t3, "B"), static_cast<double>(ssB), 1e-10);
  EXPECT_NEAR(ss_of(*t3, "A:B"), static_cast<double>(ssAB), 1e-10);
  // F and p follow from SS and the residual.
  const auto& e = t3->effects[0];
  EXPECT_EQ(e.df1, 1.0);
  EXPECT_EQ(e.df2, 16.0);
  EXPECT_NEAR(e.F, e.ss / (t3->strata[0].ss / 16.0), 1e-12 * e.F);
  EXPECT_NEAR(e.partial_eta_sq, e.ss / (e.ss + t3->strata[0].ss), 1e-14);
}

TEST_F(TwoWayTest, BalancedDesignGivesTheSameSsForEveryType) {
  std::vector<Obs> obs;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 3; ++b)
      for (int i = 0; i < 4; ++i) obs.push_back({a, b, 3.0 * a + b * b + 0.25 * ((i * 7 + a + b) % 5)});
  const Dataset ds = to_dataset(obs);
  auto t1 = between_anova(ds, SsType::type1), t2 = between_anova(ds, SsType::type2), t3 = between_anova(ds, SsType::type3);
  ASSERT_TRUE(t1.ok() && t2.ok() && t3.ok());
  // Classical balanced formulas.
  double grand = 0, ma[2] = {0, 0}, mb[3] = {0, 0, 0}, mc[2][3] = {};
  for (const auto& o : obs) {
    grand += o.y / 24.0;
    ma[o.a] += o.y / 12.0;
    mb[o.b] += o.y / 8.0;
    mc[o.a][o.b] += o.y / 4.0;
  }
  double ssA = 0, ssB = 0, ssAB = 0;
  for (int a = 0; a < 2; ++a) ssA += 12.0 * (ma[a] - grand) * (ma[a] - grand);
  for (int b = 0; b < 3; ++b) ssB += 8.0 * (mb[b] - grand) * (mb[b] - grand);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 3; ++b) {
      const double d = mc[a][b] - ma[a] - mb[b] + grand;
      ssAB += 4.0 * d * d;
    }
  for (const auto* t : {&*t1, &*t2, &*t3}) {
    EXPECT_NEAR(ss_of(*t, "A"), ssA, 1e-11);
    EXPECT_NEAR(ss_of(*t, "B"), ssB, 1e-11);
    EXPECT_NEAR(ss_of(*t, "A:B"), ssAB, 1e-11);
  }
}

TEST_F(TwoWayTest, OffsetOfOneBillionChangesNothingWithExactInput) {
  const auto obs = unbalanced();
  auto t0 = between_anova(to_dataset(obs), SsType::type3);
  auto t9 = between_anova(to_dataset(obs, 1e9), SsType::type3);
  ASSERT_TRUE(t0.ok() && t9.ok());
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(t9->effects[i].ss, t0->effects[i].ss, 1e-9 * t0->effects[i].ss + 1e-12);
    EXPECT_NEAR(t9->effects[i].F, t0->effects[i].F, 1e-9 * t0->effects[i].F);
  }
}

TEST_F(TwoWayTest, EffectsAreNamedAsRNamesThem) {
  auto t = between_anova(to_dataset(unbalanced()), SsType::type3);
  ASSERT_TRUE(t.ok());
  ASSERT_EQ(t->effects.size(), 3u);
  EXPECT_EQ(t->effects[0].name, "A");
  EXPECT_EQ(t->effects[1].name, "B");
  EXPECT_EQ(t->effects[2].name, "A:B");
  EXPECT_EQ(t->effects[1].df1, 2.0);
  EXPECT_EQ(t->effects[2].df1, 2.0);
}

}  // namespace
}  // namespace heritage::analysis
