// Cross-check against R at test time (skipped unless Rscript with the
// ordinal package is on the PATH): clm on the wine data with R's own fit of
// the committed CSV, and the aligned rank transform of Higgins1990Table5
// done by hand in base R the way ARTool's art() does it (ave() cell means,
// round(, 8), rank(), aov(... + Error(Tray))), since ARTool itself is not
// in Debian. F within 1e-6, estimates and SEs within 1e-6 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "analysis/csv.hpp"
#include "analysis/models/art.hpp"
#include "analysis/models/ordinal.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis::models {
namespace {

constexpr const char* kScript = R"R(
args <- commandArgs(trailingOnly = TRUE)
suppressPackageStartupMessages(library(ordinal))
out <- function(k, v) cat(sprintf("%s,%.17g\n", k, v))
w <- read.csv(args[1])
w$rating <- factor(w$rating, ordered = TRUE); w$temp <- factor(w$temp); w$contact <- factor(w$contact)
for (link in c("logit", "probit")) {
  f <- clm(rating ~ temp + contact, data = w, link = link)
  co <- coef(summary(f))
  for (r in rownames(co)) { out(paste0("clm.", link, ".", r, ".est"), co[r, 1]); out(paste0("clm.", link, ".", r, ".se"), co[r, 2]) }
  out(paste0("clm.", link, ".loglik"), logLik(f))
}
h <- read.csv(args[2])
for (v in c("Tray", "Moisture", "Fertilizer")) h[[v]] <- factor(h[[v]])
y <- h$DryMatter
cm <- function(...) ave(y, ..., FUN = mean)
full <- cm(h$Moisture, h$Fertilizer); g <- mean(y); mM <- cm(h$Moisture); mF <- cm(h$Fertilizer)
al <- list(Moisture = y - full + mM - g, Fertilizer = y - full + mF - g,
           `Moisture:Fertilizer` = y - full + full - mM - mF + g)
for (e in names(al)) {
  h$r <- rank(round(al[[e]], 8))
  s <- summary(aov(r ~ Moisture * Fertilizer + Error(Tray), data = h))
  for (st in s) {
    tab <- st[[1]]; i <- which(trimws(rownames(tab)) == e)
    if (length(i)) out(paste0("art.", e, ".F"), tab[i, "F value"])
  }
}
)R";

class OrdinalArtRCrossCheck : public testing::HeritageTest {
 protected:
  std::map<std::string, double> run_r() {
    if (testing::run_command("Rscript -e 'suppressPackageStartupMessages(library(ordinal))'").exit_code != 0)
      return {};
    {
      std::ofstream s(scratch() / "cross.R");
      s << kScript;
    }
    auto r = testing::run_command("Rscript " + (scratch() / "cross.R").string() + " " +
                                  (testing::data_dir() / "wine.csv").string() + " " +
                                  (testing::data_dir() / "higgins1990_table5.csv").string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    std::map<std::string, double> values;
    std::istringstream in(r.output);
    std::string line;
    while (std::getline(in, line)) {
      const auto comma = line.rfind(',');
      if (comma == std::string::npos) continue;
      values[line.substr(0, comma)] = std::stod(line.substr(comma + 1));
    }
    return values;
  }
};

TEST_F(OrdinalArtRCrossCheck, ClmAndArtAgreeWithR) {
  const auto r = run_r();
  if (r.empty()) GTEST_SKIP() << "Rscript with the ordinal package not found (optional: apt-get install r-cran-ordinal)";
  auto table = read_csv(testing::data_dir() / "wine.csv");
  ASSERT_TRUE(table);
  OrdinalData d;
  d.source = "wine.csv";
  d.response = "rating";
  d.categories = {"1", "2", "3", "4", "5"};
  d.coefficient_names = {"tempwarm", "contactyes"};
  d.X.resize(static_cast<Eigen::Index>(table->rows()), 2);
  for (size_t i = 0; i < table->rows(); ++i) {
    d.y.push_back(static_cast<std::uint32_t>(std::stoi(std::string(table->cell(i, *table->column("rating")))) - 1));
    d.X(static_cast<Eigen::Index>(i), 0) = table->cell(i, *table->column("temp")) == "warm";
    d.X(static_cast<Eigen::Index>(i), 1) = table->cell(i, *table->column("contact")) == "yes";
  }
  for (Link link : {Link::logit, Link::probit}) {
    auto fit = fit_clm(d, link);
    ASSERT_TRUE(fit);
    const std::string p = std::string("clm.") + link_name(link) + ".";
    std::vector<OrdinalCoefficient> all = fit->thresholds;
    all.insert(all.end(), fit->fixed.begin(), fit->fixed.end());
    for (const auto& c : all) {
      ASSERT_TRUE(r.count(p + c.term + ".est")) << c.term;
      EXPECT_NEAR(c.estimate / r.at(p + c.term + ".est"), 1.0, 1e-6) << p << c.term;
      EXPECT_NEAR(c.se / r.at(p + c.term + ".se"), 1.0, 1e-6) << p << c.term;
    }
    EXPECT_NEAR(fit->loglik / r.at(p + "loglik"), 1.0, 1e-9);
  }
  auto higgins = read_csv(testing::data_dir() / "higgins1990_table5.csv");
  ASSERT_TRUE(higgins);
  ArtSpec spec{"DryMatter", "Tray", {"Moisture"}, {"Fertilizer"}};
  auto data = art_data_from_csv(*higgins, spec);
  ASSERT_TRUE(data);
  auto art = art_anova(*data);
  ASSERT_TRUE(art);
  for (const auto& row : art->anova) {
    ASSERT_TRUE(r.count("art." + row.effect + ".F")) << row.effect;
    EXPECT_NEAR(row.F, r.at("art." + row.effect + ".F"), 1e-6) << row.effect;
  }
}

}  // namespace
}  // namespace heritage::analysis::models
