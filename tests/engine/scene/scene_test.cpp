// The scene loader: the shipped scenes load, and every kind of bad scene is
// refused as bad input (exit code 2) naming the file and the JSON pointer.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/model.hpp"
#include "engine/scene/scene.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::engine {
namespace {

using nlohmann::json;

class SceneTest : public testing::HeritageTest {
 protected:
  static json shipped(const char* name) {
    std::ifstream in(testing::source_dir() / "protocols/scenes" / name);
    return json::parse(in);
  }
  // Parses a document expected to be refused; returns the error.
  static common::Error refused(const json& doc) {
    auto r = parse_scene(doc, "bad.json");
    EXPECT_FALSE(r.ok());
    if (r.ok()) return {};
    EXPECT_EQ(r.error().kind, common::ErrorKind::bad_input);
    EXPECT_EQ(r.error().exit_code(), 2);
    EXPECT_EQ(r.error().file, "bad.json");
    return r.error();
  }
};

TEST_F(SceneTest, ShippedScenesLoad) {
  for (const char* name : {"ceramic_glazing.json", "silk_embroidery.json", "combined_test.json"}) {
    auto scene = load_scene(testing::source_dir() / "protocols/scenes" / name);
    ASSERT_TRUE(scene.ok()) << scene.error().message();
    EXPECT_FALSE(scene->name.empty());
  }
}

TEST_F(SceneTest, SeedUnitsAreConvertedToSI) {
  auto scene = load_scene(testing::source_dir() / "protocols/scenes/ceramic_glazing.json");
  ASSERT_TRUE(scene.ok());
  EXPECT_DOUBLE_EQ(scene->vase->contact.stiffness_N_per_m, 800.0);  // 0.8 N/mm
  auto silk = load_scene(testing::source_dir() / "protocols/scenes/silk_embroidery.json");
  ASSERT_TRUE(silk.ok());
  EXPECT_DOUBLE_EQ(silk->embroidery->spacing_m, 0.003);
  EXPECT_DOUBLE_EQ(silk->hoop->puncture.hole_radius_m, 0.0005);
  // alpha in N/mm^beta converts with beta: 0.2309 N/mm^1.5 = 0.2309 * 1000^1.5 N/m^1.5.
  json doc = shipped("silk_embroidery.json");
  auto& p = doc["objects"]["hoop"]["puncture"];
  p.erase("alpha_N_per_m_pow_beta");
  p["alpha_N_per_mm_pow_beta"] = 0.2309;
  auto r = parse_scene(doc, "x.json");
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_NEAR(r->hoop->puncture.alpha_N_per_m_pow_beta, 0.2309 * std::pow(1000.0, 1.5), 1e-9);
}

// Every SI key takes its seed-unit spelling, derived from the unit suffix in
// one place (common::seed_unit_key), and the puncture section takes the
// protocol's older names of three fields.
TEST_F(SceneTest, UnitSpellingsAndOlderNamesHaveOneMeaning) {
  EXPECT_EQ(common::seed_unit_key("stiffness_N_per_m")->key, "stiffness_N_per_mm");
  EXPECT_EQ(common::seed_unit_key("stiffness_N_per_m")->to_si, 1e3);
  EXPECT_EQ(common::seed_unit_key("lateral_damping_Ns_per_m")->key, "lateral_damping_Ns_per_mm");
  EXPECT_EQ(common::seed_unit_key("deposition_rate_m_per_s")->key, "deposition_rate_mm_per_s");
  EXPECT_EQ(common::seed_unit_key("deposition_rate_m_per_s")->to_si, 1e-3);
  EXPECT_EQ(common::seed_unit_key("hole_radius_m")->key, "hole_radius_mm");
  EXPECT_FALSE(common::seed_unit_key("damping_Ns_per_m3").has_value());
  EXPECT_FALSE(common::seed_unit_key("alpha_N_per_m_pow_beta").has_value());

  json doc = shipped("silk_embroidery.json");
  auto& p = doc["objects"]["hoop"]["puncture"];
  p["lateral_damping_Ns_per_mm"] = 0.25e-3;
  p.erase("lateral_damping_Ns_per_m");
  p["pop_drop_N"] = 0.8;
  p.erase("drop_force_N");
  p["shaft_normal_force_N"] = 0.6;
  p.erase("grip_normal_force_N");
  auto r = parse_scene(doc, "x.json");
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_DOUBLE_EQ(r->hoop->puncture.lateral_damping_Ns_per_m, 0.25);
  EXPECT_EQ(r->hoop->puncture.drop_force_N, 0.8);
  EXPECT_EQ(r->hoop->puncture.grip_normal_force_N, 0.6);
  // A range error names the key the file used.
  p["pop_drop_N"] = 5.0;
  EXPECT_EQ(refused(doc).field, "/objects/hoop/puncture/pop_drop_N");
  // Two spellings of one quantity are refused.
  p["pop_drop_N"] = 0.8;
  p["drop_force_N"] = 0.8;
  EXPECT_EQ(refused(doc).field, "/objects/hoop/puncture/pop_drop_N");
}

TEST_F(SceneTest, TheTaskKindAndItsMaterialComeFromTheScene) {
  auto silk = load_scene(testing::source_dir() / "protocols/scenes/silk_embroidery.json");
  ASSERT_TRUE(silk.ok());
  EXPECT_EQ(silk->task_kind(), TaskKind::embroidery);
  EXPECT_EQ(silk->task_material(TaskKind::embroidery)->name, silk->hoop->fabric_material);
  EXPECT_EQ(shading_model(silk->task_material(TaskKind::embroidery)->shading), ShadingModel::kajiya_kay);
  auto vase = load_scene(testing::source_dir() / "protocols/scenes/ceramic_glazing.json");
  ASSERT_TRUE(vase.ok());
  EXPECT_EQ(vase->task_kind(), TaskKind::glazing);
  EXPECT_EQ(shading_model(vase->task_material(TaskKind::glazing)->shading), ShadingModel::cook_torrance);
  auto both = load_scene(testing::source_dir() / "protocols/scenes/combined_test.json");
  ASSERT_TRUE(both.ok());
  EXPECT_FALSE(both->task_kind().has_value());
  // reshade keeps the colour.
  const Shading bp = reshade(silk->task_material(TaskKind::embroidery)->shading, ShadingModel::blinn_phong);
  EXPECT_EQ(std::get<BlinnPhongShading>(bp).diffuse_color_linear,
            std::get<KajiyaKayShading>(silk->task_material(TaskKind::embroidery)->shading).thread_color_linear);
}

TEST_F(SceneTest, NegativeStiffnessNamesTheKeyTheFileUsed) {
  json doc = shipped("ceramic_glazing.json");
  doc["objects"]["vase"]["contact"]["stiffness_N_per_mm"] = -0.8;
  const auto e = refused(doc);
  EXPECT_EQ(e.field, "/objects/vase/contact/stiffness_N_per_mm");
  EXPECT_NE(e.reason.find("> 0"), std::string::npos) << e.reason;
  EXPECT_EQ(e.message().find('\n'), std::string::npos);
}

TEST_F(SceneTest, NaNIsRefused) {
  std::ifstream in(testing::source_dir() / "protocols/scenes/ceramic_glazing.json");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto pos = text.find("\"roughness\": 0.15");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, std::string("\"roughness\": 0.15").size(), "\"roughness\": NaN");
  auto r = parse_scene_text(text, "nan.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().exit_code(), 2);
  EXPECT_NE(r.error().reason.find("line"), std::string::npos) << r.error().message();
  EXPECT_NE(r.error().reason.find("NaN"), std::string::npos) << r.error().message();
  // NaN set in code (a protocol override) is caught by validation, naming the field.
  auto scene = load_scene(testing::source_dir() / "protocols/scenes/ceramic_glazing.json");
  ASSERT_TRUE(scene.ok());
  scene->vase->contact.damping_Ns_per_m = std::numeric_limits<double>::quiet_NaN();
  auto m = Model::build(*scene);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().field, "/objects/vase/contact/damping_Ns_per_m");
  EXPECT_NE(m.error().reason.find("finite"), std::string::npos);
}

// As the protocol loader (found by fuzz_protocol): a number beyond a double's
// range is nlohmann's out_of_range (406), refused as bad input, not thrown.
TEST_F(SceneTest, NumberBeyondDoubleIsBadInput) {
  auto r = parse_scene_text("{\"name\": \"x\", \"event_capacity\": 1e999}", "huge.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().exit_code(), 2);
  EXPECT_EQ(r.error().file, "huge.json");
  EXPECT_NE(r.error().reason.find("number overflow"), std::string::npos) << r.error().message();
}

TEST_F(SceneTest, UnknownEffect) {
  json doc = shipped("ceramic_glazing.json");
  doc["effects"].push_back("shading:phong");
  const auto e = refused(doc);
  EXPECT_EQ(e.field, "/effects/3");
  EXPECT_NE(e.reason.find("unknown effect"), std::string::npos);
}

TEST_F(SceneTest, EffectWhoseMaterialIsMissing) {
  {  // a shading effect no material uses
    json doc = shipped("ceramic_glazing.json");
    doc["effects"].push_back("shading:kajiya_kay");
    const auto e = refused(doc);
    EXPECT_EQ(e.field, "/effects");
    EXPECT_NE(e.reason.find("shading:kajiya_kay"), std::string::npos);
  }
  {  // the vase's material is not defined
    json doc = shipped("ceramic_glazing.json");
    doc["materials"].erase("porcelain");
    const auto e = refused(doc);
    EXPECT_EQ(e.field, "/objects/vase/material");
  }
  {  // puncture named, but the fabric's material is missing
    json doc = shipped("silk_embroidery.json");
    doc["objects"]["hoop"]["fabric_material"] = "linen";
    const auto e = refused(doc);
    EXPECT_EQ(e.field, "/objects/hoop/fabric_material");
  }
  {  // puncture named, no hoop at all
    json doc = shipped("silk_embroidery.json");
    doc["objects"].erase("hoop");
    const auto e = refused(doc);
    EXPECT_EQ(e.field, "/effects");
    EXPECT_NE(e.reason.find("puncture"), std::string::npos);
  }
  {  // a material's shading model is not among the effects
    json doc = shipped("silk_embroidery.json");
    doc["effects"] = json::array({"puncture", "fabric_deformation", "shading:cook_torrance"});
    const auto e = refused(doc);
    EXPECT_EQ(e.field, "/materials/silk/shading/model");
  }
}

TEST_F(SceneTest, StructuralErrorsNameTheField) {
  struct Case {
    const char* what;
    std::function<void(json&)> edit;
    const char* field;
  };
  const std::vector<Case> cases = {
      {"unknown field", [](json& d) { d["objects"]["vase"]["stifness"] = 1; }, "/objects/vase/stifness"},
      {"both units", [](json& d) { d["objects"]["vase"]["contact"]["stiffness_N_per_m"] = 800; },
       "/objects/vase/contact/stiffness_N_per_mm"},
      {"wrong type", [](json& d) { d["objects"]["vase"]["profile_samples"] = "many"; }, "/objects/vase/profile_samples"},
      {"heights not increasing", [](json& d) { d["objects"]["vase"]["profile_m"][2][1] = 0.01; },
       "/objects/vase/profile_m/2/1"},
      {"zero radius", [](json& d) { d["objects"]["vase"]["profile_m"][0][0] = 0.0; }, "/objects/vase/profile_m/0/0"},
      {"band reversed", [](json& d) { d["tasks"]["glazing"]["target_band_end"] = 0.05; },
       "/tasks/glazing/target_band_end"},
      {"missing name", [](json& d) { d.erase("name"); }, "/name"},
      {"task without effect", [](json& d) { d["effects"] = json::array({"rigid_contact", "shading:cook_torrance"}); },
       "/tasks/glazing"},
  };
  for (const auto& c : cases) {
    json doc = shipped("ceramic_glazing.json");
    c.edit(doc);
    const auto e = refused(doc);
    EXPECT_EQ(e.field, c.field) << c.what << ": " << e.message();
  }
  json silk = shipped("silk_embroidery.json");
  silk["objects"]["hoop"]["puncture"]["drop_force_N"] = 2.0;
  EXPECT_EQ(refused(silk).field, "/objects/hoop/puncture/drop_force_N");
  silk = shipped("silk_embroidery.json");
  silk["tasks"]["embroidery"]["stitch_count"] = 40;  // 117 mm of stencil in a 50 mm hoop
  EXPECT_EQ(refused(silk).field, "/tasks/embroidery/stitch_count");
}

TEST_F(SceneTest, MissingFileIsBadInput) {
  auto r = load_scene(scratch() / "nope.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().exit_code(), 2);
}

TEST_F(SceneTest, RoundTripsThroughJson) {
  for (const char* name : {"ceramic_glazing.json", "silk_embroidery.json", "combined_test.json"}) {
    auto a = load_scene(testing::source_dir() / "protocols/scenes" / name);
    ASSERT_TRUE(a.ok());
    const json ja = scene_to_json(*a);
    auto b = parse_scene(ja, "roundtrip.json");
    ASSERT_TRUE(b.ok()) << b.error().message();
    EXPECT_EQ(scene_to_json(*b), ja) << name;
  }
}

TEST_F(SceneTest, OverridesInCodeAreValidatedAgain) {
  auto scene = load_scene(testing::source_dir() / "protocols/scenes/silk_embroidery.json");
  ASSERT_TRUE(scene.ok());
  scene->embroidery->stitch_count = 6;
  scene->hoop->puncture.yield_force_N = 1.0;
  EXPECT_TRUE(Model::build(*scene).ok());
  // The Blinn-Phong ablation: change the silk's shading, then sync the effect bits.
  for (Material& m : scene->materials)
    if (m.name == "silk") m.shading = BlinnPhongShading{};
  EXPECT_FALSE(Model::build(*scene).ok());
  sync_shading_effects(*scene);
  auto m = Model::build(*scene);
  ASSERT_TRUE(m.ok()) << m.error().message();
  EXPECT_TRUE(m->has(Effect::shading_blinn_phong));
  EXPECT_FALSE(m->has(Effect::shading_kajiya_kay));
  scene->hoop->puncture.alpha_N_per_m_pow_beta = -1;
  auto bad = Model::build(*scene);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().field, "/objects/hoop/puncture/alpha_N_per_m_pow_beta");
}

}  // namespace
}  // namespace heritage::engine
