// `heritage scene check FILE [--json]`: exit 0 with the effect set and memory
// footprint for a good scene; exit 2 and one line naming file and field for a bad one.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "tests/support/fixture.hpp"

namespace heritage::engine {
namespace {

class SceneCliTest : public testing::HeritageTest {
 protected:
  static std::string bin() { return testing::heritage_bin().string(); }
  static std::string scene(const char* name) { return (testing::source_dir() / "protocols/scenes" / name).string(); }
};

TEST_F(SceneCliTest, ChecksAGoodScene) {
  const auto r = testing::run_command(bin() + " scene check " + scene("ceramic_glazing.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("effects: rigid_contact, glaze_deposition, shading:cook_torrance"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("state memory:"), std::string::npos);
}

TEST_F(SceneCliTest, JsonReportsEffectsAndFootprint) {
  const auto r = testing::run_command(bin() + " scene check --json " + scene("silk_embroidery.json") + " 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["scene"], "silk_embroidery");
  const auto effects = j["effects"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(effects.begin(), effects.end(), "puncture"), effects.end());
  EXPECT_EQ(std::find(effects.begin(), effects.end(), "glaze_deposition"), effects.end());
  EXPECT_GT(j["state_bytes"].get<std::size_t>(), 0u);
  EXPECT_FALSE(j["state_breakdown"].contains("glaze_deposition"));
  EXPECT_EQ(j["tasks"]["embroidery"]["targets"], 20);
}

TEST_F(SceneCliTest, BadSceneExitsTwoNamingTheField) {
  std::ifstream in(scene("ceramic_glazing.json"));
  auto doc = nlohmann::json::parse(in);
  doc["objects"]["vase"]["contact"]["stiffness_N_per_mm"] = -1;
  const auto bad = scratch() / "bad_scene.json";
  std::ofstream(bad) << doc.dump();
  const auto r = testing::run_command(bin() + " scene check " + bad.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(bad.string() + ":/objects/vase/contact/stiffness_N_per_mm: must be > 0"), std::string::npos)
      << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST_F(SceneCliTest, ShippedScenesMatchTheSchema) {
  const auto r = testing::run_command("python3 -c \"import json,sys,jsonschema; s=json.load(open(sys.argv[1])); "
                                      "[jsonschema.validate(json.load(open(f)), s) for f in sys.argv[2:]]\" " +
                                      (testing::source_dir() / "data_schema/scene.schema.json").string() + " " +
                                      scene("ceramic_glazing.json") + " " + scene("silk_embroidery.json") + " " +
                                      scene("combined_test.json"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
}  // namespace heritage::engine
