// LMMs on random crossed and nested designs against lmerTest (Satterthwaite)
// and pbkrtest (Kenward-Roger) on the same CSV files. Skipped unless Rscript
// with lmerTest and pbkrtest is on the PATH. R fits with the tight BOBYQA
// tolerances and the derivative steps of tests/data/lmm/lmertest_accurate.R,
// which heritage uses too, so what is compared is the method, not where two
// optimizers stopped.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include "analysis/csv.hpp"
#include "analysis/models/formula.hpp"
#include "analysis/models/lmm.hpp"
#include "analysis/models/lmm_tests.hpp"
#include "analysis/models/model_frame.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis::models {
namespace {

constexpr const char* kRScript = R"R(
args <- commandArgs(trailingOnly = TRUE)
suppressPackageStartupMessages({ library(lmerTest); library(pbkrtest) })
source(args[1])
d <- read.csv(args[2])
for (f in strsplit(args[4], ",")[[1]]) d[[f]] <- factor(d[[f]])
ddf <- args[5]
m <- lmer(as.formula(args[3]), data = d, control = tight)
if (ddf == "Satterthwaite") m <- accurate_derivatives(m)
out <- function(key, v) cat(sprintf("%s,%.17g\n", key, v))
out("loglik", logLik(m))
co <- summary(m, ddf = ddf)$coefficients
for (r in rownames(co)) {
  out(paste0("fixed.", r, ".estimate"), co[r, "Estimate"]); out(paste0("fixed.", r, ".se"), co[r, "Std. Error"])
  out(paste0("fixed.", r, ".df"), co[r, "df"]); out(paste0("fixed.", r, ".t"), co[r, "t value"])
}
a <- anova(m, type = 3, ddf = ddf)
for (r in rownames(a)) { out(paste0("anova.", r, ".F"), a[r, "F value"]); out(paste0("anova.", r, ".df2"), a[r, "DenDF"]) }
)R";

bool have_r() {
  return testing::run_command("Rscript -e 'suppressPackageStartupMessages({library(lmerTest); library(pbkrtest)})'")
             .exit_code == 0;
}

class LmmRCrossCheck : public testing::HeritageTest {
 protected:
  void SetUp() override {
    if (!have_r()) GTEST_SKIP() << "Rscript with lmerTest and pbkrtest not found (optional: r-cran-lmertest r-cran-pbkrtest)";
  }

  std::map<std::string, double> run_r(const std::string& csv, const std::string& formula, const std::string& factors,
                                      const std::string& ddf) {
    std::ofstream(scratch() / "lmm.R") << kRScript;
    const std::string helper = (testing::data_dir() / "lmm" / "lmertest_accurate.R").string();
    auto r = testing::run_command("Rscript " + (scratch() / "lmm.R").string() + " " + helper + " " + csv + " '" +
                                  formula + "' '" + factors + "' " + ddf);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    std::map<std::string, double> v;
    std::istringstream in(r.output);
    for (std::string line; std::getline(in, line);) {
      const auto comma = line.rfind(',');
      const bool ours = line.rfind("fixed.", 0) == 0 || line.rfind("anova.", 0) == 0 || line.rfind("loglik", 0) == 0;
      if (comma == std::string::npos || !ours) continue;
      v[line.substr(0, comma)] = std::stod(line.substr(comma + 1));
    }
    return v;
  }

  // Fits here and in R; compares every coefficient and F-test.
  void compare(const std::string& csv, const std::string& formula_text, const std::vector<std::string>& factors,
               DfMethod method) {
    std::string factor_list;
    for (const auto& f : factors) factor_list += (factor_list.empty() ? "" : ",") + f;
    const auto r = run_r(csv, formula_text, factor_list, method == DfMethod::satterthwaite ? "Satterthwaite" : "Kenward-Roger");
    ASSERT_FALSE(r.empty());
    auto table = read_csv(csv);
    ASSERT_TRUE(table.ok());
    auto formula = parse_formula(formula_text);
    ASSERT_TRUE(formula.ok());
    auto data = data_frame_from_csv(*table, {}, factors);
    ASSERT_TRUE(data.ok());
    auto frame = build_model_frame(*formula, *data);
    ASSERT_TRUE(frame.ok()) << frame.error().message();
    auto fit = fit_lmm(*frame);
    ASSERT_TRUE(fit.ok()) << fit.error().message();
    auto tests = test_lmm(*fit, *frame, *data, method);
    ASSERT_TRUE(tests.ok());
    std::map<std::string, double> worst;
    auto check = [&](const std::string& key, double ours, double tol) {
      const auto it = r.find(key);
      ASSERT_NE(it, r.end()) << key;
      const double rel = std::abs(ours - it->second) / std::max(std::abs(it->second), 1e-300);
      const std::string kind = key.substr(key.rfind('.') + 1);
      worst[kind] = std::max(worst[kind], rel);
      EXPECT_LE(rel, tol) << formula_text << " " << key << ": heritage " << ours << ", R " << it->second;
    };
    check("loglik", fit->loglik, 1e-9);
    for (const auto& row : tests->fixed) {
      check("fixed." + row.term + ".estimate", row.estimate, 1e-6);
      check("fixed." + row.term + ".se", row.se, 1e-6);
      check("fixed." + row.term + ".t", row.t, 1e-6);
      check("fixed." + row.term + ".df", row.df, 1e-4);
    }
    for (const auto& row : tests->anova) {
      check("anova." + row.effect + ".F", row.F, 1e-6);
      check("anova." + row.effect + ".df2", row.df2, 1e-4);
    }
    std::cout << formula_text << " (" << df_method_name(method) << "): max relative difference to R";
    for (const auto& [k, v] : worst) std::cout << " " << k << " " << v;
    std::cout << "\n";
  }
};

// Subjects x items, fully crossed, a between-subjects group and a
// between-items condition, 10% of the rows missing at random.
std::string write_crossed(const std::filesystem::path& dir) {
  const std::string path = (dir / "crossed.csv").string();
  std::ofstream out(path);
  out << "subject,item,group,cond,y\n";
  std::mt19937_64 rng(1601);
  std::normal_distribution<double> z(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> s0(24), s1(24), i0(16);
  for (auto& v : s0) v = 0.8 * z(rng);
  for (auto& v : s1) v = 0.4 * z(rng);
  for (auto& v : i0) v = 0.5 * z(rng);
  const char* groups[] = {"g1", "g2", "g3"};
  for (int s = 0; s < 24; ++s)
    for (int i = 0; i < 16; ++i) {
      if (u(rng) < 0.1) continue;
      const int c = i < 8 ? 0 : 1;
      const double y = 5 + 0.3 * (s % 3) + 0.6 * c + s0[static_cast<size_t>(s)] + s1[static_cast<size_t>(s)] * c +
                       i0[static_cast<size_t>(i)] + z(rng);
      out << "s" << s << ",i" << i << "," << groups[s % 3] << "," << (c ? "hard" : "easy") << "," << y << "\n";
    }
  return path;
}

// Pupils in classes in schools; class labels repeat across schools, so only
// school/class (school:class) identifies a class. Treatment is per school.
std::string write_nested(const std::filesystem::path& dir) {
  const std::string path = (dir / "nested.csv").string();
  std::ofstream out(path);
  out << "school,class,treat,x,y\n";
  std::mt19937_64 rng(1602);
  std::normal_distribution<double> z(0, 1);
  for (int s = 0; s < 10; ++s) {
    const double a = 0.7 * z(rng);
    for (int c = 0; c < 4; ++c) {
      const double b = 0.5 * z(rng);
      const int pupils = 4 + (s + c) % 4;
      for (int k = 0; k < pupils; ++k) {
        const double x = z(rng);
        out << "S" << s << ",c" << c << "," << (s % 2 ? "new" : "old") << "," << x << ","
            << 10 + 0.5 * x + 0.8 * (s % 2) + a + b + z(rng) << "\n";
      }
    }
  }
  return path;
}

TEST_F(LmmRCrossCheck, CrossedInterceptsSatterthwaite) {
  compare(write_crossed(scratch()), "y ~ group * cond + (1 | subject) + (1 | item)", {}, DfMethod::satterthwaite);
}
TEST_F(LmmRCrossCheck, CrossedSlopesSatterthwaite) {
  compare(write_crossed(scratch()), "y ~ group + cond + (cond | subject) + (1 | item)", {}, DfMethod::satterthwaite);
}
TEST_F(LmmRCrossCheck, CrossedKenwardRoger) {
  compare(write_crossed(scratch()), "y ~ group * cond + (cond | subject) + (1 | item)", {}, DfMethod::kenward_roger);
}
TEST_F(LmmRCrossCheck, NestedSatterthwaite) {
  compare(write_nested(scratch()), "y ~ x + treat + (1 | school/class)", {}, DfMethod::satterthwaite);
}
TEST_F(LmmRCrossCheck, NestedColonKenwardRoger) {
  compare(write_nested(scratch()), "y ~ x * treat + (1 | school) + (1 | school:class)", {}, DfMethod::kenward_roger);
}
TEST_F(LmmRCrossCheck, UncorrelatedSlopes) {
  compare(write_nested(scratch()), "y ~ x + (x || school)", {}, DfMethod::satterthwaite);
}

}  // namespace
}  // namespace heritage::analysis::models
