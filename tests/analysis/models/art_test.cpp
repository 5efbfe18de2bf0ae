// The aligned rank transform against ARTool's published results on
// Higgins, Blair and Tashtoush (1990) Table 5 (tests/data/higgins1990_table5.csv):
// art(DryMatter ~ Moisture*Fertilizer + Error(Tray)) gives F = 23.8326,
// 122.4017, 5.1180 (ARTool's README, 3 decimals; the table, 4), and
// ARTool's own tests give the t ratios of art.con / artlm contrasts without
// the Error term. Also the checks ARTool prints, ties, the CLI, and the
// Tukey distribution against R's ptukey.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "analysis/csv.hpp"
#include "analysis/models/art.hpp"
#include "analysis/models/studentized_range.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis::models {
namespace {

class ArtTest : public testing::HeritageTest {
 protected:
  ArtData higgins(bool with_subject) {
    auto table = read_csv(testing::data_dir() / "higgins1990_table5.csv");
    EXPECT_TRUE(table) << table.error().message();
    ArtSpec spec;
    spec.dv = "DryMatter";
    spec.between = {"Moisture"};
    if (with_subject) {
      spec.subject = "Tray";
      spec.within = {"Fertilizer"};
    } else {
      spec.between.push_back("Fertilizer");
    }
    auto d = art_data_from_csv(*table, spec);
    EXPECT_TRUE(d) << d.error().message();
    return *d;
  }
};

TEST_F(ArtTest, Higgins1990Table5SplitPlotMatchesArtool) {
  const ArtData d = higgins(true);
  ASSERT_EQ(d.y.size(), 48u);
  auto r = art_anova(d);
  ASSERT_TRUE(r) << r.error().message();
  EXPECT_EQ(r->model, "aov");
  ASSERT_EQ(r->anova.size(), 3u);
  const double expected_F[] = {23.8326, 122.4017, 5.1180};
  const double df1[] = {3, 3, 9}, df2[] = {8, 24, 24};
  const char* effect[] = {"Moisture", "Fertilizer", "Moisture:Fertilizer"};
  const char* stratum[] = {"Tray", "Within", "Within"};
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(r->anova[k].effect, effect[k]);
    EXPECT_EQ(r->anova[k].error, stratum[k]);
    EXPECT_NEAR(r->anova[k].F, expected_F[k], 0.5e-4) << effect[k];  // the reference's 4 decimals
    EXPECT_EQ(r->anova[k].df1, df1[k]);
    EXPECT_EQ(r->anova[k].df2, df2[k]);
  }
  // ARTool's README: p = 0.0002420, 1.112e-14, 0.0006466.
  EXPECT_NEAR(r->anova[0].p.p, 0.0002420, 0.5e-7);
  EXPECT_NEAR(r->anova[1].p.p / 1.112e-14, 1.0, 1e-3);
  EXPECT_NEAR(r->anova[2].p.p, 0.0006466, 0.5e-7);
  // ARTool's summary: the aligned responses sum to 0 and the other effects'
  // F on each aligned response are 0.
  EXPECT_TRUE(r->aligned_sums_zero);
  for (double s : r->aligned_sums) EXPECT_LT(std::abs(s), 1e-10);
  EXPECT_TRUE(r->aligned_F_zero);
  EXPECT_LT(r->max_aligned_F, 1e-10);
  EXPECT_EQ(r->aligned_anova.size(), 6u);
  EXPECT_TRUE(r->warnings.empty());
}

TEST_F(ArtTest, ContrastsWithoutErrorTermMatchArtoolTests) {
  const ArtData d = higgins(false);
  auto r = art_anova(d);
  ASSERT_TRUE(r) << r.error().message();
  EXPECT_EQ(r->model, "lm");
  // ARTool tests/testthat/test.artcon.R (ARTool.exe + JMP): t ratios.
  auto m = art_contrasts(d, "Moisture");
  ASSERT_TRUE(m) << m.error().message();
  const double t[] = {-7.400493839, -10.82021662, -4.862418335, -3.419722785, 2.5380755044, 5.9577982894};
  ASSERT_EQ(m->rows.size(), 6u);
  EXPECT_EQ(m->rows[0].contrast, "m1 - m2");
  EXPECT_EQ(m->rows[5].contrast, "m3 - m4");
  for (size_t k = 0; k < 6; ++k) EXPECT_NEAR(m->rows[k].t, t[k], 1e-8) << m->rows[k].contrast;
  EXPECT_EQ(m->rows[0].df, 32.0);
  auto mf = art_contrasts(d, "Moisture:Fertilizer");
  ASSERT_TRUE(mf) << mf.error().message();
  EXPECT_EQ(mf->rows.size(), 120u);
  std::map<std::string, double> want{{"m1,f1 - m1,f2", -0.7886463535},
                                     {"m1,f1 - m2,f1", -3.0362884611},
                                     {"m1,f1 - m2,f2", -5.0079043449}};
  size_t found = 0;
  for (const auto& row : mf->rows)
    if (auto it = want.find(row.contrast); it != want.end()) {
      EXPECT_NEAR(row.t, it->second, 1e-8) << row.contrast;
      ++found;
    }
  EXPECT_EQ(found, 3u);
  EXPECT_FALSE(art_contrasts(d, "Moisture:Nope"));
}

TEST_F(ArtTest, ContrastsWithErrorTermMatchArtoolTests) {
  // ARTool tests/testthat/test.artcon.R, "with error term": Moisture (all
  // between trays) is estimated in the Tray stratum.
  const ArtData d = higgins(true);
  auto m = art_contrasts(d, "Moisture");
  ASSERT_TRUE(m) << m.error().message();
  const double t[] = {-5.606839446, -8.197725544, -3.68391617, -2.590886098, 1.9229232756, 4.5138093733};
  ASSERT_EQ(m->rows.size(), 6u);
  for (size_t k = 0; k < 6; ++k) EXPECT_NEAR(m->rows[k].t, t[k], 1e-8) << m->rows[k].contrast;
  EXPECT_EQ(m->rows[0].df, 8.0);
  auto f = art_contrasts(d, "Fertilizer");  // all within: the Within stratum
  ASSERT_TRUE(f) << f.error().message();
  EXPECT_EQ(f->rows[0].df, 24.0);
  // A term across both strata would need emmeans' inter-stratum recovery.
  EXPECT_FALSE(art_contrasts(d, "Moisture:Fertilizer"));
}

TEST_F(ArtTest, AlignmentSumsToZeroAndRanksAverageTies) {
  // Two crossed factors, unbalanced, with ties in the response.
  std::vector<double> y{1, 2, 2, 3, 5, 5, 4, 9, 1, 1};
  ArtData d;
  d.source = "unit";
  d.dv = "y";
  d.y = y;
  d.factors.push_back(make_factor("A", {"a", "a", "a", "a", "a", "b", "b", "b", "b", "b"}));
  d.factors.push_back(make_factor("B", {"x", "y", "x", "y", "x", "y", "x", "y", "x", "y"}));
  d.within = {false, false};
  auto r = art_anova(d);
  ASSERT_TRUE(r) << r.error().message();
  for (double s : r->aligned_sums) EXPECT_NEAR(s, 0.0, 1e-12);
  const Eigen::VectorXd ranks = art_rank(Eigen::Vector4d(2.0, 1.0, 2.0 + 1e-10, 3.0));
  EXPECT_EQ(ranks[0], 2.5);  // 2 and 2 + 1e-10 tie after rounding to 8 decimals
  EXPECT_EQ(ranks[2], 2.5);
  EXPECT_EQ(ranks[1], 1.0);
  EXPECT_EQ(ranks[3], 4.0);
}

TEST_F(ArtTest, BadInputNamesTheColumn) {
  auto table = read_csv(testing::data_dir() / "higgins1990_table5.csv");
  ASSERT_TRUE(table);
  ArtSpec spec;
  spec.dv = "DryMatter";
  spec.within = {"Fertilizer"};
  auto no_subject = art_data_from_csv(*table, spec);
  ASSERT_FALSE(no_subject);
  EXPECT_NE(no_subject.error().message().find("--subject"), std::string::npos);
  spec.subject = "Tray";
  spec.between = {"Fertilizer"};
  spec.within = {"Moisture"};
  auto varies = art_data_from_csv(*table, spec);
  ASSERT_FALSE(varies);
  EXPECT_NE(varies.error().message().find("Fertilizer"), std::string::npos);
}

TEST_F(ArtTest, StudentizedRangeMatchesRPtukey) {
  // R 4.2.2: ptukey(q, nmeans, df, lower.tail = FALSE), %.17g.
  struct Case {
    double q, k, df, p;
  } cases[] = {{3.5, 4, 10, 0.12488656135999776},   {1.2, 6, 24, 0.95494370824930985},
               {5, 3, 8, 0.018715033670454684},     {0.5, 16, 100, 0.99999999983578935},
               {4.2, 2, 5, 0.031162539116645682},   {2.9, 10, 1000, 0.56315736869181521},
               {6.1, 4, 30000, 9.4705521111015933e-05}};
  for (const auto& c : cases)
    EXPECT_NEAR(studentized_range_upper(c.q, c.k, c.df), c.p, 1e-12 + 1e-9 * c.p) << c.q << " " << c.k << " " << c.df;
}

TEST_F(ArtTest, CliWritesJsonAndRejectsBadInput) {
  const std::string csv = (testing::data_dir() / "higgins1990_table5.csv").string();
  const std::string bin = testing::heritage_bin().string();
  auto ok = testing::run_command(bin + " art --csv " + csv +
                                 " --dv DryMatter --subject Tray --between Moisture --within Fertilizer --format json");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  const auto j = nlohmann::json::parse(ok.output);
  EXPECT_EQ(j["formula"], "DryMatter ~ Moisture*Fertilizer + Error(Tray)");
  ASSERT_EQ(j["anova"].size(), 3u);
  EXPECT_NEAR(j["anova"][1]["F"].get<double>(), 122.4017, 0.5e-4);
  EXPECT_TRUE(j["checks"]["aligned_sums_zero"].get<bool>());
  auto text = testing::run_command(bin + " art --csv " + csv + " --dv DryMatter --between Moisture,Fertilizer --contrasts Moisture");
  ASSERT_EQ(text.exit_code, 0) << text.output;
  EXPECT_NE(text.output.find("m1 - m2"), std::string::npos);
  EXPECT_NE(text.output.find("should all be ~0"), std::string::npos);
  auto bad = testing::run_command(bin + " art --csv " + csv + " --dv Nope --between Moisture");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("Nope"), std::string::npos);
}

}  // namespace
}  // namespace heritage::analysis::models
