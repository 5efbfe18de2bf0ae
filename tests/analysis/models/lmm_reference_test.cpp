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

#include <cmath>
#include <fstream>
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
  auto data = data_frame_from_csv(*table, {}, c["factors"].get<std::vector<std::string>>());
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

void expect_rel(double got, double want, double tol, const std::string& what) {
  EXPECT_LE(std::abs(got - want), tol * std::max(std::abs(want), 1e-300)) << what << ": got " << got << ", R " << want;
}

void compare_case(const std::string& name, double est_tol = 1e-6, double df_tol = 1e-4) {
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

// The table row, to the digits it gives.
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
