// Mixed ANOVA (one between, one within factor), checked against the
// classical split-plot formulas computed here from cell and subject means,
// and the sphericity statistics against the double-centred covariance
// matrix route (Box / Greenhouse-Geisser) and a different contrast basis.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "analysis/anova.hpp"
#include "analysis/csv.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis {
namespace {

// y[s][j]: subject s, within level j; group[s].
struct Wide {
  std::vector<std::vector<double>> y;
  std::vector<int> group;
};

Wide make_wide(int groups, int per_group, int levels, unsigned seed) {
  Wide w;
  unsigned state = seed;
  auto next = [&] {
    state = state * 1103515245u + 12345u;
    return static_cast<double>((state >> 8) % 1000) / 100.0;  // 0.00 .. 9.99, exact in decimal
  };
  for (int g = 0; g < groups; ++g)
    for (int i = 0; i < per_group; ++i) {
      std::vector<double> row;
      const double subject_level = next();
      for (int j = 0; j < levels; ++j) row.push_back(20.0 + 2.0 * g + 1.5 * j * (g + 1) + subject_level + 0.5 * next() * (j + 1));
      w.y.push_back(row);
      w.group.push_back(g);
    }
  return w;
}

Dataset long_dataset(const Wide& w, const std::vector<std::pair<size_t, size_t>>& drop = {}) {
  std::ostringstream csv;
  csv.precision(17);
  csv << "participant,mode,material,y\n";
  for (size_t s = 0; s < w.y.size(); ++s)
    for (size_t j = 0; j < w.y[s].size(); ++j) {
      bool dropped = false;
      for (auto [ds, dj] : drop) dropped = dropped || (ds == s && dj == j);
      if (!dropped) csv << "p" << s << ",g" << w.group[s] << ",m" << j << "," << w.y[s][j] << "\n";
    }
  auto t = parse_csv(csv.str(), "mixed.csv");
  EXPECT_TRUE(t.ok());
  auto ds = dataset_from_csv(*t, DatasetSpec{"y", "participant", {"mode"}, {"material"}, NumericInput::exact_decimal});
  EXPECT_TRUE(ds.ok()) << ds.error().message();
  return *ds;
}

const Effect& effect(const AnovaTable& t, const std::string& name) {
  for (const auto& e : t.effects)
    if (e.name == name) return e;
  ADD_FAILURE() << "no effect " << name;
  return t.effects.front();
}

struct Classical {
  double ssA, ssS, ssB, ssAB, ssE;
};

// The textbook balanced split-plot decomposition.
Classical classical(const Wide& w, int groups, int levels) {
  const double n = static_cast<double>(w.y.size()) / groups;
  std::vector<double> mg(static_cast<size_t>(groups), 0.0), mj(static_cast<size_t>(levels), 0.0);
  std::vector<std::vector<double>> mgj(static_cast<size_t>(groups), std::vector<double>(static_cast<size_t>(levels), 0.0));
  double grand = 0.0, total = 0.0;
  const double N = static_cast<double>(w.y.size()) * levels;
  for (size_t s = 0; s < w.y.size(); ++s)
    for (int j = 0; j < levels; ++j) grand += w.y[s][static_cast<size_t>(j)] / N;
  for (size_t s = 0; s < w.y.size(); ++s)
    for (int j = 0; j < levels; ++j) {
      const double v = w.y[s][static_cast<size_t>(j)];
      mg[static_cast<size_t>(w.group[s])] += v / (n * levels);
      mj[static_cast<size_t>(j)] += v / (n * groups);
      mgj[static_cast<size_t>(w.group[s])][static_cast<size_t>(j)] += v / n;
      total += (v - grand) * (v - grand);
    }
  Classical c{};
  for (int g = 0; g < groups; ++g) c.ssA += n * levels * (mg[static_cast<size_t>(g)] - grand) * (mg[static_cast<size_t>(g)] - grand);
  for (int j = 0; j < levels; ++j) c.ssB += n * groups * (mj[static_cast<size_t>(j)] - grand) * (mj[static_cast<size_t>(j)] - grand);
  for (int g = 0; g < groups; ++g)
    for (int j = 0; j < levels; ++j) {
      const double d = mgj[static_cast<size_t>(g)][static_cast<size_t>(j)] - mg[static_cast<size_t>(g)] - mj[static_cast<size_t>(j)] + grand;
      c.ssAB += n * d * d;
    }
  double ss_subjects = 0.0;
  for (size_t s = 0; s < w.y.size(); ++s) {
    double m = 0.0;
    for (int j = 0; j < levels; ++j) m += w.y[s][static_cast<size_t>(j)] / levels;
    ss_subjects += levels * (m - grand) * (m - grand);
  }
  c.ssS = ss_subjects - c.ssA;
  c.ssE = total - ss_subjects - c.ssB - c.ssAB;
  return c;
}

class MixedTest : public testing::HeritageTest {};

TEST_F(MixedTest, BalancedTwoByThreeMatchesClassicalSplitPlot) {
  const Wide w = make_wide(2, 8, 3, 7);
  auto t = mixed_anova(long_dataset(w), SsType::type3);
  ASSERT_TRUE(t.ok()) << t.error().message();
  const Classical c = classical(w, 2, 3);
  const double tol = 1e-9;
  EXPECT_NEAR(effect(*t, "mode").ss, c.ssA, tol * c.ssA);
  EXPECT_NEAR(effect(*t, "material").ss, c.ssB, tol * c.ssB);
  EXPECT_NEAR(effect(*t, "mode:material").ss, c.ssAB, tol * c.ssAB);
  EXPECT_NEAR(t->strata[0].ss, c.ssS, tol * c.ssS);
  EXPECT_NEAR(t->strata[1].ss, c.ssE, tol * c.ssE);
  // Each effect has its own error term and df.
  EXPECT_EQ(effect(*t, "mode").df2, 14.0);
  EXPECT_EQ(effect(*t, "material").df2, 28.0);
  EXPECT_EQ(effect(*t, "mode:material").df1, 2.0);
  EXPECT_NEAR(effect(*t, "mode").F, (c.ssA / 1.0) / (c.ssS / 14.0), 1e-9 * effect(*t, "mode").F);
  EXPECT_NEAR(effect(*t, "material").F, (c.ssB / 2.0) / (c.ssE / 28.0), 1e-9 * effect(*t, "material").F);
  // ges (afex): SS / (SS + all error SS).
  EXPECT_NEAR(effect(*t, "material").ges, c.ssB / (c.ssB + c.ssS + c.ssE), 1e-12);
  EXPECT_NEAR(effect(*t, "mode").partial_eta_sq, c.ssA / (c.ssA + c.ssS), 1e-12);
}

TEST_F(MixedTest, SphericityMatchesCovarianceRouteAndAnotherBasis) {
  const int levels = 4;
  const Wide w = make_wide(2, 9, levels, 11);
  auto t = mixed_anova(long_dataset(w), SsType::type3);
  ASSERT_TRUE(t.ok());
  // Pooled within-group covariance of the levels (b x b), double-centred.
  const size_t b = levels;
  std::vector<std::vector<double>> mean(2, std::vector<double>(b, 0.0));
  std::vector<double> cnt(2, 0.0);
  for (size_t s = 0; s < w.y.size(); ++s) {
    cnt[static_cast<size_t>(w.group[s])] += 1.0;
    for (size_t j = 0; j < b; ++j) mean[static_cast<size_t>(w.group[s])][j] += w.y[s][j];
  }
  for (size_t g = 0; g < 2; ++g)
    for (size_t j = 0; j < b; ++j) mean[g][j] /= cnt[g];
  std::vector<std::vector<double>> S(b, std::vector<double>(b, 0.0));
  const double df = static_cast<double>(w.y.size()) - 2.0;
  for (size_t s = 0; s < w.y.size(); ++s)
    for (size_t i = 0; i < b; ++i)
      for (size_t j = 0; j < b; ++j)
        S[i][j] += (w.y[s][i] - mean[static_cast<size_t>(w.group[s])][i]) *
                   (w.y[s][j] - mean[static_cast<size_t>(w.group[s])][j]) / df;
  std::vector<double> row(b, 0.0), col(b, 0.0);
  double all = 0.0;
  for (size_t i = 0; i < b; ++i)
    for (size_t j = 0; j < b; ++j) {
      row[i] += S[i][j] / b;
      col[j] += S[i][j] / b;
      all += S[i][j] / (b * b);
    }
  double tr = 0.0, sq = 0.0;
  for (size_t i = 0; i < b; ++i)
    for (size_t j = 0; j < b; ++j) {
      const double c = S[i][j] - row[i] - col[j] + all;
      if (i == j) tr += c;
      sq += c * c;
    }
  const double gg = tr * tr / ((b - 1.0) * sq);
  const Effect& m = effect(*t, "material");
  ASSERT_TRUE(m.greenhouse_geisser.has_value());
  EXPECT_NEAR(m.greenhouse_geisser->epsilon, gg, 1e-10);
  EXPECT_NEAR(m.greenhouse_geisser->df1, 3.0 * gg, 1e-9);
  // Huynh-Feldt in the Lecoutre form car uses, capped at 1.
  const double n = static_cast<double>(w.y.size());
  const double hf = std::min(1.0, ((n - 2.0 + 1.0) * 3.0 * gg - 2.0) / (3.0 * (n - 2.0 - 3.0 * gg)));
  EXPECT_NEAR(m.huynh_feldt->epsilon, hf, 1e-10);
  EXPECT_GE(m.greenhouse_geisser->p.p, m.p.p);  // a correction never makes p smaller

  // Mauchly's W from polynomial contrasts orthonormalised here (another basis).
  std::vector<std::vector<double>> P;
  for (size_t k = 1; k < b; ++k) {
    std::vector<double> v(b);
    for (size_t j = 0; j < b; ++j) v[j] = std::pow(static_cast<double>(j), static_cast<double>(k));
    for (int pass = 0; pass < 2; ++pass) {
      double mean_v = 0.0;
      for (double x : v) mean_v += x / b;
      for (double& x : v) x -= mean_v;
      for (const auto& q : P) {
        double d = 0.0;
        for (size_t j = 0; j < b; ++j) d += q[j] * v[j];
        for (size_t j = 0; j < b; ++j) v[j] -= d * q[j];
      }
    }
    double norm = 0.0;
    for (double x : v) norm += x * x;
    for (double& x : v) x /= std::sqrt(norm);
    P.push_back(v);
  }
  const size_t p = b - 1;
  std::vector<std::vector<double>> T(p, std::vector<double>(p, 0.0));
  for (size_t k = 0; k < p; ++k)
    for (size_t l = 0; l < p; ++l)
      for (size_t i = 0; i < b; ++i)
        for (size_t j = 0; j < b; ++j) T[k][l] += P[k][i] * S[i][j] * P[l][j];
  // det of a 3x3
  const double det = T[0][0] * (T[1][1] * T[2][2] - T[1][2] * T[2][1]) - T[0][1] * (T[1][0] * T[2][2] - T[1][2] * T[2][0]) +
                     T[0][2] * (T[1][0] * T[2][1] - T[1][1] * T[2][0]);
  const double trT = T[0][0] + T[1][1] + T[2][2];
  const double W = det / std::pow(trT / 3.0, 3.0);
  ASSERT_EQ(t->sphericity.size(), 1u);
  EXPECT_NEAR(t->sphericity[0].W, W, 1e-10);
  EXPECT_GT(t->sphericity[0].p.p, 0.0);
  EXPECT_LE(t->sphericity[0].p.p, 1.0);
}

TEST_F(MixedTest, TwoLevelWithinFactorHasNoSphericityCorrection) {
  auto t = mixed_anova(long_dataset(make_wide(2, 5, 2, 3)), SsType::type3);
  ASSERT_TRUE(t.ok());
  EXPECT_TRUE(t->sphericity.empty());
  EXPECT_FALSE(effect(*t, "material").greenhouse_geisser.has_value());
}

TEST_F(MixedTest, SubjectsMissingAWithinLevelAreExcludedAndReported) {
  const Wide w = make_wide(2, 6, 3, 5);
  auto t = mixed_anova(long_dataset(w, {{1, 2}, {8, 0}}), SsType::type3);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->n_subjects, 10u);
  ASSERT_EQ(t->excluded.size(), 2u);
  EXPECT_EQ(t->excluded[0].subject, "p1");
  EXPECT_NE(t->excluded[0].reason.find("material=m2"), std::string::npos);
  EXPECT_EQ(t->excluded[1].subject, "p8");
  // The same as analysing the complete subjects only.
  Wide complete;
  for (size_t s = 0; s < w.y.size(); ++s)
    if (s != 1 && s != 8) {
      complete.y.push_back(w.y[s]);
      complete.group.push_back(w.group[s]);
    }
  auto c = mixed_anova(long_dataset(complete), SsType::type3);
  ASSERT_TRUE(c.ok());
  for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(t->effects[i].F, c->effects[i].F, 1e-9 * c->effects[i].F);
}

TEST_F(MixedTest, UnbalancedGroupsTypeThreeUsesUnweightedMeans) {
  Wide w = make_wide(2, 7, 2, 9);
  w.y.resize(11);  // 7 in g0, 4 in g1
  w.group.resize(11);
  auto t3 = mixed_anova(long_dataset(w), SsType::type3);
  auto t2 = mixed_anova(long_dataset(w), SsType::type2);
  ASSERT_TRUE(t3.ok() && t2.ok());
  // Type III for the within effect: the squared unweighted mean of the group
  // mean differences over its variance factor, computed directly.
  double dsum[2] = {0, 0}, cnt[2] = {0, 0}, within_total = 0.0;
  for (size_t s = 0; s < w.y.size(); ++s) {
    const double d = (w.y[s][0] - w.y[s][1]) / std::sqrt(2.0);
    dsum[w.group[s]] += d;
    cnt[w.group[s]] += 1.0;
    within_total += d * d;
  }
  const double u = (dsum[0] / cnt[0] + dsum[1] / cnt[1]) / 2.0;
  const double ss3 = u * u / ((1.0 / cnt[0] + 1.0 / cnt[1]) / 4.0);
  EXPECT_NEAR(effect(*t3, "material").ss, ss3, 1e-10 * ss3);
  // Type II (weighted) + interaction + error = the total within-subject SS.
  EXPECT_NEAR(effect(*t2, "material").ss + effect(*t2, "mode:material").ss + t2->strata[1].ss, within_total,
              1e-10 * within_total);
  EXPECT_GT(std::fabs(effect(*t3, "material").ss - effect(*t2, "material").ss), 1e-6);
}

TEST_F(MixedTest, ReplicateRowsAreAveraged) {
  auto t = parse_csv("participant,mode,material,y\np1,a,x,1\np1,a,x,3\np1,a,z,5\np2,a,x,2\np2,a,z,7\n"
                     "p3,b,x,4\np3,b,z,4\np4,b,x,6\np4,b,z,9\n",
                     "rep.csv");
  ASSERT_TRUE(t.ok());
  auto ds = dataset_from_csv(*t, DatasetSpec{"y", "participant", {"mode"}, {"material"}, NumericInput::exact_decimal});
  ASSERT_TRUE(ds.ok());
  auto r = mixed_anova(*ds, SsType::type3);
  ASSERT_TRUE(r.ok()) << r.error().message();
  ASSERT_FALSE(r->notes.empty());
  EXPECT_NE(r->notes[0].find("averaged"), std::string::npos);
  // p1 becomes (2, 5): material difference scores -3/sqrt2, -5/sqrt2, 0, -3/sqrt2.
  const double d[4] = {-3, -5, 0, -3};
  double total = 0.0;
  for (double x : d) total += x * x / 2.0;
  EXPECT_NEAR(effect(*r, "material").ss + effect(*r, "mode:material").ss + r->strata[1].ss, total, 1e-12);
}

TEST_F(MixedTest, SubjectInTwoGroupsIsBadInput) {
  auto t = parse_csv("participant,mode,material,y\np1,a,x,1\np1,b,z,5\np2,a,x,2\np2,a,z,7\n", "bad.csv");
  ASSERT_TRUE(t.ok());
  auto ds = dataset_from_csv(*t, DatasetSpec{"y", "participant", {"mode"}, {"material"}, NumericInput::exact_decimal});
  ASSERT_TRUE(ds.ok());
  auto r = mixed_anova(*ds, SsType::type3);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().exit_code(), 2);
  EXPECT_NE(r.error().message().find("line 3"), std::string::npos) << r.error().message();
}

}  // namespace
}  // namespace heritage::analysis
