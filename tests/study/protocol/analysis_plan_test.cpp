// The analysis plan of a protocol (issue 17 item 4): the replication
// protocol's plan loads as written, and each kind of bad field is refused
// with the protocol file, the field's JSON pointer and the reason.
#include <nlohmann/json.hpp>

#include <fstream>
#include <functional>

#include "study/protocol/analysis_plan.hpp"
#include "study/protocol/loader.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study {
namespace {

nlohmann::json replication() {
  std::ifstream in(testing::source_dir() / "protocols/paper-replication.json");
  return nlohmann::json::parse(in);
}

common::Result<Protocol> parse(const nlohmann::json& j) {
  return parse_protocol(j.dump(2), "protocols/x.json", testing::source_dir() / "protocols");
}

class AnalysisPlanTest : public testing::HeritageTest {};

TEST_F(AnalysisPlanTest, TheReplicationPlanLoadsAsWritten) {
  auto p = load_protocol(testing::source_dir() / "protocols/paper-replication.json");
  ASSERT_TRUE(p.ok()) << p.error().message();
  ASSERT_TRUE(p->analysis_plan.has_value());
  const AnalysisPlan& plan = *p->analysis_plan;
  EXPECT_DOUBLE_EQ(plan.alpha, 0.05);
  EXPECT_EQ(plan.correction, Correction::holm);
  ASSERT_EQ(plan.measures.size(), 6u);
  EXPECT_EQ(plan.measures[0].measure, "tct_s");
  EXPECT_TRUE(plan.measures[0].primary);
  EXPECT_EQ(plan.measures[5].measure, "realism");
  EXPECT_EQ(plan.measures[5].model, MeasureModel::clmm);
  EXPECT_FALSE(plan.measures[5].primary);
  ASSERT_EQ(plan.hypotheses.size(), 7u);
  EXPECT_EQ(plan.hypotheses[0].effect, "mode");
  ASSERT_TRUE(plan.hypotheses[0].direction.has_value());
  EXPECT_EQ(plan.hypotheses[0].direction->lower, "multimodal");
  EXPECT_EQ(plan.hypotheses[0].direction->higher, "visual_only");
  EXPECT_FALSE(plan.hypotheses[1].direction.has_value());  // the interaction: two-sided
  // "visual_only < multimodal" and "multimodal > visual_only" mean the same.
  EXPECT_EQ(plan.hypotheses[5].direction->lower, "visual_only");
  ASSERT_EQ(plan.exclusions.size(), 5u);
  EXPECT_EQ(plan.exclusions[1].kind, ExclusionKind::servo_overruns);
  EXPECT_EQ(plan.exclusions[1].max_per_trial, 100);
  EXPECT_EQ(plan.exclusions[1].max_per_session, 1000);
  EXPECT_DOUBLE_EQ(plan.exclusions[2].max_fraction, 0.05);
  ASSERT_TRUE(plan.power.has_value());
  EXPECT_DOUBLE_EQ(plan.power->effect_size_f, 0.25);
}

TEST_F(AnalysisPlanTest, DefaultsAndTheOtherSpellingOfADirection) {
  auto j = replication();
  j["analysis_plan"] = {{"primary", {{{"measure", "tct_s"}, {"model", "lmm_log"}}}},
                        {"hypotheses", {{{"id", "H1"}, {"text", "t"}, {"measure", "tct_s"}, {"effect", "mode"},
                                         {"direction", "visual_only > multimodal"}}}}};
  auto p = parse(j);
  ASSERT_TRUE(p.ok()) << p.error().message();
  EXPECT_DOUBLE_EQ(p->analysis_plan->alpha, 0.05);
  EXPECT_EQ(p->analysis_plan->correction, Correction::holm);
  EXPECT_TRUE(p->analysis_plan->exclusions.empty());
  EXPECT_FALSE(p->analysis_plan->power.has_value());
  EXPECT_EQ(p->analysis_plan->hypotheses[0].direction->lower, "multimodal");
  EXPECT_EQ(p->analysis_plan->measures[0].model, MeasureModel::lmm_log);
}

TEST_F(AnalysisPlanTest, AProtocolWithoutAPlanHasNone) {
  auto j = replication();
  j.erase("analysis_plan");
  auto p = parse(j);
  ASSERT_TRUE(p.ok()) << p.error().message();
  EXPECT_FALSE(p->analysis_plan.has_value());
}

TEST_F(AnalysisPlanTest, EveryModelNameIsKnownAndRoundTrips) {
  for (const auto& name : measure_model_names()) {
    const auto m = measure_model_named(name);
    ASSERT_TRUE(m.has_value()) << name;
    EXPECT_EQ(to_string(*m), name);
  }
  EXPECT_FALSE(measure_model_named("lmer").has_value());
}

TEST_F(AnalysisPlanTest, CanonicalTextSortsKeysAndDropsSpace) {
  const auto a = nlohmann::json::parse(R"({"b": 1, "a": [1, 2]})");
  const auto b = nlohmann::json::parse("{\"a\":[1,2],\n \"b\":1}");
  EXPECT_EQ(plan_canonical_json(a), R"({"a":[1,2],"b":1})");
  EXPECT_EQ(plan_canonical_json(a), plan_canonical_json(b));
}

struct BadPlan {
  const char* name;
  std::function<void(nlohmann::json&)> edit;  // of the plan object
  const char* pointer;
  const char* reason;
};

class BadPlanTest : public testing::HeritageTest, public ::testing::WithParamInterface<BadPlan> {};

TEST_P(BadPlanTest, NamesFileFieldAndReason) {
  auto j = replication();
  GetParam().edit(j["analysis_plan"]);
  auto p = parse(j);
  ASSERT_FALSE(p.ok()) << GetParam().name;
  EXPECT_EQ(p.error().exit_code(), 2);
  const std::string msg = p.error().message();
  EXPECT_NE(msg.find("protocols/x.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find(GetParam().pointer), std::string::npos) << msg;
  EXPECT_NE(msg.find(GetParam().reason), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Fields, BadPlanTest,
    ::testing::Values(
        BadPlan{"NotAnObject", [](nlohmann::json& a) { a = 3; }, "/analysis_plan", "object"},
        BadPlan{"UnknownKey", [](nlohmann::json& a) { a["alfa"] = 0.05; }, "/analysis_plan/alfa", ""},
        BadPlan{"AlphaTooLarge", [](nlohmann::json& a) { a["alpha"] = 0.7; }, "/analysis_plan/alpha", ""},
        BadPlan{"UnknownCorrection", [](nlohmann::json& a) { a["correction"] = "sidak"; }, "/analysis_plan/correction", "sidak"},
        BadPlan{"NoPrimary", [](nlohmann::json& a) { a.erase("primary"); }, "/analysis_plan/primary", ""},
        BadPlan{"UnknownModel", [](nlohmann::json& a) { a["primary"][0]["model"] = "lmer"; }, "/analysis_plan/primary/0/model",
                "unknown model \"lmer\"; expected one of anova, lmm, lmm_log, glmm_binomial, glmm_poisson, clmm, art"},
        BadPlan{"BadMeasureName", [](nlohmann::json& a) { a["secondary"][1]["measure"] = "TLX Physical"; },
                "/analysis_plan/secondary/1/measure", "is not a measure name"},
        BadPlan{"MeasureTwice", [](nlohmann::json& a) { a["secondary"][0]["measure"] = "tct_s"; },
                "/analysis_plan/secondary/0/measure", "planned twice"},
        BadPlan{"UnknownMeasureKey", [](nlohmann::json& a) { a["primary"][0]["family"] = "gaussian"; },
                "/analysis_plan/primary/0/family", ""},
        BadPlan{"NoHypotheses", [](nlohmann::json& a) { a["hypotheses"] = nlohmann::json::array(); },
                "/analysis_plan/hypotheses", ""},
        BadPlan{"HypothesisOfAnUnplannedMeasure", [](nlohmann::json& a) { a["hypotheses"][0]["measure"] = "retries"; },
                "/analysis_plan/hypotheses/0/measure", "is not a primary or secondary measure"},
        BadPlan{"HypothesisTwice", [](nlohmann::json& a) { a["hypotheses"][1]["id"] = "H1"; }, "/analysis_plan/hypotheses/1/id",
                "defined twice"},
        BadPlan{"EffectOfNoFactor", [](nlohmann::json& a) { a["hypotheses"][0]["effect"] = "shader"; },
                "/analysis_plan/hypotheses/0/effect", "'shader' is not a factor of the design (mode, material)"},
        BadPlan{"EffectNamesAFactorTwice", [](nlohmann::json& a) { a["hypotheses"][1]["effect"] = "mode:mode"; },
                "/analysis_plan/hypotheses/1/effect", "names 'mode' twice"},
        BadPlan{"DirectionSyntax", [](nlohmann::json& a) { a["hypotheses"][0]["direction"] = "lower"; },
                "/analysis_plan/hypotheses/0/direction", "is neither"},
        BadPlan{"DirectionLevel", [](nlohmann::json& a) { a["hypotheses"][0]["direction"] = "haptic < visual_only"; },
                "/analysis_plan/hypotheses/0/direction", "'haptic' is not a level of 'mode'"},
        BadPlan{"DirectionOfAnInteraction", [](nlohmann::json& a) { a["hypotheses"][1]["direction"] = "multimodal < visual_only"; },
                "/analysis_plan/hypotheses/1/direction", "needs a one-factor effect"},
        BadPlan{"DirectionWithItself", [](nlohmann::json& a) { a["hypotheses"][0]["direction"] = "multimodal < multimodal"; },
                "/analysis_plan/hypotheses/0/direction", "with itself"},
        BadPlan{"UnknownRule", [](nlohmann::json& a) { a["exclusions"][0]["rule"] = "outliers"; },
                "/analysis_plan/exclusions/0/rule", "'outliers' is not one of"},
        BadPlan{"RuleTwice", [](nlohmann::json& a) { a["exclusions"][4]["rule"] = "device_lost"; },
                "/analysis_plan/exclusions/4/rule", "given twice"},
        BadPlan{"OverrunsWithoutAThreshold",
                [](nlohmann::json& a) { a["exclusions"][1] = {{"rule", "servo_overruns"}}; }, "/analysis_plan/exclusions/1/rule",
                "needs max_per_trial or max_per_session"},
        BadPlan{"NegativeOverruns", [](nlohmann::json& a) { a["exclusions"][1]["max_per_trial"] = -1; },
                "/analysis_plan/exclusions/1/max_per_trial", ""},
        BadPlan{"DroppedWithoutAFraction", [](nlohmann::json& a) { a["exclusions"][2].erase("max_fraction"); },
                "/analysis_plan/exclusions/2/max_fraction", ""},
        BadPlan{"ThresholdOnTheWrongRule", [](nlohmann::json& a) { a["exclusions"][3]["max_fraction"] = 0.1; },
                "/analysis_plan/exclusions/3/max_fraction", ""},
        BadPlan{"NoEffectSize", [](nlohmann::json& a) { a["power"].erase("effect_size_f"); }, "/analysis_plan/power/effect_size_f", ""},
        BadPlan{"PowerOfOne", [](nlohmann::json& a) { a["power"]["target_power"] = 1.0; }, "/analysis_plan/power/target_power", ""}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace heritage::study
