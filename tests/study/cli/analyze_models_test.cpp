// `heritage analyze --db D --models` (issue 16): the models in analyze's
// JSON next to the ANOVAs, printed after each measure's ANOVA in text and
// Markdown, the R script of --r-script, and its bad input (exit 2, nothing
// written). The study is tests/study/support/simulated_models_study.hpp's.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "tests/study/support/simulated_models_study.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::testing {
namespace {

class AnalyzeModelsTest : public HeritageTest {
 protected:
  void SetUp() override {
    db_ = models_study_db();
    ASSERT_FALSE(db_.empty());
  }
  CommandResult analyze(const std::string& args) {
    return run_command(heritage_bin().string() + " analyze --db " + db_.string() + " " + args + " 2>&1");
  }
  std::filesystem::path db_;
};

TEST_F(AnalyzeModelsTest, JsonTextScriptAndBadInput) {
  const auto script = scratch() / "models.R";
  auto r = analyze("--models --format json --r-script " + script.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  ASSERT_TRUE(j.contains("analyses"));
  ASSERT_TRUE(j["models"].is_array());
  std::set<std::string> analysed, modelled, kinds;
  for (const auto& a : j["analyses"]) analysed.insert(a["dv"].get<std::string>());
  for (const auto& m : j["models"]) {
    modelled.insert(m["dv"].get<std::string>());
    for (const char* k : {"dv", "scope", "model", "formula", "fitted"}) ASSERT_TRUE(m.contains(k)) << k << m.dump();
    if (!m["fitted"].get<bool>()) {
      EXPECT_TRUE(m["not_fitted"].is_string()) << m.dump();
      continue;
    }
    kinds.insert(m["model"].get<std::string>());
    EXPECT_TRUE(m.contains("family") && m.contains("link") && m.contains("fixed") && m.contains("levels")) << m.dump();
  }
  EXPECT_EQ(modelled, analysed);  // every measure has its model entry
  EXPECT_EQ(kinds, (std::set<std::string>{"lmm_log", "glmm_binomial", "clmm", "glmm_poisson", "lmm"}));
  std::ifstream in(script);
  std::stringstream text;
  text << in.rdbuf();
  for (const char* s : {"library(lmerTest)", "glmer(miss ~ mode + (1 | participant)", "ordinal::clmm(realism ~",
                        "levels = c(\"visual_only\", \"multimodal\")", "fits[[\"tct_s all\"]] <- m", "lmer(log(tct_s) ~"})
    EXPECT_NE(text.str().find(s), std::string::npos) << s << "\n" << text.str();

  // Text: the model after the measure's ANOVA, before the next measure's.
  r = analyze("--models --dv tct_s");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto anova = r.output.find("Mixed ANOVA of tct_s"), model = r.output.find("Model for tct_s (all tasks): lmm_log");
  ASSERT_NE(anova, std::string::npos) << r.output;
  ASSERT_NE(model, std::string::npos) << r.output;
  EXPECT_LT(anova, model);
  EXPECT_NE(r.output.find("Satterthwaite"), std::string::npos);
  r = analyze("--models --dv targets --format markdown");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("not fitted: no variance"), std::string::npos) << r.output;
  // Without --models there are no models.
  r = analyze("--format json --dv tct_s");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_FALSE(nlohmann::json::parse(r.output.substr(r.output.find('{'))).contains("models"));

  // Bad input: exit 2, one line, nothing written.
  const auto not_written = scratch() / "never.R";
  r = analyze("--r-script " + not_written.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--models"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(not_written));
  r = analyze("--models --dv no_such --r-script " + not_written.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists(not_written));
}

}  // namespace
}  // namespace heritage::testing
