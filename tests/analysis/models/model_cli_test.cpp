// `heritage model`: the JSON fields, the R script, and bad input (exit 2,
// one line naming the token or flag, nothing on stdout).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/fixture.hpp"

namespace heritage::analysis::models {
namespace {

using nlohmann::json;

std::string sleepstudy() { return (testing::data_dir() / "lmm" / "sleepstudy.csv").string(); }

testing::CommandResult model(const std::string& args) {
  return testing::run_command(testing::heritage_bin().string() + " model " + args + " 2>&1");
}

TEST(ModelCli, SleepstudyJsonHasRsFields) {
  auto r = model("--csv " + sleepstudy() + " --formula 'Reaction ~ Days + (Days | Subject)' --format json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json j = json::parse(r.output);
  EXPECT_EQ(j["reml"], true);
  EXPECT_EQ(j["df_method"], "Satterthwaite");
  ASSERT_EQ(j["fixed"].size(), 2u);
  EXPECT_EQ(j["fixed"][1]["term"], "Days");
  EXPECT_NEAR(j["fixed"][1]["estimate"].get<double>(), 10.467, 5e-4);
  for (const char* k : {"se", "df", "t", "p"}) EXPECT_TRUE(j["fixed"][1][k].is_number()) << k;
  ASSERT_EQ(j["anova"].size(), 1u);
  EXPECT_EQ(j["anova"][0]["effect"], "Days");
  for (const char* k : {"df1", "df2", "F", "p"}) EXPECT_TRUE(j["anova"][0][k].is_number()) << k;
  ASSERT_EQ(j["random"].size(), 2u);
  EXPECT_EQ(j["random"][0]["group"], "Subject");
  EXPECT_EQ(j["random"][1]["term"], "Days");
  EXPECT_NEAR(j["random"][0]["variance"].get<double>(), 612.1, 0.1);  // lme4: 612.10
  ASSERT_EQ(j["corr"].size(), 1u);
  EXPECT_NEAR(j["corr"][0]["corr"].get<double>(), 0.066, 1e-3);
  EXPECT_NEAR(j["residual_variance"].get<double>(), 654.94, 0.01);
  EXPECT_NEAR(j["loglik"].get<double>(), -871.8141, 1e-4);
  EXPECT_NEAR(j["aic"].get<double>(), 1755.628, 1e-3);
  EXPECT_TRUE(j["warnings"].is_array());
}

TEST(ModelCli, KenwardRogerAndTextFormats) {
  auto r = model("--csv " + sleepstudy() + " --formula 'Reaction ~ Days + (Days | Subject)' --df kenward-roger --format json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json j = json::parse(r.output);
  EXPECT_EQ(j["df_method"], "Kenward-Roger");
  EXPECT_TRUE(j["anova"][0]["F_scaling"].is_number());
  for (const char* f : {"text", "markdown", "latex"}) {
    auto t = model("--csv " + sleepstudy() + " --formula 'log(Reaction) ~ Days + (1 | Subject)' --ml --format " + f);
    ASSERT_EQ(t.exit_code, 0) << t.output;
    EXPECT_NE(t.output.find("Days"), std::string::npos) << f;
  }
}

class ModelCliFiles : public testing::HeritageTest {};

TEST_F(ModelCliFiles, SingularFitIsAWarningInTheOutput) {
  // Every group has the same mean: the between-group variance is 0.
  const auto csv = scratch() / "flat.csv";
  std::ofstream(csv) << "g,y\na,1\na,3\nb,1\nb,3\nc,2\nc,2\nd,0\nd,4\n";
  auto r = model("--csv " + csv.string() + " --formula 'y ~ 1 + (1 | g)' --format json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json j = json::parse(r.output);
  bool singular = false;
  for (const auto& w : j["warnings"]) singular |= w.get<std::string>().find("singular") != std::string::npos;
  EXPECT_TRUE(singular) << j["warnings"].dump();
}

TEST(ModelCli, RScriptIsTheLme4Call) {
  auto r = model("--csv " + sleepstudy() + " --formula 'Reaction ~ Days + (Days || Subject)' --df kenward-roger --factor Subject --r-script");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("d[[\"Subject\"]] <- factor(d[[\"Subject\"]])"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("lmer(Reaction ~ Days + (1 | Subject) + (0 + Days | Subject), data = d, REML = TRUE)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("ddf = \"Kenward-Roger\""), std::string::npos);
}

TEST(ModelCli, BadInputIsOneLineAndExitTwo) {
  struct Case {
    std::string args, needle;
  };
  const std::string csv = "--csv " + sleepstudy();
  for (const Case& c : {Case{csv + " --formula 'Reaction ~ Days + (Days | Subject'", "end of formula"},
                        Case{csv + " --formula 'Reaction ~ Days + # Subject'", "'#' at column 19"},
                        Case{csv + " --formula 'Reaction ~ Dayz + (1 | Subject)'", "'Dayz'"},
                        Case{csv + " --formula 'Reaction ~ Days'", "random-effects term"},
                        Case{csv + " --formula 'Reaction ~ Days + (1 | Subject)' --family binomial", "binomial response"},
                        Case{csv + " --formula 'Reaction ~ Days + (1 | Subject)' --family weibull", "unknown family"},
                        Case{csv + " --formula 'Reaction ~ Days + (1 | Subject)' --df bogus", "--df"},
                        Case{csv + " --formula 'Reaction ~ Days + (1 | Subject)' --ml --df kenward-roger", "REML"},
                        Case{csv + " --formula 'Reaction ~ Days + (1 | Subject)' --transform sqrt", "--transform"}}) {
    auto r = model(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.needle), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.args << "\n" << r.output;
  }
}

}  // namespace
}  // namespace heritage::analysis::models
