// Likelihood-ratio tests of the terms of a cumulative link (mixed) model
// (analysis/models/ordinal_lr.hpp) against R's anova(m0, m1) of ordinal's
// clm / clmm on the wine data (tests/data/wine.csv): rating ~ temp * contact
// + (1|judge), each term against the model without it (Type II), and the
// clm of rating ~ temp + contact. The reference values below are R 4.2.2,
// ordinal 2022.11.16, with clmm's modes and optimizer converged
// (clmm.control(gradTol = 1e-12, rel.tol = 1e-14, x.tol = 1e-14)); the
// cross-check runs the same in R at test time (skipped without Rscript and
// ordinal). Agreement: LR within 1e-5 (each log likelihood within about
// 1e-6 of the optimum, the precision of clmm's nlminb at those settings and of
// Heritage's BOBYQA and Newton polish), p within 1e-4 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "analysis/csv.hpp"
#include "analysis/models/ordinal_frame.hpp"
#include "analysis/models/ordinal_lr.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis::models {
namespace {

struct Reference {
  const char* term;
  double loglik, loglik_reduced, chisq, p;
};

// anova(clmm(rating ~ contact + (1|judge)), clmm(rating ~ temp + contact + (1|judge))), ...
constexpr Reference kWineClmm[] = {
    {"temp", -81.5654127768, -98.7972600599, 34.4636945663, 4.34276502e-09},
    {"contact", -81.5654127768, -88.738772395, 14.3467192364, 0.000152044409259},
    {"temp:contact", -81.535964023, -81.5654127768, 0.0588975074731, 0.80824703696},
};
// anova(clm(rating ~ temp), clm(rating ~ temp + contact)).
constexpr Reference kWineClm{"contact", -86.4919233656, -92.0134255224, 11.0430043135, 0.000890224809486};

DataFrame wine(const std::filesystem::path& csv) {
  auto table = read_csv(csv);
  EXPECT_TRUE(table) << table.error().message();
  auto frame = data_frame_from_csv(*table, {}, {"judge"});
  EXPECT_TRUE(frame) << frame.error().message();
  return std::move(*frame);
}

Formula formula(const char* text) {
  auto f = parse_formula(text);
  EXPECT_TRUE(f) << f.error().message();
  return *f;
}

void expect_matches(const OrdinalLrTest& t, const Reference& r, double chisq_tol) {
  SCOPED_TRACE(t.term);
  EXPECT_EQ(t.term, r.term);
  EXPECT_EQ(t.df, 1);
  EXPECT_NEAR(t.loglik, r.loglik, 1e-6);
  EXPECT_NEAR(t.loglik_reduced, r.loglik_reduced, 1e-6);
  EXPECT_NEAR(t.chisq, r.chisq, chisq_tol);
  EXPECT_NEAR(t.chisq, 2.0 * (t.loglik - t.loglik_reduced), 1e-12);
  EXPECT_EQ(t.p.kind, PValue::Kind::value);
  EXPECT_NEAR(t.p.p / r.p, 1.0, 1e-4);
  EXPECT_TRUE(t.warnings.empty()) << t.warnings.front();
}

class OrdinalLikelihoodRatio : public testing::HeritageTest {};

TEST_F(OrdinalLikelihoodRatio, ClmmTermsMatchOrdinalAnovaOnWine) {
  const DataFrame data = wine(testing::data_dir() / "wine.csv");
  const Formula f = formula("rating ~ temp * contact + (1|judge)");
  auto tests = ordinal_lr_tests(f, data, Link::logit);
  ASSERT_TRUE(tests) << tests.error().message();
  ASSERT_EQ(tests->size(), 3u);
  for (size_t k = 0; k < 3; ++k) expect_matches((*tests)[k], kWineClmm[k], 1e-5);
  // The models each test compares respect marginality.
  EXPECT_EQ((*tests)[0].model, "rating ~ temp + contact + (1 | judge)");
  EXPECT_EQ((*tests)[0].reduced, "rating ~ contact + (1 | judge)");
  EXPECT_EQ((*tests)[2].model, "rating ~ temp + contact + temp:contact + (1 | judge)");
  EXPECT_EQ((*tests)[2].reduced, "rating ~ temp + contact + (1 | judge)");
  // One term, named with its variables in another order.
  auto one = ordinal_lr_test(f, data, "contact:temp", Link::logit);
  ASSERT_TRUE(one) << one.error().message();
  EXPECT_EQ(one->term, "temp:contact");
  EXPECT_EQ(one->chisq, (*tests)[2].chisq);
  // The JSON row and the R code of the test.
  const auto j = to_json((*tests)[0]);
  EXPECT_EQ(j["effect"], "temp");
  EXPECT_EQ(j["df"], 1);
  EXPECT_NEAR(j["chisq"].get<double>(), kWineClmm[0].chisq, 1e-5);
  EXPECT_EQ(ordinal_lr_r_call(f, (*tests)[0], Link::logit),
            "# LR test of temp\n"
            "m0 <- ordinal::clmm(rating ~ contact + (1 | judge), data = d, link = \"logit\")\n"
            "m1 <- ordinal::clmm(rating ~ temp + contact + (1 | judge), data = d, link = \"logit\")\n"
            "lr <- anova(m0, m1)\nprint(lr)\n");
  std::ostringstream text;
  write_ordinal_lr_tests(text, *tests, Format::text);
  EXPECT_NE(text.str().find("Likelihood-ratio tests (Type II"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("34.4637"), std::string::npos) << text.str();
}

TEST_F(OrdinalLikelihoodRatio, ClmTermMatchesOrdinalAnovaOnWine) {
  const DataFrame data = wine(testing::data_dir() / "wine.csv");
  auto t = ordinal_lr_test(formula("rating ~ temp + contact"), data, "contact", Link::logit);
  ASSERT_TRUE(t) << t.error().message();
  expect_matches(*t, kWineClm, 1e-8);
  EXPECT_EQ(t->reduced, "rating ~ temp");
}

TEST_F(OrdinalLikelihoodRatio, BothModelsUseTheSameRows) {
  // contact missing in the first 8 rows: the model without contact is fitted
  // on the other 64 too (R's anova refuses models fitted to different data).
  std::ifstream in(testing::data_dir() / "wine.csv");
  std::ofstream out(scratch() / "wine_na.csv");
  std::string line;
  for (int k = 0; std::getline(in, line); ++k) {
    if (k >= 1 && k <= 8) {
      std::vector<std::string> cells;
      std::stringstream s(line);
      for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
      cells[3] = "NA";
      line.clear();
      for (size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + cells[i];
    }
    out << line << '\n';
  }
  out.close();
  const DataFrame data = wine(scratch() / "wine_na.csv");
  auto t = ordinal_lr_test(formula("rating ~ temp + contact"), data, "contact", Link::logit);
  ASSERT_TRUE(t) << t.error().message();
  const DataFrame rest = wine(scratch() / "wine_na.csv");
  auto reduced = ordinal_data(formula("rating ~ temp + contact"), rest);
  ASSERT_TRUE(reduced);
  EXPECT_EQ(reduced->y.size(), 64u);
  // The reduced model's data: the same 64 rows without the contact column.
  reduced->X = reduced->X.leftCols(1).eval();
  reduced->coefficient_names.resize(1);
  auto fit = fit_clm(*reduced, Link::logit);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(t->loglik_reduced, fit->loglik, 1e-9);
  auto all_rows = ordinal_lr_test(formula("rating ~ temp"), data, "temp", Link::logit);
  ASSERT_TRUE(all_rows);
  EXPECT_GT(std::abs(all_rows->loglik - t->loglik_reduced), 1.0) << "72 rows against 64";
}

TEST_F(OrdinalLikelihoodRatio, AnUnknownTermIsBadInput) {
  const DataFrame data = wine(testing::data_dir() / "wine.csv");
  auto t = ordinal_lr_test(formula("rating ~ temp + (1|judge)"), data, "contact", Link::logit);
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().exit_code(), 2);
  EXPECT_NE(t.error().message().find("no fixed term contact"), std::string::npos) << t.error().message();
}

// The same tests in R at test time.
constexpr const char* kScript = R"R(
args <- commandArgs(trailingOnly = TRUE)
suppressPackageStartupMessages(library(ordinal))
w <- read.csv(args[1])
w$rating <- factor(w$rating, ordered = TRUE); w$temp <- factor(w$temp); w$contact <- factor(w$contact); w$judge <- factor(w$judge)
ctl <- clmm.control(gradTol = 1e-12, rel.tol = 1e-14, x.tol = 1e-14, eval.max = 5000, iter.max = 5000)
f <- function(x) suppressWarnings(clmm(x, data = w, control = ctl))
add <- f(rating ~ temp + contact + (1|judge))
out <- function(k, a) cat(sprintf("%s,%.17g,%.17g\n", k, a$LR.stat[2], a$`Pr(>Chisq)`[2]))
out("temp", anova(f(rating ~ contact + (1|judge)), add))
out("contact", anova(f(rating ~ temp + (1|judge)), add))
out("temp:contact", anova(add, f(rating ~ temp * contact + (1|judge))))
out("clm", anova(clm(rating ~ temp, data = w), clm(rating ~ temp + contact, data = w)))
)R";

TEST_F(OrdinalLikelihoodRatio, AgreesWithRAtTestTime) {
  if (testing::run_command("Rscript -e 'suppressPackageStartupMessages(library(ordinal))'").exit_code != 0)
    GTEST_SKIP() << "Rscript with the ordinal package not found (optional: apt-get install r-cran-ordinal)";
  std::ofstream(scratch() / "lr.R") << kScript;
  auto r = testing::run_command("Rscript " + (scratch() / "lr.R").string() + " " + (testing::data_dir() / "wine.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::map<std::string, std::pair<double, double>> in_r;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    std::stringstream s(line);
    std::string key, chisq, p;
    if (std::getline(s, key, ',') && std::getline(s, chisq, ',') && std::getline(s, p)) in_r[key] = {std::stod(chisq), std::stod(p)};
  }
  ASSERT_EQ(in_r.size(), 4u) << r.output;
  const DataFrame data = wine(testing::data_dir() / "wine.csv");
  auto tests = ordinal_lr_tests(formula("rating ~ temp * contact + (1|judge)"), data, Link::logit);
  ASSERT_TRUE(tests) << tests.error().message();
  for (const auto& t : *tests) {
    EXPECT_NEAR(t.chisq, in_r.at(t.term).first, 1e-5) << t.term;
    EXPECT_NEAR(t.p.p / in_r.at(t.term).second, 1.0, 1e-4) << t.term;
  }
  auto clm = ordinal_lr_test(formula("rating ~ temp + contact"), data, "contact", Link::logit);
  ASSERT_TRUE(clm);
  EXPECT_NEAR(clm->chisq, in_r.at("clm").first, 1e-8);
}

}  // namespace
}  // namespace heritage::analysis::models
