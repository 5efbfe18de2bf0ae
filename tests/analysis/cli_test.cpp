// The analysis subcommands of the `heritage` executable: output shape and
// the exit codes of bad input (2, file:line:column or file:field) and of an
// empty study (1).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/fixture.hpp"

namespace heritage::analysis {
namespace {

class AnalysisCliTest : public testing::HeritageTest {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    const auto p = scratch() / name;
    std::ofstream(p) << text;
    return p.string();
  }
  testing::CommandResult heritage(const std::string& args) {
    return testing::run_command(testing::heritage_bin().string() + " " + args);
  }
  std::string mixed_csv() {
    std::string csv = "participant,mode,material,tct_s\n";
    for (int i = 0; i < 8; ++i) {
      const std::string arm = i < 4 ? "visual_only" : "multimodal";
      csv += "P";  // appends: GCC 12 -O3 flags "x" + std::string&& as -Wrestrict (a false positive)
      csv += std::to_string(i) + "," + arm + ",ceramic," + std::to_string(45 - (i / 4) * 3 + (i % 3)) + ".5\n";
      csv += "P";
      csv += std::to_string(i) + "," + arm + ",embroidery," + std::to_string(88 - (i / 4) * 20 + (i % 4)) + ".25\n";
    }
    return write("mixed.csv", csv);
  }
};

TEST_F(AnalysisCliTest, AnovaJsonHasTheDocumentedShape) {
  const auto csv = mixed_csv();
  auto r = heritage("anova --csv " + csv + " --dv tct_s --subject participant --between mode --within material --format json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["design"], "mixed");
  EXPECT_EQ(j["ss_type"], 3);
  EXPECT_EQ(j["n_subjects"], 8);
  EXPECT_TRUE(j["excluded"].is_array());
  ASSERT_EQ(j["effects"].size(), 3u);
  EXPECT_EQ(j["effects"][2]["effect"], "mode:material");
  EXPECT_EQ(j["effects"][0]["df1"], 1.0);
  EXPECT_EQ(j["effects"][0]["df2"], 6.0);
  EXPECT_TRUE(j.contains("strata"));
  EXPECT_TRUE(j.contains("descriptives"));
}

TEST_F(AnalysisCliTest, AnovaWritesPlotAndRScriptOnlyOnSuccess) {
  const auto csv = mixed_csv();
  const auto svg = (scratch() / "plot.svg").string(), rs = (scratch() / "analysis.R").string();
  auto r = heritage("anova --csv " + csv + " --dv tct_s --subject participant --between mode --within material --svg " + svg +
                    " --r-script " + rs + " --format markdown");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(svg));
  EXPECT_TRUE(std::filesystem::exists(rs));
  EXPECT_NE(r.output.find("| Effect |"), std::string::npos);
  const auto svg2 = (scratch() / "plot2.svg").string();
  auto bad = heritage("anova --csv " + csv + " --dv nope --subject participant --between mode --within material --svg " + svg2);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(svg2));
}

TEST_F(AnalysisCliTest, BadInputExitsTwoWithFileLineAndColumn) {
  const auto csv = write("bad.csv", "participant,mode,y\nP1,a,1\nP2,b,x1\n");
  auto r = heritage("anova --csv " + csv + " --dv y --subject participant --between mode");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(csv + ":3:3: column 'y' value 'x1' is not a number"), std::string::npos) << r.output;

  auto missing = heritage("anova --csv " + csv + " --dv tct --subject participant --between mode");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find(csv + ":tct: no column named 'tct'"), std::string::npos) << missing.output;

  const auto one = write("one.csv", "participant,mode,y\nP1,a,1\nP2,a,2\n");
  auto lvl = heritage("anova --csv " + one + " --dv y --subject participant --between mode");
  EXPECT_EQ(lvl.exit_code, 2);
  EXPECT_NE(lvl.output.find("only one level"), std::string::npos);

  const auto single = write("single.csv", "participant,A,B,y\nP1,a,x,1\nP2,a,z,2\nP3,b,x,3\nP4,b,z,4\n");
  auto df0 = heritage("anova --csv " + single + " --dv y --subject participant --between A,B");
  EXPECT_EQ(df0.exit_code, 2);
  EXPECT_NE(df0.output.find("zero residual degrees of freedom"), std::string::npos);

  const auto empty = write("empty.csv", "participant,A,B,y\nP1,a,x,1\nP2,a,x,2\nP3,a,z,3\nP4,a,z,4\nP5,b,x,3\nP6,b,x,5\n");
  auto e3 = heritage("anova --csv " + empty + " --dv y --subject participant --between A,B --ss-type 3");
  EXPECT_EQ(e3.exit_code, 2);
  EXPECT_NE(e3.output.find("A=b, B=z has no observations"), std::string::npos) << e3.output;

  auto nofile = heritage("anova --csv " + (scratch() / "none.csv").string() + " --dv y --subject s --between A");
  EXPECT_EQ(nofile.exit_code, 2);
}

TEST_F(AnalysisCliTest, PowerGivesTheIssueCheck) {
  auto r = heritage("power --f 0.25 --alpha 0.05 --power 0.8 --df 1 --groups 4 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(r.output)["total_n"], 128);
  EXPECT_EQ(heritage("power --f 0.25 --df 1 --groups 4").exit_code, 2);  // neither --n nor --power
}

TEST_F(AnalysisCliTest, CheckSummaryFlagsTheSeedCeramicsRow) {
  const auto seed = testing::reported_summaries().string();
  auto r = heritage("check-summary " + seed);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("/tct_s/ceramics"), std::string::npos);
  EXPECT_NE(r.output.find("INCONSISTENT"), std::string::npos);
  EXPECT_NE(r.output.find("1 of 4 comparisons flagged"), std::string::npos);
  EXPECT_EQ(heritage("check-summary --strict " + seed).exit_code, 1);
  EXPECT_EQ(heritage("check-summary " + write("x.json", "{not json")).exit_code, 2);
}

TEST_F(AnalysisCliTest, AnalyzeOfAMissingDatabaseFails) {
  auto r = heritage("analyze --db " + (scratch() / "none.db").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("none.db"), std::string::npos);
}

}  // namespace
}  // namespace heritage::analysis
