// Report writers: APA sentence, JSON shape of the CLI interface, the table
// formats, the SVG interaction plot and the R script.
#include <gtest/gtest.h>

#include <sstream>

#include "analysis/csv.hpp"
#include "analysis/anova.hpp"
#include "analysis/r_script.hpp"
#include "analysis/report.hpp"
#include "analysis/svg_plot.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis {
namespace {

class ReportTest : public testing::HeritageTest {
 protected:
  Dataset mixed_data() {
    std::string csv = "participant,mode,material,tct_s\n";
    for (int i = 0; i < 6; ++i) {
      const std::string arm = i < 3 ? "desktop" : "vr";
      csv += "p";  // appends: GCC 12 -O3 flags "x" + std::string&& as -Wrestrict (a false positive)
      csv += std::to_string(i) + "," + arm + ",ceramic," + std::to_string(40 + i * 1.5 + (i % 2)) + "\n";
      csv += "p";
      csv += std::to_string(i) + "," + arm + ",embroidery," + std::to_string(80 - i * 4.0 + (i % 3)) + "\n";
    }
    auto t = parse_csv(csv, "r.csv");
    EXPECT_TRUE(t.ok());
    auto ds = dataset_from_csv(*t, DatasetSpec{"tct_s", "participant", {"mode"}, {"material"}, NumericInput::exact_decimal});
    EXPECT_TRUE(ds.ok());
    return *ds;
  }
};

TEST_F(ReportTest, ApaSentenceHasTheIssueFormat) {
  Effect e;
  e.name = "mode";
  e.df1 = 1;
  e.df2 = 118;
  e.F = 35.214;
  e.p = f_upper(35.214, 1, 118);
  e.partial_eta_sq = 0.2298;
  EXPECT_EQ(apa_sentence(e), "F(1, 118) = 35.21, p < .001, ηp² = .23");
  e.F = 2.5;
  e.p = f_upper(2.5, 1, 118);
  e.partial_eta_sq = 0.0207;
  EXPECT_EQ(apa_sentence(e), "F(1, 118) = 2.50, p = .117, ηp² = .02");
}

TEST_F(ReportTest, JsonHasTheInterfaceFields) {
  auto t = mixed_anova(mixed_data(), SsType::type3);
  ASSERT_TRUE(t.ok());
  const auto j = to_json(*t);
  for (const char* k : {"design", "ss_type", "n_subjects", "excluded", "effects", "strata"}) EXPECT_TRUE(j.contains(k)) << k;
  ASSERT_EQ(j["effects"].size(), 3u);
  EXPECT_EQ(j["effects"][0]["effect"], "mode");
  EXPECT_EQ(j["effects"][1]["effect"], "material");
  EXPECT_EQ(j["effects"][2]["effect"], "mode:material");
  for (const char* k : {"df1", "df2", "ss", "ms", "F", "p", "partial_eta_sq"}) EXPECT_TRUE(j["effects"][0][k].is_number()) << k;
  EXPECT_EQ(j["ss_type"], 3);
  EXPECT_EQ(j["n_subjects"], 6);
}

TEST_F(ReportTest, TableFormats) {
  auto t = mixed_anova(mixed_data(), SsType::type3);
  ASSERT_TRUE(t.ok());
  std::ostringstream md, tex, csv, text;
  write_anova(md, *t, Format::markdown);
  write_anova(tex, *t, Format::latex);
  write_anova(csv, *t, Format::csv);
  write_anova(text, *t, Format::text);
  EXPECT_NE(md.str().find("| Effect |"), std::string::npos);
  EXPECT_NE(md.str().find("| ---: |"), std::string::npos);
  EXPECT_NE(tex.str().find("\\toprule"), std::string::npos);
  EXPECT_NE(tex.str().find("\\bottomrule"), std::string::npos);
  EXPECT_NE(tex.str().find("mode:material"), std::string::npos);
  EXPECT_EQ(csv.str().rfind("Effect,df1,df2,SS,MS,F,p,", 0), 0u);
  EXPECT_NE(text.str().find("mode: F(1, 4) = "), std::string::npos);
}

TEST_F(ReportTest, InteractionPlotIsLabelledSvg) {
  const Descriptives d = describe(cell_data(mixed_data()));
  std::ostringstream os;
  ASSERT_TRUE(write_interaction_svg(os, d, PlotSpec{"TCT", "tct_s [s]"}).ok());
  const std::string svg = os.str();
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find(">material</text>"), std::string::npos);                 // x axis label
  EXPECT_NE(svg.find("tct_s [s] (mean ± 95% CI)"), std::string::npos);       // y axis label
  EXPECT_NE(svg.find(">desktop</text>"), std::string::npos);                  // legend
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  size_t circles = 0;
  for (size_t pos = 0; (pos = svg.find("<circle", pos)) != std::string::npos; ++pos) ++circles;
  EXPECT_EQ(circles, 4u);
  Descriptives one = d;
  one.factors.pop_back();
  std::ostringstream bad;
  EXPECT_FALSE(write_interaction_svg(bad, one, PlotSpec{}).ok());
}

// A long legend entry widens the picture instead of running off its edge;
// short ones keep the default width.
TEST_F(ReportTest, XyLegendFitsItsLongestName) {
  auto width_of = [](const std::string& name) {
    XyPlot plot;
    plot.series.push_back(XySeries{name, {{0.0, 0.0}, {1.0, 1.0}}});
    std::ostringstream os;
    EXPECT_TRUE(write_xy_svg(os, plot).ok());
    const std::string svg = os.str();
    const auto at = svg.find("<svg");
    const auto w = svg.find("width=\"", at) + 7;
    EXPECT_NE(svg.find(">" + name + "</text>"), std::string::npos);
    return std::stod(svg.substr(w, svg.find('"', w) - w));
  };
  EXPECT_DOUBLE_EQ(width_of("arm"), 760.0);
  const std::string long_name = "stitch_error_mm: mode [embroidery] CI high";
  const double w = width_of(long_name);
  // The legend text starts 46 px right of the plot area, which ends 170 px before the default width.
  EXPECT_GE(w, 760.0 - 170.0 + 46.0 + 6.5 * static_cast<double>(long_name.size()));
}

TEST_F(ReportTest, RScriptUsesAfexAndCar) {
  RScriptSpec spec;
  spec.csv_path = "data.csv";
  spec.dv = "tct_s";
  spec.subject = "participant";
  spec.between = {"mode"};
  spec.within = {"material"};
  std::ostringstream os;
  write_r_script(os, spec);
  const std::string r = os.str();
  EXPECT_NE(r.find("library(afex)"), std::string::npos);
  EXPECT_NE(r.find("contr.sum"), std::string::npos);
  EXPECT_NE(r.find("aov_ez(id = \"participant\", dv = \"tct_s\""), std::string::npos);
  EXPECT_NE(r.find("within = \"material\""), std::string::npos);
  EXPECT_NE(r.find("p.adjust(p, \"holm\")"), std::string::npos);
  RScriptSpec between;
  between.csv_path = "x.csv";
  between.dv = "y";
  between.subject = "id";
  between.between = {"A", "B"};
  between.ss_type = SsType::type2;
  std::ostringstream os2;
  write_r_script(os2, between);
  EXPECT_NE(os2.str().find("car::Anova(m, type = 2)"), std::string::npos);
  EXPECT_NE(os2.str().find("`A` * `B`"), std::string::npos);
}

}  // namespace
}  // namespace heritage::analysis
