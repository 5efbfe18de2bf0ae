// Cross-check against R (car::Anova, anova(lm), aov with Error strata and
// afex::aov_ez) on the same CSV files, through the `heritage anova` CLI and
// its JSON, and on random unbalanced general designs (several between and
// within factors) through tests/data/afex/make_reference.R --case. R is not a project dependency (too heavy for CI): every test here
// is skipped unless Rscript with the car and afex packages is on the PATH
// (Debian: r-base-core r-cran-car r-cran-afex). It also runs the R script
// that `heritage anova --r-script` writes, which is otherwise never executed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <random>
#include <sstream>

#include "analysis/anova.hpp"
#include "analysis/csv.hpp"
#include "tests/analysis/afex_compare.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis {
namespace {

using nlohmann::json;

// Prints name,value lines (%.17g) for every quantity compared below.
constexpr const char* kRScript = R"R(
args <- commandArgs(trailingOnly = TRUE)
suppressPackageStartupMessages({ library(car); library(afex) })
options(contrasts = c("contr.sum", "contr.poly"))
out <- function(key, v) cat(sprintf("%s,%.17g\n", key, v))
key_of <- function(r) gsub(" ", "", r)

b <- read.csv(args[1])
b$mode <- factor(b$mode); b$material <- factor(b$material)
m <- lm(tct_s ~ mode * material, data = b)
put <- function(prefix, tab) {
  for (r in rownames(tab)) {
    k <- key_of(r)
    if (k == "(Intercept)") next
    out(paste0(prefix, ".", k, ".ss"), tab[r, "Sum Sq"])
    out(paste0(prefix, ".", k, ".df"), tab[r, "Df"])
    if (k != "Residuals") {
      out(paste0(prefix, ".", k, ".F"), tab[r, "F value"])
      out(paste0(prefix, ".", k, ".p"), tab[r, "Pr(>F)"])
    }
  }
}
put("t1", anova(m))
put("t2", Anova(m, type = 2))
put("t3", Anova(m, type = 3))

w <- read.csv(args[2])
for (type in c(2, 3)) {
  fit <- suppressWarnings(suppressMessages(aov_ez(id = "participant", dv = "tct_s", data = w, between = "mode",
                                                  within = "material", type = type)))
  p <- paste0("afex", type)
  out(paste0(p, ".excluded"), length(attr(fit, "incomplete_cases")))
  s <- summary(fit$Anova, multivariate = FALSE)
  u <- s$univariate.tests
  for (r in rownames(u)) {
    k <- key_of(r)
    if (k == "(Intercept)") next
    out(paste0(p, ".", k, ".ss"), u[r, "Sum Sq"]); out(paste0(p, ".", k, ".df1"), u[r, "num Df"])
    out(paste0(p, ".", k, ".error_ss"), u[r, "Error SS"]); out(paste0(p, ".", k, ".df2"), u[r, "den Df"])
    out(paste0(p, ".", k, ".F"), u[r, "F value"]); out(paste0(p, ".", k, ".p"), u[r, "Pr(>F)"])
  }
  a <- anova(fit, es = c("pes", "ges"), correction = "none")
  for (r in rownames(a)) {
    out(paste0(p, ".", key_of(r), ".ges"), a[r, "ges"]); out(paste0(p, ".", key_of(r), ".pes"), a[r, "pes"])
  }
  sph <- s$sphericity.tests
  out(paste0(p, ".material.mauchly_W"), sph["material", "Test statistic"])
  out(paste0(p, ".material.mauchly_p"), sph["material", "p-value"])
  adj <- s$pval.adjustments
  for (r in rownames(adj)) {
    k <- key_of(r)
    out(paste0(p, ".", k, ".gg_eps"), adj[r, "GG eps"]); out(paste0(p, ".", k, ".gg_p"), adj[r, "Pr(>F[GG])"])
    out(paste0(p, ".", k, ".hf_eps"), min(1, adj[r, "HF eps"])); out(paste0(p, ".", k, ".hf_p"), adj[r, "Pr(>F[HF])"])
  }
}

# Base R's split-plot aov on the complete subjects (sequential SS per stratum).
inc <- attr(fit, "incomplete_cases")
wc <- w[!(as.character(w$participant) %in% as.character(inc)), ]
wc$participant <- factor(wc$participant); wc$mode <- factor(wc$mode); wc$material <- factor(wc$material)
sa <- summary(aov(tct_s ~ mode * material + Error(participant/material), data = wc))
for (stratum in names(sa)) {
  tab <- sa[[stratum]][[1]]
  for (r in rownames(tab)) {
    k <- key_of(r)
    if (k == "Residuals") k <- paste0("Residuals[", sub("Error: ", "", stratum), "]")
    out(paste0("aov.", k, ".ss"), tab[r, "Sum Sq"]); out(paste0("aov.", k, ".df"), tab[r, "Df"])
    if (!grepl("^Residuals", k)) { out(paste0("aov.", k, ".F"), tab[r, "F value"]); out(paste0("aov.", k, ".p"), tab[r, "Pr(>F)"]) }
  }
}
)R";

bool have_r() {
  return testing::run_command("Rscript -e 'suppressPackageStartupMessages({library(car); library(afex)})'").exit_code ==
         0;
}

using testing_support::Diffs;

class RCrossCheckTest : public testing::HeritageTest {
 protected:
  void SetUp() override {
    if (!have_r()) GTEST_SKIP() << "Rscript with car and afex not found (optional: apt-get install r-base-core r-cran-car r-cran-afex)";
    write_data();
  }

  // Runs kRScript on both files and keeps what it printed.
  void run_reference() {
    std::ofstream(scratch() / "cross.R") << kRScript;
    auto r = testing::run_command("Rscript " + (scratch() / "cross.R").string() + " " + between_csv_ + " " + mixed_csv_);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::istringstream in(r.output);
    for (std::string line; std::getline(in, line);) {
      const auto comma = line.rfind(',');
      if (comma == std::string::npos) continue;
      r_[line.substr(0, comma)] = std::stod(line.substr(comma + 1));
    }
    ASSERT_GT(r_.size(), 50u) << r.output;
  }

  // A 2 x 3 unbalanced between design and a 2 (between) x 3 (within) mixed
  // design with unequal groups, unequal within variances (non-spherical) and
  // one subject missing a within level. Values have four decimals.
  void write_data() {
    std::mt19937_64 rng(20261212);
    std::normal_distribution<double> noise(0.0, 1.0);
    const char* modes[] = {"haptic", "visual"};
    const char* materials[] = {"ceramic", "glass", "textile"};
    const int n[2][3] = {{5, 7, 6}, {9, 4, 8}};
    std::ostringstream b;
    b << "participant,mode,material,tct_s\n";
    int id = 0;
    for (int m = 0; m < 2; ++m)
      for (int t = 0; t < 3; ++t)
        for (int i = 0; i < n[m][t]; ++i) {
          const double y = 45.0 + 8.0 * t - 3.0 * m + (m == 1 && t == 2 ? 6.0 : 0.0) + 4.0 * noise(rng);
          char buf[96];
          std::snprintf(buf, sizeof buf, "B%03d,%s,%s,%.4f\n", ++id, modes[m], materials[t], y);
          b << buf;
        }
    between_csv_ = (scratch() / "between.csv").string();
    std::ofstream(between_csv_) << b.str();

    std::ostringstream w;
    w << "participant,mode,material,tct_s\n";
    const int groups[2] = {7, 9};
    id = 0;
    for (int m = 0; m < 2; ++m)
      for (int i = 0; i < groups[m]; ++i) {
        ++id;
        const double subject = 5.0 * noise(rng);
        for (int t = 0; t < 3; ++t) {
          if (id == 4 && t == 1) continue;  // P004 has no glass trial
          const double y = 50.0 + subject + 6.0 * t - 2.0 * m - (m == 1 ? 3.0 * t : 0.0) + (1.0 + 2.0 * t) * noise(rng);
          char buf[96];
          std::snprintf(buf, sizeof buf, "P%03d,%s,%s,%.4f\n", id, modes[m], materials[t], y);
          w << buf;
        }
      }
    mixed_csv_ = (scratch() / "mixed.csv").string();
    std::ofstream(mixed_csv_) << w.str();
  }

  json heritage_json(const std::string& csv, const std::string& design, int ss_type) {
    auto r = testing::run_command(testing::heritage_bin().string() + " anova --csv " + csv +
                                  " --dv tct_s --subject participant " + design + " --ss-type " + std::to_string(ss_type) +
                                  " --format json");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return json::parse(r.output);
  }

  double r(const std::string& key) const {
    const auto it = r_.find(key);
    if (it == r_.end()) {
      ADD_FAILURE() << "R printed no " << key;
      return std::nan("");
    }
    return it->second;
  }

  static const json& effect(const json& t, const std::string& name) {
    for (const auto& e : t["effects"])
      if (e["effect"] == name) return e;
    static const json none;
    ADD_FAILURE() << "no effect " << name;
    return none;
  }

  std::string between_csv_, mixed_csv_;
  std::map<std::string, double> r_;
};

// Largest relative differences measured on Debian 12 (R 4.2.2, car 3.1-1,
// afex 1.2-1): SS, F, error SS, ges, partial eta^2, epsilons 2.9e-15 or
// less, Mauchly W equal; p (plain, GG, HF, Mauchly) 2.3e-14. Bounds: 10x.
constexpr double kSsTolerance = 3e-14;
constexpr double kPTolerance = 3e-13;

TEST_F(RCrossCheckTest, BetweenTypesOneTwoThreeMatchCarAndAnovaLm) {
  run_reference();
  if (HasFatalFailure()) return;
  Diffs d;
  for (int type : {1, 2, 3}) {
    const json t = heritage_json(between_csv_, "--between mode,material", type);
    // appends: GCC 12 -O3 flags "x" + std::string&& as -Wrestrict (a false positive)
    const std::string p = std::string("t").append(std::to_string(type)).append(".");
    for (const std::string name : {"mode", "material", "mode:material"}) {
      const json& e = effect(t, name);
      d.add("SS", p + name, e["ss"].get<double>(), r(p + name + ".ss"));
      d.add("F", p + name, e["F"].get<double>(), r(p + name + ".F"));
      d.add("p", p + name, e["p"].get<double>(), r(p + name + ".p"));
      EXPECT_EQ(e["df1"].get<double>(), r(p + name + ".df")) << p + name;
      EXPECT_EQ(e["df2"].get<double>(), r(p + "Residuals.df")) << p + name;
    }
    d.add("SS", p + "residual", t["residual"]["ss"].get<double>(), r(p + "Residuals.ss"));
  }
  d.print("between 2x3 unbalanced, Types I/II/III");
  EXPECT_LE(d.max_rel["SS"], kSsTolerance) << d.worst["SS"];
  EXPECT_LE(d.max_rel["F"], kSsTolerance) << d.worst["F"];
  EXPECT_LE(d.max_rel["p"], kPTolerance) << d.worst["p"];
}

TEST_F(RCrossCheckTest, MixedMatchesAfexAndAov) {
  run_reference();
  if (HasFatalFailure()) return;
  Diffs d;
  for (int type : {2, 3}) {
    const json t = heritage_json(mixed_csv_, "--between mode --within material", type);
    const std::string p = "afex" + std::to_string(type) + ".";
    ASSERT_EQ(t["excluded"].size(), 1u);
    EXPECT_EQ(t["excluded"][0]["subject"], "P004");
    EXPECT_EQ(r(p + "excluded"), 1.0);
    for (const std::string name : {"mode", "material", "mode:material"}) {
      const json& e = effect(t, name);
      d.add("SS", p + name, e["ss"].get<double>(), r(p + name + ".ss"));
      d.add("F", p + name, e["F"].get<double>(), r(p + name + ".F"));
      d.add("p", p + name, e["p"].get<double>(), r(p + name + ".p"));
      d.add("ges", p + name, e["ges"].get<double>(), r(p + name + ".ges"));
      d.add("partial eta^2", p + name, e["partial_eta_sq"].get<double>(), r(p + name + ".pes"));
      EXPECT_EQ(e["df1"].get<double>(), r(p + name + ".df1")) << p + name;
      EXPECT_EQ(e["df2"].get<double>(), r(p + name + ".df2")) << p + name;
      // One error stratum per effect: the between effect against subjects
      // within groups, the within terms against the within residual.
      const double error_ss = e["ms"].get<double>() / e["F"].get<double>() * e["df2"].get<double>();
      d.add("error SS", p + name, error_ss, r(p + name + ".error_ss"));
      if (name != "mode") {
        d.add("GG/HF epsilon", p + name + " GG", e["greenhouse_geisser"]["epsilon"].get<double>(), r(p + name + ".gg_eps"));
        d.add("GG/HF epsilon", p + name + " HF", e["huynh_feldt"]["epsilon"].get<double>(), r(p + name + ".hf_eps"));
        d.add("p", p + name + " GG", e["greenhouse_geisser"]["p"].get<double>(), r(p + name + ".gg_p"));
        d.add("p", p + name + " HF", e["huynh_feldt"]["p"].get<double>(), r(p + name + ".hf_p"));
      }
    }
    ASSERT_EQ(t["sphericity"].size(), 1u);
    d.add("Mauchly W", p + "W", t["sphericity"][0]["mauchly_W"].get<double>(), r(p + "material.mauchly_W"));
    d.add("p", p + "Mauchly", t["sphericity"][0]["p"].get<double>(), r(p + "material.mauchly_p"));
  }
  // Base R's aov (sequential SS in each stratum) against our Type II table.
  const json t2 = heritage_json(mixed_csv_, "--between mode --within material", 2);
  for (const std::string name : {"mode", "material", "mode:material"}) {
    const json& e = effect(t2, name);
    d.add("SS", "aov." + name, e["ss"].get<double>(), r("aov." + name + ".ss"));
    d.add("F", "aov." + name, e["F"].get<double>(), r("aov." + name + ".F"));
    d.add("p", "aov." + name, e["p"].get<double>(), r("aov." + name + ".p"));
  }
  d.add("SS", "aov subject stratum", t2["strata"][0]["ss"].get<double>(), r("aov.Residuals[participant].ss"));
  d.add("SS", "aov within stratum", t2["strata"][1]["ss"].get<double>(), r("aov.Residuals[participant:material].ss"));
  d.print("mixed 2 (between) x 3 (within), one subject excluded");
  for (const char* k : {"SS", "F", "error SS", "ges", "partial eta^2", "GG/HF epsilon", "Mauchly W"})
    EXPECT_LE(d.max_rel[k], kSsTolerance) << k << ": " << d.worst[k];
  EXPECT_LE(d.max_rel["p"], kPTolerance) << d.worst["p"];
}

// The script `--r-script` writes runs in R and prints the same effects.
TEST_F(RCrossCheckTest, GeneratedRScriptRuns) {
  for (const auto& [csv, design] : {std::pair{between_csv_, std::string("--between mode,material")},
                                    std::pair{mixed_csv_, std::string("--between mode --within material")}}) {
    const auto script = (scratch() / "generated.R").string();
    auto h = testing::run_command(testing::heritage_bin().string() + " anova --csv " + csv +
                                  " --dv tct_s --subject participant " + design + " --r-script " + script);
    ASSERT_EQ(h.exit_code, 0) << h.output;
    auto r = testing::run_command("Rscript " + script);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("mode:material"), std::string::npos) << r.output;
  }
}

// Random unbalanced designs, generated here with a fixed seed, analysed by
// afex through the script that made tests/data/afex/reference.json.
struct RandomDesign {
  std::string name;
  std::vector<int> between_levels;  // factors b0, b1, ...
  std::vector<int> within_levels;   // factors w0, w1, ...
  int min_per_cell, max_per_cell;
  bool missing_cell = false;  // one subject misses one within cell (excluded)
  bool replicates = false;    // some subjects have two rows in some cells (averaged)
  std::vector<std::string> observed;
};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s.empty() ? "-" : s;
}

class RandomDesignCrossCheckTest : public testing::HeritageTest {
 protected:
  void SetUp() override {
    if (testing::run_command("Rscript -e 'suppressPackageStartupMessages({library(car); library(afex); library(jsonlite)})'")
            .exit_code != 0)
      GTEST_SKIP() << "Rscript with car, afex and jsonlite not found (optional: apt-get install r-base-core r-cran-car "
                      "r-cran-afex r-cran-jsonlite)";
  }

  // Writes the design's CSV (columns s, b0.., w0.., y) and returns its path.
  std::string write(const RandomDesign& d, std::mt19937_64& rng, std::vector<std::string>& between,
                    std::vector<std::string>& within) {
    std::normal_distribution<double> noise(0.0, 1.0);
    std::uniform_int_distribution<int> size(d.min_per_cell, d.max_per_cell);
    between.clear();
    within.clear();
    for (size_t i = 0; i < d.between_levels.size(); ++i) between.push_back(std::string("b").append(std::to_string(i)));
    for (size_t i = 0; i < d.within_levels.size(); ++i) within.push_back(std::string("w").append(std::to_string(i)));
    size_t n_between = 1, n_within = 1;
    for (int l : d.between_levels) n_between *= static_cast<size_t>(l);
    for (int l : d.within_levels) n_within *= static_cast<size_t>(l);
    std::ostringstream csv;
    csv << "s";
    for (const auto& b : between) csv << "," << b;
    for (const auto& w : within) csv << "," << w;
    csv << ",y\n";
    int subject = 0;
    for (size_t bc = 0; bc < n_between; ++bc) {
      const int n = size(rng);
      for (int k = 0; k < n; ++k, ++subject) {
        const double level = 4.0 * noise(rng);
        for (size_t wc = 0; wc < n_within; ++wc) {
          if (d.missing_cell && subject == 1 && wc == n_within / 2) continue;
          const int rows = d.replicates && subject % 3 == 0 && wc % 2 == 0 ? 2 : 1;
          for (int r = 0; r < rows; ++r) {
            csv << "S" << subject;
            size_t rest = bc;
            std::vector<size_t> levels(d.between_levels.size());
            for (size_t i = d.between_levels.size(); i-- > 0;) {
              levels[i] = rest % static_cast<size_t>(d.between_levels[i]);
              rest /= static_cast<size_t>(d.between_levels[i]);
            }
            for (size_t l : levels) csv << ",L" << l;
            rest = wc;
            std::vector<size_t> wl(d.within_levels.size());
            for (size_t i = d.within_levels.size(); i-- > 0;) {
              wl[i] = rest % static_cast<size_t>(d.within_levels[i]);
              rest /= static_cast<size_t>(d.within_levels[i]);
            }
            for (size_t l : wl) csv << ",M" << l;
            // Effects of every factor, an interaction, and within variances
            // that grow with the cell (not spherical).
            double y = 50.0 + level + 1.5 * static_cast<double>(bc % 3) + 2.0 * static_cast<double>(wc % 4) +
                       (bc % 2 == 1 ? 1.2 * static_cast<double>(wc % 3) : 0.0) +
                       (1.0 + 0.4 * static_cast<double>(wc)) * noise(rng);
            char buf[32];
            std::snprintf(buf, sizeof buf, ",%.4f\n", y);
            csv << buf;
          }
        }
      }
    }
    const auto path = (scratch() / (d.name + ".csv")).string();
    std::ofstream(path) << csv.str();
    return path;
  }
};

// The script `--r-script` writes for several between and within factors and
// an observed factor runs in R.
TEST_F(RandomDesignCrossCheckTest, GeneratedRScriptRunsForAGeneralDesign) {
  const auto script = (scratch() / "general.R").string();
  auto h = testing::run_command(testing::heritage_bin().string() + " anova --csv " +
                                (testing::data_dir() / "afex" / "obk_long.csv").string() +
                                " --dv value --subject id --between treatment,gender --within phase,hour --observed gender"
                                " --r-script " + script);
  ASSERT_EQ(h.exit_code, 0) << h.output;
  auto r = testing::run_command("Rscript " + script);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("treatment:gender:phase:hour"), std::string::npos) << r.output;
}

TEST_F(RandomDesignCrossCheckTest, UnbalancedGeneralDesignsMatchAfex) {
  const std::vector<RandomDesign> designs = {
      {"b2x3_w3x2_missing", {2, 3}, {3, 2}, 2, 6, true, false, {}},
      {"b3_w2x2x3", {3}, {2, 2, 3}, 3, 7, false, false, {}},
      {"b2x2x2_between_only", {2, 2, 2}, {}, 2, 6, false, false, {}},
      {"w4x3_within_only", {}, {4, 3}, 9, 9, false, false, {}},
      {"b2x2_w4_replicates_observed", {2, 2}, {4}, 1, 5, false, true, {"b1"}},
  };
  std::mt19937_64 rng(20261221);
  Diffs d;
  const std::string script = (testing::source_dir() / "tests" / "data" / "afex" / "make_reference.R").string();
  for (const auto& design : designs) {
    std::vector<std::string> between, within;
    const std::string csv = write(design, rng, between, within);
    for (int type : {2, 3}) {
      const std::string label = design.name + " type " + std::to_string(type);
      SCOPED_TRACE(label);
      auto r = testing::run_command("Rscript " + script + " --case " + csv + " y s " + join(between) + " " + join(within) +
                                    " " + std::to_string(type) + (design.observed.empty() ? "" : " " + join(design.observed)));
      ASSERT_EQ(r.exit_code, 0) << r.output;
      // The JSON, without any warning R printed around it.
      const size_t open = r.output.find('{'), close = r.output.rfind('}');
      ASSERT_TRUE(open != std::string::npos && close != std::string::npos) << r.output;
      const json ref = json::parse(r.output.substr(open, close - open + 1));
      auto table = read_csv(csv);
      ASSERT_TRUE(table.ok());
      auto ds = dataset_from_csv(*table, DatasetSpec{"y", "s", between, within, NumericInput::exact_decimal});
      ASSERT_TRUE(ds.ok()) << ds.error().message();
      auto t = factorial_anova(*ds, AnovaOptions{type == 2 ? SsType::type2 : SsType::type3, design.observed});
      ASSERT_TRUE(t.ok()) << t.error().message();
      testing_support::compare_with_afex(*t, ref, label, d);
      if (design.missing_cell) {
        EXPECT_EQ(t->excluded.size(), 1u);
      }
    }
  }
  d.print("random unbalanced designs");
  for (const char* k : {"SS", "error SS", "F", "epsilon", "ges", "partial eta^2", "Mauchly W", "p"}) {
    ASSERT_TRUE(d.max_rel.count(k)) << k;
    EXPECT_LE(d.max_rel[k], 1e-10) << k << ": " << d.worst[k];
  }
}

}  // namespace
}  // namespace heritage::analysis
