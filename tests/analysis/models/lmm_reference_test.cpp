// LMM fits and their t- and F-tests against R (lme4 1.1-31, lmerTest 3.1-3,
// pbkrtest 0.5.2): the values in tests/data/lmm/reference.json, written by
// tests/data/lmm/make_reference.R from the CSV files beside it (sleepstudy
// from lme4; carrots and ham from lmerTest, the data of lmerTest's own
// comparisons with SAS PROC MIXED).
//
// Tolerances: estimates and SEs 1e-6 relative; Satterthwaite and
// Kenward-Roger df 1e-4 relative. Both fits stop where BOBYQA's tolerances
// say (R: ftol_abs = xtol_abs = 1e-8; here 1e-12 and 1e-10), so the R fit's
// theta is itself only good to about 1e-6; that is what limits agreement.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "analysis/csv.hpp"
#include "analysis/models/formula.hpp"
#include "analysis/models/lmm.hpp"
#include "analysis/models/lmm_tests.hpp"
#include "analysis/models/model_frame.hpp"

namespace heritage::analysis::models {
namespace {

using nlohmann::json;

const std::string kDir = std::string(HERITAGE_SOURCE_DIR) + "/tests/data/lmm/";

json reference() {
  std::ifstream in(kDir + "reference.json");
  return json::parse(in);
}

const json& find_case(const json& all, const std::string& name) {
  for (const auto& c : all)
    if (c["name"] == name) return c;
  ADD_FAILURE() << "no case " << name;
  return all[0];
}

struct Fitted {
  DataFrame data;
  ModelFrame frame;
  LmmFit fit;
};

Fitted fit_case(const json& c) {
  Fitted f;
  auto table = read_csv(kDir + c["data"].get<std::string>());
  EXPECT_TRUE(table.ok());
  auto formula = parse_formula(c["formula"].get<std::string>());
  EXPECT_TRUE(formula.ok()) << formula.error().message();
  // jsonlite writes a one-element vector as a bare string.
  const json& fj = c["factors"];
  const auto factors = fj.is_string() ? std::vector<std::string>{fj.get<std::string>()} : fj.get<std::vector<std::string>>();
  auto data = data_frame_from_csv(*table, {}, factors);
  EXPECT_TRUE(data.ok());
  f.data = std::move(*data);
  auto frame = build_model_frame(*formula, f.data);
  EXPECT_TRUE(frame.ok()) << frame.error().message();
  f.frame = std::move(*frame);
  LmmOptions o;
  o.reml = c["reml"].get<bool>();
  auto fit = fit_lmm(f.frame, o);
  EXPECT_TRUE(fit.ok()) << fit.error().message();
  f.fit = std::move(*fit);
  return f;
}

// The largest relative difference per quantity, printed after each case.
std::map<std::string, double>& worst() {
  static std::map<std::string, double> w;
  return w;
}

void expect_rel(double got, double want, double tol, const std::string& what) {
  const double rel = std::abs(got - want) / std::max(std::abs(want), 1e-300);
  double& w = worst()[what.substr(what.rfind(' ') + 1)];
  w = std::max(w, rel);
  EXPECT_LE(rel, tol) << what << ": got " << got << ", R " << want;
}

void compare_case(const std::string& name, double est_tol = 1e-6, double df_tol = 1e-4) {
  worst().clear();
  struct Print {
    std::string name;
    ~Print() {
      std::cout << name << ": max relative difference to R";
      for (const auto& [k, v] : worst()) std::cout << " " << k << " " << v;
      std::cout << "\n";
    }
  } print{name};
  const json all = reference();
  const json& c = find_case(all, name);
  Fitted f = fit_case(c);
  expect_rel(f.fit.loglik, c["loglik"].get<double>(), 1e-9, name + " logLik");
  expect_rel(f.fit.aic, c["aic"].get<double>(), 1e-9, name + " AIC");
  expect_rel(f.fit.sigma, c["sigma"].get<double>(), est_tol, name + " sigma");
  for (const char* method : {"satterthwaite", "kenward_roger"}) {
    if (!c.contains(method)) continue;
    const DfMethod m = std::string(method) == "satterthwaite" ? DfMethod::satterthwaite : DfMethod::kenward_roger;
    auto tests = test_lmm(f.fit, f.frame, f.data, m);
    ASSERT_TRUE(tests.ok()) << tests.error().message();
    const json& ref = c[method];
    ASSERT_EQ(tests->fixed.size(), ref["fixed"].size()) << name;
    for (size_t i = 0; i < tests->fixed.size(); ++i) {
      const auto& r = ref["fixed"][i];
      const auto& g = tests->fixed[i];
      const std::string what = name + " " + method + " " + g.term;
      EXPECT_EQ(g.term, r["term"].get<std::string>());
      expect_rel(g.estimate, r["estimate"].get<double>(), est_tol, what + " estimate");
      expect_rel(g.se, r["se"].get<double>(), est_tol, what + " se");
      expect_rel(g.df, r["df"].get<double>(), df_tol, what + " df");
      expect_rel(g.t, r["t"].get<double>(), est_tol, what + " t");
    }
    ASSERT_EQ(tests->anova.size(), ref["anova"].size()) << name;
    for (size_t i = 0; i < tests->anova.size(); ++i) {
      const auto& r = ref["anova"][i];
      const auto& g = tests->anova[i];
      const std::string what = name + " " + method + " " + g.effect;
      EXPECT_EQ(g.effect, r["effect"].get<std::string>());
      EXPECT_EQ(g.df1, r["df1"].get<double>()) << what;
      expect_rel(g.df2, r["df2"].get<double>(), df_tol, what + " df2");
      expect_rel(g.F, r["F"].get<double>(), est_tol, what + " F");
    }
  }
}

// The issue's table row, to the digits it gives.
TEST(LmmReference, SleepstudyPublishedValues) {
  const json all = reference();
  Fitted f = fit_case(find_case(all, "sleepstudy"));
  EXPECT_NEAR(f.fit.loglik, -871.8141, 5e-5);
  auto tests = test_lmm(f.fit, f.frame, f.data, DfMethod::satterthwaite);
  ASSERT_TRUE(tests.ok());
  ASSERT_EQ(tests->fixed.size(), 2u);
  const auto& days = tests->fixed[1];
  EXPECT_EQ(days.term, "Days");
  EXPECT_NEAR(days.estimate, 10.467, 5e-4);
  EXPECT_NEAR(days.se, 1.546, 5e-4);
  EXPECT_NEAR(days.df, 17.0, 5e-2);
  EXPECT_NEAR(days.t, 6.771, 5e-4);
  EXPECT_TRUE(f.fit.warnings.empty());
  EXPECT_FALSE(f.fit.singular);
}

// lmerTest's own comparisons with SAS PROC MIXED (its tests/test_compare_sas.R),
// with the numbers and tolerances written there: R's all.equal(), the mean
// relative difference over the vector.
double mean_relative_difference(const std::vector<double>& target, const std::vector<double>& current) {
  double diff = 0, sum = 0;
  for (size_t i = 0; i < target.size(); ++i) {
    diff += std::abs(target[i] - current[i]);
    sum += std::abs(target[i]);
  }
  return diff / sum;
}

struct Published {
  DataFrame data;
  ModelFrame frame;
  LmmTests tests;
};

// lmer(formula, data = carrots) with Satterthwaite tests; the factors named
// in `sas_coded` get SAS's coding (contr.SAS: the last level is the
// reference), by moving their last level first.
Published carrots_published(const std::string& formula_text, const std::vector<std::string>& factors,
                            const std::vector<std::string>& sas_coded = {}) {
  Published out;
  auto table = read_csv(kDir + "carrots.csv");
  EXPECT_TRUE(table.ok());
  auto data = data_frame_from_csv(*table, {}, factors);
  EXPECT_TRUE(data.ok());
  out.data = std::move(*data);
  for (auto& c : out.data.columns) {
    if (std::find(sas_coded.begin(), sas_coded.end(), c.name) == sas_coded.end()) continue;
    const auto last = static_cast<std::int32_t>(c.levels.size()) - 1;
    std::rotate(c.levels.begin(), c.levels.end() - 1, c.levels.end());
    for (auto& code : c.codes)
      if (code >= 0) code = code == last ? 0 : code + 1;
  }
  auto formula = parse_formula(formula_text);
  EXPECT_TRUE(formula.ok());
  auto frame = build_model_frame(*formula, out.data);
  EXPECT_TRUE(frame.ok()) << frame.error().message();
  out.frame = std::move(*frame);
  auto fit = fit_lmm(out.frame);
  EXPECT_TRUE(fit.ok()) << fit.error().message();
  auto tests = test_lmm(*fit, out.frame, out.data, DfMethod::satterthwaite);
  EXPECT_TRUE(tests.ok());
  out.tests = std::move(*tests);
  return out;
}

TEST(LmmReference, CarrotsSasProcMixedPublished) {
  const Published m = carrots_published("Preference ~ sens2 * Frequency * Income + (1 + sens2 | Consumer)",
                                        {"Frequency", "Income"}, {"Frequency", "Income"});
  std::vector<double> p_anova, p_fixed;
  for (const auto& row : m.tests.anova) {
    p_anova.push_back(row.p.p);
    EXPECT_EQ(std::round(row.df2), 83) << row.effect;
  }
  for (const auto& row : m.tests.fixed) p_fixed.push_back(row.p.p);
  const std::vector<double> sas_anova{2e-5, 0.15512, 0.06939, 0.08223, 0.52459, 0.03119, 0.48344};
  const std::vector<double> sas_fixed{1e-10,    0.005061, 0.6865554, 0.342613, 0.129157, 0.088231, 0.846000,
                                      0.354472, 0.526318, 0.020646,  0.010188, 0.031242, 0.055356, 0.694689,
                                      0.099382, 0.28547,  0.977774,  0.855653, 0.427737, 0.321086, 0.417465,
                                      0.204385, 0.784437, 0.681434,  0.106180, 0.149122, 0.390870, 0.273686};
  ASSERT_EQ(p_anova.size(), sas_anova.size());
  ASSERT_EQ(p_fixed.size(), sas_fixed.size());
  EXPECT_LE(mean_relative_difference(sas_anova, p_anova), 1e-4);
  EXPECT_LE(mean_relative_difference(sas_fixed, p_fixed), 1e-4);
}

TEST(LmmReference, CarrotsTypeThreeFPublished) {
  const Published homesize = carrots_published("Preference ~ 0 + sens2 + Homesize + (1 + sens2 | Consumer)", {"Homesize"});
  const Published product = carrots_published("Preference ~ sens2 * Homesize * sens1 + (1 | Product)", {"Homesize"});
  auto F = [](const Published& m) {
    std::vector<double> f;
    for (const auto& row : m.tests.anova) f.push_back(row.F);
    return f;
  };
  const std::vector<double> homesize_F{54.8206, 4169.87};
  const std::vector<double> product_F{16.9140, 14.0010, .481148, 1.18144, .074201, .335177, 1.05946};
  ASSERT_EQ(F(homesize).size(), homesize_F.size());
  ASSERT_EQ(F(product).size(), product_F.size());
  EXPECT_LE(mean_relative_difference(homesize_F, F(homesize)), 1e-5);
  EXPECT_LE(mean_relative_difference(product_F, F(product)), 1e-4);
}

// A level whose slope covariate is 0 in every row has an empty column of Z
// (no diagonal entry of Z'Z): the fit is that of the same data with the
// column present, as lme4 would fit it (the penalty keeps that slope at 0).
TEST(LmmReference, SlopeCovariateZeroInALevel) {
  auto table = read_csv(kDir + "sleepstudy.csv");
  ASSERT_TRUE(table.ok());
  auto data = data_frame_from_csv(*table, {}, {});
  ASSERT_TRUE(data.ok());
  const DataColumn* subject = data->find("Subject");
  ASSERT_NE(subject, nullptr);
  auto set_days_of_308 = [&](double days) {
    for (auto& c : data->columns)
      if (c.name == "Days")
        for (size_t r = 0; r < data->rows; ++r)
          if (subject->is_factor ? subject->levels[static_cast<size_t>(subject->codes[r])] == "308" : subject->values[r] == 308)
            c.values[r] = days;
  };
  set_days_of_308(0);
  auto formula = parse_formula("Reaction ~ Days + (Days | Subject)");
  ASSERT_TRUE(formula.ok());
  auto frame = build_model_frame(*formula, *data);
  ASSERT_TRUE(frame.ok());
  auto fit = fit_lmm(*frame);
  ASSERT_TRUE(fit.ok()) << fit.error().message();
  auto tests = test_lmm(*fit, *frame, *data, DfMethod::satterthwaite);
  ASSERT_TRUE(tests.ok());
  // The same data with Subject 308's Days at 1e-150 instead of 0: a
  // stored, negligible column of Z.
  set_days_of_308(1e-150);
  auto frame2 = build_model_frame(*formula, *data);
  ASSERT_TRUE(frame2.ok());
  auto fit2 = fit_lmm(*frame2);
  ASSERT_TRUE(fit2.ok());
  EXPECT_NEAR(fit->loglik, fit2->loglik, 1e-9 * std::abs(fit2->loglik));
  for (Eigen::Index j = 0; j < fit->beta.size(); ++j) EXPECT_NEAR(fit->beta(j), fit2->beta(j), 1e-9 * std::abs(fit2->beta(j)));
  for (const auto& row : tests->fixed) EXPECT_TRUE(std::isfinite(row.df) && row.df > 0) << row.term;
}

TEST(LmmReference, Sleepstudy) { compare_case("sleepstudy"); }
TEST(LmmReference, SleepstudyUncorrelated) { compare_case("sleepstudy_uncorrelated"); }
TEST(LmmReference, SleepstudyMl) { compare_case("sleepstudy_ml"); }
TEST(LmmReference, CarrotsSasComparison) { compare_case("carrots_sas"); }
TEST(LmmReference, CarrotsNoIntercept) { compare_case("carrots_homesize"); }
TEST(LmmReference, CarrotsProduct) { compare_case("carrots_product"); }
TEST(LmmReference, HamAge) { compare_case("ham_age"); }
TEST(LmmReference, HamCrossed) { compare_case("ham_crossed"); }

}  // namespace
}  // namespace heritage::analysis::models
