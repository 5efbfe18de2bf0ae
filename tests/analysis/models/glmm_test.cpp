// Binomial and Poisson GLMMs against lme4::glmer (1.1-31): the values in
// tests/data/glmm_reference.json, written by tests/data/glmm_reference.R
// from cbpp.csv (lme4's cbpp), grouseticks.csv (lme4's grouseticks) and
// glmm_stitches.csv (simulated: 120 participants x 20 stitches), with
// BOBYQA at rhobeg 2e-3, rhoend 1e-12 and tolPwrss 1e-13. Laplace and adaptive Gauss-Hermite.
// Then `heritage model --family binomial|poisson`, and a cross-check with
// glmer on random data, skipped without Rscript.
//
// Tolerances (relative): estimates and theta 1e-6; SEs 1e-5 (both
// sides take them from a central-difference Hessian with step 1e-4 at
// their own optimum, so SEs carry the optimizers' stopping error twice);
// deviance 1e-8 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "analysis/csv.hpp"
#include "analysis/models/glmm.hpp"
#include "analysis/models/glmm_frame.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis::models {
namespace {

using nlohmann::json;

constexpr double kEstimateTol = 1e-6, kSeTol = 1e-5, kDevianceTol = 1e-8;

void expect_rel(double got, double want, double tol, const std::string& what) {
  EXPECT_NEAR(got, want, tol * std::abs(want)) << what;
}

struct Fitted {
  GlmmFrame g;
  GlmmFit fit;
};

Fitted fit_csv(const std::string& csv, const std::string& formula, const std::vector<std::string>& factors, Family family,
               int nagq) {
  auto table = read_csv(csv);
  EXPECT_TRUE(table) << csv;
  auto g = glmm_frame(formula, *table, factors, family == Family::binomial);
  EXPECT_TRUE(g) << (g ? "" : g.error().reason);
  GlmmOptions o;
  o.nagq = nagq;
  o.weights = g->weights;
  auto fit = fit_glmm(g->frame, family, o);
  EXPECT_TRUE(fit) << (fit ? "" : fit.error().reason);
  return {std::move(*g), std::move(*fit)};
}

TEST(GlmmReference, MatchesGlmer) {
  std::ifstream in(testing::data_dir() / "glmm_reference.json");
  const json all = json::parse(in);
  ASSERT_EQ(all["cases"].size(), 5u);
  for (const json& c : all["cases"]) {
    const std::string name = c["name"];
    SCOPED_TRACE(name);
    const Family family = c["family"] == "binomial" ? Family::binomial : Family::poisson;
    const Fitted f = fit_csv((testing::data_dir() / c["csv"].get<std::string>()).string(), c["formula"],
                             c["factors"].get<std::vector<std::string>>(), family, c["nagq"]);
    ASSERT_EQ(f.fit.beta.size(), static_cast<Eigen::Index>(c["fixed"].size()));
    // grouseticks by Laplace: lme4's deviance at our optimum is 1.3e-5 above
    // ours (its PIRLS start and stop differ even at tolPwrss 1e-13), and its
    // optimum lies 8e-6 (estimates) and 7e-5 (SEs) away; not resolved.
    const bool loose = name == "grouseticks_poisson";
    // stitches by Laplace: glmer's SEs are themselves 2.0e-5 from those of the
    // exact Laplace Hessian (the deviance of 2400 rows, summed plainly and at
    // tolPwrss 1e-13, is rounded by ~2e-11, which its second differences at
    // step 1e-4 amplify 1e8 times); Heritage's are within 5e-7 of them
    // (GlmmRCrossCheck.SesAreTheExactLaplaceHessians).
    const double est_tol = loose ? 2e-5 : kEstimateTol;
    const double se_tol = loose ? 1e-4 : name == "stitches_laplace" ? 3e-5 : kSeTol;
    double worst_est = 0, worst_se = 0;
    for (size_t i = 0; i < c["fixed"].size(); ++i) {
      const json& r = c["fixed"][i];
      const auto k = static_cast<Eigen::Index>(i);
      EXPECT_EQ(f.fit.fixed_names[i], r["term"].get<std::string>());
      const double se = std::sqrt(f.fit.vcov_beta(k, k));
      expect_rel(f.fit.beta(k), r["estimate"], est_tol, r["term"].get<std::string>() + " estimate");
      expect_rel(se, r["se"], se_tol, r["term"].get<std::string>() + " se");
      worst_est = std::max(worst_est, std::abs(f.fit.beta(k) / r["estimate"].get<double>() - 1));
      worst_se = std::max(worst_se, std::abs(se / r["se"].get<double>() - 1));
    }
    expect_rel(f.fit.theta(0), c["theta"][0], est_tol, "theta");
    expect_rel(f.fit.random[0].covariance(0, 0), c["random"][0]["variance"], 2 * est_tol, "variance");
    expect_rel(f.fit.loglik, c["loglik"], kDevianceTol, "loglik");
    expect_rel(f.fit.aic, c["aic"], kDevianceTol, "aic");
    EXPECT_TRUE(f.fit.vcov_from_hessian);
    std::cout << name << ": largest relative difference from glmer: estimates " << worst_est << ", SEs " << worst_se
              << ", theta " << std::abs(f.fit.theta(0) / c["theta"][0].get<double>() - 1) << ", loglik "
              << std::abs(f.fit.loglik / c["loglik"].get<double>() - 1) << "\n";
  }
}

// The issue's published cbpp figures (lme4's ?cbpp, Laplace) come from
// glmer's default tolPwrss = 1e-7, whose Laplace deviance is 5.6e-4 above
// the exact one (L is decomposed at the weights of the PIRLS iterate before
// the last): the exact optimum is 2e-4 to 4e-4 away from them.
TEST(GlmmReference, CbppPublishedValues) {
  const Fitted f = fit_csv((testing::data_dir() / "cbpp.csv").string(),
                           "cbind(incidence, size - incidence) ~ period + (1|herd)", {"period"}, Family::binomial, 1);
  EXPECT_EQ(f.g.lme4_formula, "cbind(incidence, size - incidence) ~ period + (1 | herd)");
  EXPECT_NEAR(f.fit.beta(0), -1.3983, 5e-4);
  EXPECT_NEAR(f.fit.beta(1), -0.9919, 5e-4);
  EXPECT_NEAR(f.fit.random[0].covariance(0, 0), 0.4123, 5e-4);
  EXPECT_NEAR(f.fit.aic, 194.1, 0.05);
}

// cbind(s, f) and cbind(s, n - s) are the same model; a 0/1 column with
// one row per trial is too (same estimates, different binomial constant).
TEST(GlmmFrame, CbindFormsAgree) {
  const auto dir = testing::data_dir();
  auto table = read_csv((dir / "cbpp.csv").string());
  ASSERT_TRUE(table);
  auto a = glmm_frame("cbind(incidence, size - incidence) ~ period + (1|herd)", *table, {"period"}, true);
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->frame.y(0), 2.0 / 14.0, 1e-15);
  EXPECT_EQ(a->weights[0], 14.0);
  for (const char* bad : {"cbind(incidence) ~ period + (1|herd)", "cbind(incidence, size - herd) ~ period + (1|herd)",
                          "cbind(incidence, 3) ~ period + (1|herd)"}) {
    auto r = glmm_frame(bad, *table, {"period"}, true);
    ASSERT_FALSE(r) << bad;
    EXPECT_EQ(r.error().kind, common::ErrorKind::bad_input);
    EXPECT_EQ(r.error().file, "--formula");
  }
  auto p = glmm_frame("cbind(incidence, size - incidence) ~ period + (1|herd)", *table, {"period"}, false);
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().reason.find("binomial"), std::string::npos);
}

TEST(GlmmFit, RefusesBadInput) {
  const auto dir = testing::data_dir();
  auto table = read_csv((dir / "grouseticks.csv").string());
  ASSERT_TRUE(table);
  auto g = glmm_frame("TICKS ~ YEAR + (1|BROOD)", *table, {"YEAR"}, false);
  ASSERT_TRUE(g);
  auto bin = fit_glmm(g->frame, Family::binomial);  // counts are not 0/1
  ASSERT_FALSE(bin);
  EXPECT_NE(bin.error().reason.find("0/1"), std::string::npos);
  GlmmOptions o;
  o.nagq = 0;
  EXPECT_FALSE(fit_glmm(g->frame, Family::poisson, o));
  auto two = glmm_frame("TICKS ~ YEAR + (1|BROOD) + (1|INDEX)", *table, {"YEAR"}, false);
  ASSERT_TRUE(two);
  o.nagq = 5;
  auto agq = fit_glmm(two->frame, Family::poisson, o);
  ASSERT_FALSE(agq);
  EXPECT_NE(agq.error().reason.find("single scalar"), std::string::npos);
}

testing::CommandResult model(const std::string& args) {
  return testing::run_command(testing::heritage_bin().string() + " model " + args + " 2>&1");
}

TEST(GlmmCli, CbppJsonAndRScript) {
  const std::string csv = (testing::data_dir() / "cbpp.csv").string();
  const std::string f = " --formula 'cbind(incidence, size - incidence) ~ period + (1|herd)' --factor period";
  auto r = model("--csv " + csv + f + " --family binomial --nagq 9 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json j = json::parse(r.output);
  EXPECT_EQ(j["family"], "binomial");
  EXPECT_EQ(j["link"], "logit");
  EXPECT_EQ(j["nagq"], 9);
  ASSERT_EQ(j["fixed"].size(), 4u);
  EXPECT_EQ(j["fixed"][1]["term"], "period2");
  for (const char* k : {"estimate", "se", "z", "p"}) EXPECT_TRUE(j["fixed"][1][k].is_number()) << k;
  EXPECT_NEAR(j["fixed"][1]["estimate"].get<double>(), -0.991403823, 1e-6);
  ASSERT_EQ(j["random"].size(), 1u);
  EXPECT_EQ(j["random"][0]["group"], "herd");
  for (const char* k : {"loglik", "aic"}) EXPECT_TRUE(j[k].is_number()) << k;
  EXPECT_TRUE(j["warnings"].is_array());
  auto s = model("--csv " + csv + f + " --family binomial --nagq 9 --r-script");
  ASSERT_EQ(s.exit_code, 0) << s.output;
  EXPECT_NE(s.output.find("glmer(cbind(incidence, size - incidence) ~ period + (1 | herd), data = d, family = "
                          "binomial(link = \"logit\"), nAGQ = 9"),
            std::string::npos)
      << s.output;
  auto t = model("--csv " + csv + f + " --family binomial");
  ASSERT_EQ(t.exit_code, 0) << t.output;
  EXPECT_NE(t.output.find("period2"), std::string::npos) << t.output;
}

TEST(GlmmCli, BadInputIsOneLineAndExitTwo) {
  const std::string cbpp = "--csv " + (testing::data_dir() / "cbpp.csv").string();
  const std::string ticks = "--csv " + (testing::data_dir() / "grouseticks.csv").string();
  struct Case {
    std::string args, needle;
  };
  for (const Case& c : {Case{cbpp + " --formula 'cbind(incidence) ~ period + (1|herd)' --family binomial", "cbind"},
                        Case{cbpp + " --formula 'cbind(incidence, size - incidence) ~ period + (1|herd)' --family poisson",
                             "binomial"},
                        Case{ticks + " --formula 'TICKS ~ YEAR + (1|BROOD)' --family poisson --link logit", "--link"},
                        Case{ticks + " --formula 'TICKS ~ YEAR + (1|BROOD)' --family poisson --nagq 40", "--nagq"},
                        Case{ticks + " --formula 'TICKS ~ YEAR + (1|BROOD)' --family binomial", "0/1"}}) {
    auto r = model(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.needle), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.args << "\n" << r.output;
  }
}

// glmer on random data: crossed participant and stitch-target intercepts
// (Laplace), and a scalar intercept with nAGQ = 7, written here. args[5]:
// "tight" (the reference's control), "rhoend" (BOBYQA's tolerance alone
// tightened) or "default" (glmer's defaults, as `analyze --r-script` writes).
constexpr const char* kRScript = R"R(
args <- commandArgs(trailingOnly = TRUE)
suppressPackageStartupMessages(library(lme4))
d <- read.csv(args[1])
for (n in names(d)) if (is.character(d[[n]])) d[[n]] <- factor(d[[n]])
fam <- if (args[3] == "binomial") binomial() else poisson()
control <- switch(args[5],
  tight = glmerControl(optimizer = "bobyqa", tolPwrss = 1e-13, optCtrl = list(rhobeg = 2e-3, rhoend = 1e-12, maxfun = 1e6)),
  rhoend = glmerControl(optimizer = "bobyqa", optCtrl = list(rhoend = 1e-12, maxfun = 1e6)),
  default = glmerControl(optimizer = "bobyqa"))
m <- glmer(as.formula(args[2]), data = d, family = fam, nAGQ = as.integer(args[4]), control = control)
co <- summary(m)$coefficients
for (r in rownames(co)) cat(sprintf("%s,%.17g,%.17g\n", r, co[r, 1], co[r, 2]))
cat(sprintf("loglik,%.17g,0\n", logLik(m)))
)R";

class GlmmRCrossCheck : public testing::HeritageTest {
 protected:
  void SetUp() override {
    if (testing::run_command("Rscript -e 'suppressPackageStartupMessages(library(lme4))'").exit_code != 0)
      GTEST_SKIP() << "Rscript with lme4 not found (optional: r-cran-lme4)";
  }
  // glmer's estimate and SE per coefficient, and "loglik".
  std::map<std::string, std::pair<double, double>> glmer(const std::string& csv, const std::string& formula, Family family,
                                                         int nagq, const std::string& control) {
    std::ofstream(scratch() / "glmm.R") << kRScript;
    auto r = testing::run_command("Rscript " + (scratch() / "glmm.R").string() + " " + csv + " '" + formula + "' " +
                                  family_name(family) + " " + std::to_string(nagq) + " " + control + " 2>/dev/null");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    std::map<std::string, std::pair<double, double>> want;
    std::istringstream lines(r.output);
    for (std::string line; std::getline(lines, line);) {
      const size_t a = line.find(','), b = line.rfind(',');
      if (a == std::string::npos || a == b) continue;
      want[line.substr(0, a)] = {std::stod(line.substr(a + 1, b - a - 1)), std::stod(line.substr(b + 1))};
    }
    return want;
  }
  void check(const std::string& csv, const std::string& formula, Family family, int nagq, double est_tol, double se_tol) {
    auto want = glmer(csv, formula, family, nagq, "tight");
    ASSERT_FALSE(want.empty());
    const Fitted f = fit_csv(csv, formula, {}, family, nagq);
    for (size_t i = 0; i < f.fit.fixed_names.size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      ASSERT_TRUE(want.count(f.fit.fixed_names[i])) << f.fit.fixed_names[i];
      const auto [est, se] = want[f.fit.fixed_names[i]];
      expect_rel(f.fit.beta(k), est, est_tol, f.fit.fixed_names[i]);
      expect_rel(std::sqrt(f.fit.vcov_beta(k, k)), se, se_tol, f.fit.fixed_names[i] + " se");
      std::cout << formula << " nAGQ " << nagq << " " << f.fit.fixed_names[i] << ": estimate " << f.fit.beta(k) / est - 1
                << ", se " << std::sqrt(f.fit.vcov_beta(k, k)) / se - 1 << " relative\n";
    }
    expect_rel(f.fit.loglik, want["loglik"].first, kDevianceTol, "loglik");
  }
};

TEST_F(GlmmRCrossCheck, RandomBinomialAndPoisson) {
  std::mt19937 rng(20261222);
  std::normal_distribution<double> normal(0, 1);
  const std::string csv = (scratch() / "glmm_random.csv").string();
  std::ofstream out(csv);
  out << "participant,target,condition,x,hit,retries\n";
  std::vector<double> bp(30), bt(8);
  for (auto& b : bp) b = 0.7 * normal(rng);
  for (auto& b : bt) b = 0.4 * normal(rng);
  for (int p = 0; p < 30; ++p)
    for (int t = 0; t < 8; ++t)
      for (int c = 0; c < 2; ++c) {
        const double x = normal(rng), eta = -0.3 + 0.5 * c + 0.4 * x + bp[static_cast<size_t>(p)] + bt[static_cast<size_t>(t)];
        std::bernoulli_distribution hit(1 / (1 + std::exp(-eta)));
        std::poisson_distribution<int> retries(std::exp(0.2 + 0.3 * c + bp[static_cast<size_t>(p)] / 2));
        out << "p" << p << ",t" << t << "," << (c ? "haptic" : "visual") << "," << x << "," << hit(rng) << ","
            << retries(rng) << "\n";
      }
  out.close();
  check(csv, "hit ~ condition + x + (1|participant)", Family::binomial, 7, kEstimateTol, kSeTol);
  check(csv, "retries ~ condition + (1|participant)", Family::poisson, 1, 5e-6, 1e-4);
  // Crossed intercepts: lme4 and heritage stop at different points of a flat
  // deviance (the target variance is small), so only 1e-4 / 1e-2 here.
  check(csv, "hit ~ condition + x + (1|participant) + (1|target)", Family::binomial, 1, 1e-4, 1e-2);
}

// Poisson counts ("participant,mode,checks"): log mean intercept + effect in
// mode visual_only + a participant intercept ~ N(0, sd^2); the mode is per
// participant (between) or alternates over a participant's trials.
struct CountsSpec {
  unsigned seed;
  int participants, trials;
  double sd, intercept, effect;
  bool between;
};
std::string write_counts(const std::filesystem::path& path, const CountsSpec& c) {
  std::mt19937 rng(c.seed);
  std::normal_distribution<double> normal(0, 1);
  std::ofstream out(path);
  out << "participant,mode,checks\n";
  for (int p = 0; p < c.participants; ++p) {
    const double b = c.sd * normal(rng);
    for (int trial = 0; trial < c.trials; ++trial) {
      const bool visual = (c.between ? p : trial) % 2 == 1;
      std::poisson_distribution<int> checks(std::exp(c.intercept + c.effect * (visual ? 1 : 0) + b));
      out << "p" << p << "," << (visual ? "visual_only" : "multimodal") << "," << checks(rng) << "\n";
    }
  }
  return path.string();
}

// The Poisson GLMM `analyze --models` fits to camera checks on a study of
// 12 participants x 2 trials (simulated alike here), where Heritage and
// the script of `analyze --r-script` (glmer's default control) differed by
// 2e-4 in the estimates with Heritage's logLik 1.4e-4 higher. The cause is
// glmer's PIRLS tolerance, not its optimizer's: at the default tolPwrss =
// 1e-7 lme4's Laplace deviance at a given (theta, beta) lies ~3e-4 above the
// exact one (it decomposes L at the weights of the iterate before the last),
// and BOBYQA's rhoend = 1e-12 alone changes nothing; with tolPwrss = 1e-13
// glmer reaches Heritage's optimum (logLik within 1e-8 relative, estimates
// and SEs within 1e-5). So against glmer's defaults agreement is limited to
// ~1e-3 (estimates) and Heritage's logLik is the higher.
TEST_F(GlmmRCrossCheck, PoissonCountsOfASmallStudy) {
  const std::string csv = write_counts(scratch() / "camera_checks.csv", {1612, 12, 2, 0.4, 1.4, 0.7, true});
  const std::string formula = "checks ~ mode + (1|participant)";
  check(csv, formula, Family::poisson, 1, 1e-5, 1e-5);
  const Fitted f = fit_csv(csv, formula, {}, Family::poisson, 1);
  for (const char* control : {"default", "rhoend"}) {
    SCOPED_TRACE(control);
    auto r = glmer(csv, formula, Family::poisson, 1, control);
    ASSERT_TRUE(r.count("loglik"));
    EXPECT_GE(f.fit.loglik, r["loglik"].first - 1e-9);
    double worst = 0;
    for (size_t i = 0; i < f.fit.fixed_names.size(); ++i) {
      const auto [est, se] = r[f.fit.fixed_names[i]];
      expect_rel(f.fit.beta(static_cast<Eigen::Index>(i)), est, 1e-3, f.fit.fixed_names[i]);
      worst = std::max(worst, std::abs(f.fit.beta(static_cast<Eigen::Index>(i)) / est - 1));
    }
    std::cout << "glmer control " << control << ": logLik " << f.fit.loglik - r["loglik"].first
              << " below Heritage's, estimates up to " << worst << " relative away\n";
  }
}

// The exact Laplace approximation of a model with one scalar random
// intercept: the levels are independent, so each conditional mode is a
// one-dimensional Newton iteration run to round-off, and the Hessian of the
// deviance is numDeriv's Richardson extrapolation; SEs from (H/2)^-1 at the
// optimum (optim, BFGS, from glmer's fit). Heritage's SEs (lme4's central differences at step
// 1e-4 of its own deviance) must agree to 3e-6.
constexpr const char* kExactLaplaceScript = R"R(
args <- commandArgs(trailingOnly = TRUE)
suppressPackageStartupMessages(library(numDeriv))
d <- read.csv(args[1])
for (n in names(d)) if (is.character(d[[n]])) d[[n]] <- factor(d[[n]])
X <- model.matrix(as.formula(args[2]), d); y <- d[[args[3]]]; g <- as.integer(d[[args[4]]])
binomial <- args[5] == "binomial"
idx <- split(seq_along(g), g)
lap <- function(p) {
  th <- p[1]; off <- drop(X %*% p[-1]); dev <- 0
  for (i in idx) {
    u <- 0
    for (it in 1:100) {
      mu <- if (binomial) plogis(off[i] + th * u) else exp(off[i] + th * u)
      w <- if (binomial) mu * (1 - mu) else mu
      step <- (th * sum(y[i] - mu) - u) / (th^2 * sum(w) + 1); u <- u + step
      if (abs(step) < 1e-15) break
    }
    mu <- if (binomial) plogis(off[i] + th * u) else exp(off[i] + th * u)
    w <- if (binomial) mu * (1 - mu) else mu
    ll <- if (binomial) dbinom(y[i], 1, mu, log = TRUE) else dpois(y[i], mu, log = TRUE)
    dev <- dev - 2 * sum(ll) + u^2 + log(th^2 * sum(w) + 1)
  }
  dev
}
m <- lme4::glmer(as.formula(paste(args[3], args[2], "+ (1|", args[4], ")")), data = d,
                 family = if (binomial) binomial() else poisson())
o <- optim(c(lme4::getME(m, "theta"), lme4::fixef(m)), lap, method = "BFGS", control = list(reltol = 1e-15, maxit = 10000))
se <- sqrt(diag(solve(numDeriv::hessian(lap, o$par) / 2)))[-1]
for (j in seq_along(se)) cat(sprintf("%s,%.17g\n", colnames(X)[j], se[j]))
)R";

TEST_F(GlmmRCrossCheck, SesAreTheExactLaplaceHessians) {
  if (testing::run_command("Rscript -e 'suppressPackageStartupMessages(library(numDeriv))'").exit_code != 0)
    GTEST_SKIP() << "R's numDeriv not found";
  std::ofstream(scratch() / "exact.R") << kExactLaplaceScript;
  const std::string counts = write_counts(scratch() / "counts.csv", {1613, 30, 4, 0.5, 1.0, 0.5, false});
  struct Case {
    std::string csv, response, family;
  };
  for (const Case& c : {Case{(testing::data_dir() / "glmm_stitches.csv").string(), "miss", "binomial"},
                        Case{counts, "checks", "poisson"}}) {
    SCOPED_TRACE(c.csv);
    auto r = testing::run_command("Rscript " + (scratch() / "exact.R").string() + " " + c.csv + " '~ mode' " + c.response +
                                  " participant " + c.family + " 2>&1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::map<std::string, double> exact;
    std::istringstream lines(r.output);
    for (std::string line; std::getline(lines, line);)
      if (const auto comma = line.find(','); comma != std::string::npos)
        exact[line.substr(0, comma)] = std::stod(line.substr(comma + 1));
    const Family family = c.family == "binomial" ? Family::binomial : Family::poisson;
    const Fitted f = fit_csv(c.csv, c.response + " ~ mode + (1|participant)", {}, family, 1);
    ASSERT_EQ(exact.size(), f.fit.fixed_names.size()) << r.output;
    for (size_t i = 0; i < f.fit.fixed_names.size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      const double se = std::sqrt(f.fit.vcov_beta(k, k));
      expect_rel(se, exact[f.fit.fixed_names[i]], 3e-6, f.fit.fixed_names[i] + " se");
      std::cout << c.family << " " << f.fit.fixed_names[i] << ": SE " << se / exact[f.fit.fixed_names[i]] - 1
                << " relative to the exact Laplace Hessian's\n";
    }
  }
}

}  // namespace
}  // namespace heritage::analysis::models
