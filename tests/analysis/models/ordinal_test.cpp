// Cumulative link models against R's ordinal package on its wine data
// (tests/data/wine.csv; reference values in tests/data/ordinal_reference.json,
// written by tests/data/ordinal_reference.R): clm(rating ~ temp + contact)
// with logit and probit links, and clmm(rating ~ temp + contact + (1|judge)).
// The row: tempwarm 2.5031020, contactyes 1.5277977, logLik -86.49192.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "analysis/csv.hpp"
#include "analysis/models/ordinal.hpp"
#include "analysis/models/ordinal_frame.hpp"
#include "analysis/models/ordinal_report.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis::models {
namespace {

using nlohmann::json;

// rating ~ temp + contact with R's treatment coding (tempwarm, contactyes).
OrdinalData wine_data() {
  auto table = read_csv(testing::data_dir() / "wine.csv");
  EXPECT_TRUE(table) << table.error().message();
  OrdinalData d;
  d.source = "wine.csv";
  d.response = "rating";
  d.categories = {"1", "2", "3", "4", "5"};
  const size_t n = table->rows();
  d.X.resize(static_cast<Eigen::Index>(n), 2);
  d.coefficient_names = {"tempwarm", "contactyes"};
  d.group_name = "judge";
  const size_t judge = *table->column("judge"), temp = *table->column("temp"), contact = *table->column("contact"),
               rating = *table->column("rating");
  for (size_t i = 0; i < n; ++i) {
    d.y.push_back(static_cast<std::uint32_t>(std::stoi(std::string(table->cell(i, rating))) - 1));
    d.X(static_cast<Eigen::Index>(i), 0) = table->cell(i, temp) == "warm" ? 1.0 : 0.0;
    d.X(static_cast<Eigen::Index>(i), 1) = table->cell(i, contact) == "yes" ? 1.0 : 0.0;
    const std::string j(table->cell(i, judge));
    auto it = std::find(d.group_levels.begin(), d.group_levels.end(), j);
    if (it == d.group_levels.end()) {
      d.group_levels.push_back(j);
      it = d.group_levels.end() - 1;
    }
    d.group.push_back(static_cast<std::uint32_t>(it - d.group_levels.begin()));
  }
  return d;
}

json reference() {
  std::ifstream in(testing::data_dir() / "ordinal_reference.json");
  return json::parse(in);
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// Compares estimates and SEs with relative tolerances, and logLik.
void expect_matches(const OrdinalFit& fit, const json& ref, double est_tol, double se_tol) {
  ASSERT_EQ(fit.thresholds.size(), ref["thresholds"].size());
  ASSERT_EQ(fit.fixed.size(), ref["fixed"].size());
  auto check = [&](const OrdinalCoefficient& c, const json& r) {
    EXPECT_EQ(c.term, r["term"].get<std::string>());
    EXPECT_LT(rel(c.estimate, r["estimate"]), est_tol) << c.term << " " << c.estimate;
    EXPECT_LT(rel(c.se, r["se"]), se_tol) << c.term << " se " << c.se;
  };
  for (size_t k = 0; k < fit.thresholds.size(); ++k) check(fit.thresholds[k], ref["thresholds"][k]);
  for (size_t k = 0; k < fit.fixed.size(); ++k) check(fit.fixed[k], ref["fixed"][k]);
  EXPECT_LT(rel(fit.loglik, ref["loglik"]), est_tol) << fit.loglik;
  EXPECT_LT(rel(fit.aic, ref["aic"]), est_tol) << fit.aic;
}

class OrdinalTest : public testing::HeritageTest {};

TEST_F(OrdinalTest, ClmLogitMatchesOrdinalWine) {
  auto fit = fit_clm(wine_data(), Link::logit);
  ASSERT_TRUE(fit) << fit.error().message();
  // The row, to the digits it gives.
  EXPECT_NEAR(fit->fixed[0].estimate, 2.5031020, 0.5e-7);
  EXPECT_NEAR(fit->fixed[1].estimate, 1.5277977, 0.5e-7);
  EXPECT_NEAR(fit->loglik, -86.49192, 0.5e-5);
  expect_matches(*fit, reference()["clm_logit"], 1e-6, 1e-6);
  EXPECT_TRUE(fit->warnings.empty());
  EXPECT_LT(fit->max_abs_gradient, 1e-9);
}

TEST_F(OrdinalTest, ClmProbitMatchesOrdinalWine) {
  auto fit = fit_clm(wine_data(), Link::probit);
  ASSERT_TRUE(fit) << fit.error().message();
  expect_matches(*fit, reference()["clm_probit"], 1e-6, 1e-6);
  EXPECT_TRUE(fit->warnings.empty());
}

TEST_F(OrdinalTest, ClmmLaplaceMatchesOrdinalWine) {
  for (const auto& [link, key] : {std::pair{Link::logit, "clmm_logit"}, std::pair{Link::probit, "clmm_probit"}}) {
    auto fit = fit_clmm(wine_data(), link);
    ASSERT_TRUE(fit) << fit.error().message();
    const json ref = reference()[key];
    // R's clmm stops at max |gradient| ~1e-5 (nlminb's defaults), which
    // limits the agreement of the estimates to about 1e-5 relative.
    expect_matches(*fit, ref, 2e-5, 1e-4);
    // The Laplace likelihood itself equals clmm's with its conditional modes
    // converged (gradTol = 1e-12).
    EXPECT_LT(rel(fit->loglik, reference()["clmm_tight_inner_loglik"][link_name(link)]), 1e-9) << key;
    EXPECT_LT(rel(fit->random_variance, ref["random"][0]["variance"]), 1e-4) << key;
    EXPECT_TRUE(fit->warnings.empty()) << fit->warnings.front();
  }
}

TEST_F(OrdinalTest, FormulaAndModelFrameGiveRsNamesAndFit) {
  auto table = read_csv(testing::data_dir() / "wine.csv");
  ASSERT_TRUE(table);
  auto frame = data_frame_from_csv(*table, {}, {});
  ASSERT_TRUE(frame) << frame.error().message();
  auto formula = parse_formula("rating ~ temp + contact + (1|judge)");
  ASSERT_TRUE(formula) << formula.error().message();
  auto d = ordinal_data(*formula, *frame);
  ASSERT_TRUE(d) << d.error().message();
  EXPECT_EQ(d->categories, (std::vector<std::string>{"1", "2", "3", "4", "5"}));
  EXPECT_EQ(d->coefficient_names, (std::vector<std::string>{"tempwarm", "contactyes"}));
  EXPECT_EQ(d->group_levels.size(), 9u);
  auto fit = fit_clmm(*d, Link::logit);
  ASSERT_TRUE(fit) << fit.error().message();
  const json j = to_json(*fit);
  EXPECT_EQ(j["thresholds"][0]["term"], "1|2");
  EXPECT_EQ(j["random"][0]["group"], "judge");
  EXPECT_LT(rel(j["loglik"].get<double>(), reference()["clmm_tight_inner_loglik"]["logit"]), 1e-9);
  EXPECT_EQ(ordinal_r_call(*formula, Link::logit),
            "ordinal::clmm(rating ~ temp + contact + (1 | judge), data = d, link = \"logit\")");
  auto slope = parse_formula("rating ~ temp + (contact|judge)");
  ASSERT_TRUE(slope);
  auto bad = ordinal_data(*slope, *frame);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message().find("random intercept"), std::string::npos);
}

TEST_F(OrdinalTest, BadInputIsNamed) {
  OrdinalData d = wine_data();
  for (auto& y : d.y)
    if (y == 4) y = 3;  // category 5 now has no observation
  auto fit = fit_clm(d, Link::logit);
  ASSERT_FALSE(fit);
  EXPECT_NE(fit.error().message().find("'5'"), std::string::npos);
  OrdinalData aliased = wine_data();
  aliased.X.col(1) = aliased.X.col(0);
  EXPECT_FALSE(fit_clm(aliased, Link::logit));
}

}  // namespace
}  // namespace heritage::analysis::models

namespace heritage::analysis::models {
namespace {

TEST(OrdinalCli, ModelFamilyOrdinalWritesClmmJson) {
  const std::string csv = (testing::data_dir() / "wine.csv").string();
  const std::string bin = testing::heritage_bin().string();
  auto r = testing::run_command(bin + " model --csv " + csv +
                                " --formula 'rating ~ temp + contact + (1|judge)' --family ordinal --format json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["model"], "clmm");
  EXPECT_EQ(j["fixed"][0]["term"], "tempwarm");
  EXPECT_NEAR(j["fixed"][0]["estimate"].get<double>(), 3.0630, 1e-4);
  auto clm = testing::run_command(bin + " model --csv " + csv +
                                  " --formula 'rating ~ temp + contact' --family ordinal --link probit");
  ASSERT_EQ(clm.exit_code, 0) << clm.output;
  EXPECT_NE(clm.output.find("contactyes"), std::string::npos);
  auto bad = testing::run_command(bin + " model --csv " + csv +
                                  " --formula 'rating ~ temp' --family ordinal --link cloglog");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--link"), std::string::npos);
}

}  // namespace
}  // namespace heritage::analysis::models
