// The protocol loader: the shipped protocols load with the seed's design and
// SI conversions, and each kind of bad field is refused with its JSON pointer.
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "study/protocol/loader.hpp"
#include "study/protocol/scene_overrides.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study {
namespace {

class ProtocolLoaderTest : public testing::HeritageTest {
 protected:
  static std::string read(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static nlohmann::json replication() {
    return nlohmann::json::parse(read(testing::source_dir() / "protocols/paper-replication.json"));
  }
  static common::Result<Protocol> parse(const nlohmann::json& j) {
    return parse_protocol(j.dump(2), "p.json", testing::source_dir() / "protocols");
  }
};

TEST_F(ProtocolLoaderTest, EveryShippedProtocolLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::source_dir() / "protocols")) {
    if (entry.path().extension() != ".json") continue;
    auto p = load_protocol(entry.path());
    EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().message());
    ++count;
  }
  EXPECT_GE(count, 1);
}

TEST_F(ProtocolLoaderTest, ReplicationIsTheSeedDesign) {
  auto p = load_protocol(testing::source_dir() / "protocols/paper-replication.json");
  ASSERT_TRUE(p.ok()) << p.error().message();
  EXPECT_EQ(p->target_n, 120);
  ASSERT_EQ(p->between.size(), 1u);
  EXPECT_EQ(p->between[0].name, "mode");
  EXPECT_EQ(p->between[0].levels, (std::vector<std::string>{"visual_only", "multimodal"}));
  EXPECT_EQ(p->between[0].ratio, (std::vector<int>{1, 1}));
  ASSERT_EQ(p->within.size(), 1u);
  EXPECT_EQ(p->within[0].name, "material");
  EXPECT_EQ(p->within[0].levels, (std::vector<std::string>{"ceramic", "embroidery"}));
  EXPECT_TRUE(p->stratification.by_gender);
  ASSERT_EQ(p->overrides.size(), 1u);
  EXPECT_EQ(p->overrides[0].n, 20);
  EXPECT_EQ(p->overrides[0].shader, engine::ShadingModel::blinn_phong);
  EXPECT_EQ(p->overrides[0].tasks, std::vector<std::string>{"embroidery"});
  // The seed's k_c = 0.8 N/mm is 800 N/m inside the code.
  EXPECT_DOUBLE_EQ(p->rigid_contact.stiffness_N_per_m, 800.0);
  // 0.42 N/mm^1.5 at x = 2 mm must give the same force as the SI alpha at 0.002 m.
  const double f_mm = 0.42 * std::pow(2.0, 1.5);
  const double f_si = p->puncture.alpha_N_per_m_pow_beta * std::pow(0.002, p->puncture.beta);
  EXPECT_NEAR(f_si, f_mm, 1e-12);
  ASSERT_NE(p->find_task("embroidery"), nullptr);
  EXPECT_DOUBLE_EQ(*p->find_task("embroidery")->error_tolerance_m, 1.0e-3);
  // 800 N/m is beyond the Touch's stock range; the protocol enables passivity control.
  EXPECT_FALSE(p->haptics.wall_check.ok());
  EXPECT_TRUE(p->haptics.passivity_control);
  EXPECT_EQ(p->find_modality("multimodal")->haptics, true);
  EXPECT_EQ(p->find_modality("visual_only")->input, "mouse");
  EXPECT_FALSE(p->source_text.empty());
}

struct BadField {
  const char* pointer;   // field to change ("-" suffix removes it)
  nlohmann::json value;  // new value (null with remove = true deletes the key)
  bool remove;
  const char* expected_field;
  const char* reason_contains;
};

class BadProtocolTest : public ProtocolLoaderTest, public ::testing::WithParamInterface<BadField> {};

TEST_P(BadProtocolTest, NamesThePointer) {
  const BadField& c = GetParam();
  nlohmann::json j = replication();
  const nlohmann::json::json_pointer ptr(c.pointer);
  if (c.remove) {
    j[ptr.parent_pointer()].erase(ptr.back());
  } else {
    j[ptr] = c.value;
  }
  auto p = parse(j);
  ASSERT_FALSE(p.ok()) << "accepted a bad " << c.pointer;
  EXPECT_EQ(p.error().kind, common::ErrorKind::bad_input);
  EXPECT_EQ(p.error().file, "p.json");
  EXPECT_EQ(p.error().field, c.expected_field) << p.error().message();
  EXPECT_NE(p.error().reason.find(c.reason_contains), std::string::npos) << p.error().message();
}

INSTANTIATE_TEST_SUITE_P(
    Fields, BadProtocolTest,
    ::testing::Values(
        BadField{"/format_version", 2, false, "/format_version", "must be in [1, 1]"},
        BadField{"/id", "Paper Replication", false, "/id", "a-z"},
        BadField{"/seed", -1, false, "/seed", "must be in"},
        BadField{"/design/target_n", "120", false, "/design/target_n", "must be an integer"},
        BadField{"/design/target_n", nullptr, true, "/design/target_n", "is required"},
        BadField{"/design/between/0/levels", {"visual_only"}, false, "/design/between/0/levels", "at least 2"},
        BadField{"/design/between/0/levels/1", "visual_only", false, "/design/between/0/levels/1", "appears twice"},
        BadField{"/design/between/0/ratio", {1, 1, 1}, false, "/design/between/0/ratio", "one entry per level"},
        BadField{"/design/within/0/order", "random", false, "/design/within/0/order", "is not one of"},
        BadField{"/design/stratification/block_sizes/1", 3, false, "/design/stratification/block_sizes/1",
                 "not a multiple"},
        BadField{"/design/stratification/table_factor", 1.1, false, "/design/stratification/table_factor", "[1.2, 10]"},
        BadField{"/design/stratification/variables/0", "income", false, "/design/stratification/variables/0",
                 "not a stratification variable"},
        BadField{"/design/overrides/0/n", 61, false, "/design/overrides/0/n", "exceeds the arm"},
        BadField{"/design/overrides/0/where/mode", "vr", false, "/design/overrides/0/where/mode", "must be a level"},
        BadField{"/design/overrides/0/tasks/0", "weaving", false, "/design/overrides/0/tasks/0", "not a task id"},
        BadField{"/design/overrides/0/set/shader", "phong", false, "/design/overrides/0/set/shader", "is not one of"},
        BadField{"/tasks/0/scene", "scenes/missing.json", false, "/tasks/0/scene", "does not exist"},
        BadField{"/tasks/1/within_level", "wood", false, "/tasks/1/within_level", "not a level of within factor"},
        BadField{"/tasks/0/time_limit_s", -5, false, "/tasks/0/time_limit_s", "must be positive"},
        BadField{"/physics/rigid_contact/stiffness_N_per_mm", -0.8, false, "/physics/rigid_contact/stiffness_N_per_mm",
                 "must be > 0"},
        BadField{"/physics/rigid_contact/damping_Ns_per_m", nullptr, true, "/physics/rigid_contact/damping_Ns_per_m",
                 "is required"},
        BadField{"/physics/puncture/pop_drop_N", 1.5, false, "/physics/puncture/pop_drop_N",
                 "must not exceed yield_force_N"},
        BadField{"/physics/puncture/pop_drop_N", nullptr, true, "/physics/puncture/pop_drop_N", "is required"},
        BadField{"/physics/puncture/drop_force_N", 0.7, false, "/physics/puncture/pop_drop_N", "conflicts with drop_force_N"},
        BadField{"/physics/puncture/beta", 20, false, "/physics/puncture/beta", "must be in"},
        BadField{"/haptics/passivity_control", false, false, "/physics/rigid_contact/stiffness_N_per_mm",
                 "passivity control"},
        BadField{"/modality/levels/multimodal/input", "joystick", false, "/modality/levels/multimodal/input",
                 "is not one of"},
        BadField{"/modality/levels/visual_only/haptics", true, false, "/modality/levels/visual_only/haptics",
                 "needs input 'haptic_stylus'"},
        BadField{"/telemetry/rate_Hz", 5000, false, "/telemetry/rate_Hz", "must be in"},
        BadField{"/physics/rigid_contact/stiffnes_N_per_mm", 0.8, false, "/physics/rigid_contact/stiffnes_N_per_mm",
                 "is not a known field"},
        BadField{"/questionnaires/sus", nlohmann::json::object(), false, "/questionnaires/sus", "is not a known field"}));

TEST_F(ProtocolLoaderTest, NanIsRefused) {
  // JSON has no NaN literal; nlohmann serialises NaN as null, which is a type error.
  nlohmann::json j = replication();
  j["physics"]["puncture"]["yield_force_N"] = std::nan("");
  auto p = parse(j);
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().field, "/physics/puncture/yield_force_N");
}

TEST_F(ProtocolLoaderTest, SyntaxErrorNamesLineAndColumn) {
  auto p = parse_protocol("{\n  \"id\": \"x\",\n  oops\n}", "broken.json", ".");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().file, "broken.json");
  EXPECT_EQ(p.error().field, "3:3");
  EXPECT_NE(p.error().reason.find("invalid JSON"), std::string::npos);
}

// Found by fuzz_protocol: nlohmann reports a number beyond a double's range
// as out_of_range (406), not parse_error, and the loader let it escape
// (std::terminate).
TEST_F(ProtocolLoaderTest, NumberBeyondDoubleIsBadInput) {
  auto p = parse_protocol("{\n  \"format_Xersion\":33333333300E6774<77glea", "huge.json", ".");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().exit_code(), 2);
  EXPECT_EQ(p.error().file, "huge.json");
  EXPECT_NE(p.error().reason.find("number overflow"), std::string::npos) << p.error().message();
}

TEST_F(ProtocolLoaderTest, MissingFileIsBadInput) {
  auto p = load_protocol(scratch() / "nope.json");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().exit_code(), 2);
}

TEST_F(ProtocolLoaderTest, StiffnessOverrideAllowsRunningWithoutPassivity) {
  nlohmann::json j = replication();
  j["haptics"]["passivity_control"] = false;
  j["haptics"]["stiffness_override"] = true;
  auto p = parse(j);
  ASSERT_TRUE(p.ok()) << p.error().message();
  EXPECT_FALSE(p->haptics.wall_check.ok());
  EXPECT_NE(p->haptics.wall_check.explanation.find("buzz"), std::string::npos);
}

// The physics section is the engine's contact and puncture sections: the
// engine's key names and SI units are accepted beside the protocol's own
// (pop_drop_N, pop_duration_s, shaft_normal_force_N, N/mm) with the same meaning.
TEST_F(ProtocolLoaderTest, PhysicsTakesTheEnginesSpellingsWithTheSameMeaning) {
  auto seed = parse(replication());
  ASSERT_TRUE(seed.ok()) << seed.error().message();
  nlohmann::json j = replication();
  auto& rc = j["physics"]["rigid_contact"];
  rc["stiffness_N_per_m"] = rc["stiffness_N_per_mm"].get<double>() * 1e3;
  rc.erase("stiffness_N_per_mm");
  auto& pu = j["physics"]["puncture"];
  for (const auto& [old_key, engine_key] : {std::pair{"pop_drop_N", "drop_force_N"}, std::pair{"pop_duration_s", "drop_time_s"},
                                           std::pair{"shaft_normal_force_N", "grip_normal_force_N"}}) {
    pu[engine_key] = pu[old_key];
    pu.erase(old_key);
  }
  pu["alpha_N_per_m_pow_beta"] = seed->puncture.alpha_N_per_m_pow_beta;
  pu.erase("alpha_N_per_mm_pow_beta");
  pu["hole_radius_mm"] = 0.7;  // a key the protocol did not know before, in the seed's unit
  auto p = parse(j);
  ASSERT_TRUE(p.ok()) << p.error().message();
  EXPECT_EQ(p->rigid_contact.stiffness_N_per_m, seed->rigid_contact.stiffness_N_per_m);
  EXPECT_EQ(p->puncture.drop_force_N, seed->puncture.drop_force_N);
  EXPECT_EQ(p->puncture.drop_time_s, seed->puncture.drop_time_s);
  EXPECT_EQ(p->puncture.grip_normal_force_N, seed->puncture.grip_normal_force_N);
  EXPECT_EQ(p->puncture.alpha_N_per_m_pow_beta, seed->puncture.alpha_N_per_m_pow_beta);
  EXPECT_DOUBLE_EQ(p->puncture.hole_radius_m, 0.7e-3);
  EXPECT_DOUBLE_EQ(seed->puncture.drop_force_N, 0.7);
  EXPECT_DOUBLE_EQ(seed->puncture.grip_normal_force_N, 0.6);
}

// Applying a protocol to a scene assigns its physics: every field of the
// scene's contact and puncture is the protocol's, whatever the scene file said.
TEST_F(ProtocolLoaderTest, ApplyingAProtocolAssignsItsPhysics) {
  nlohmann::json j = replication();
  j["physics"]["rigid_contact"]["ramp_time_s"] = 0.25;
  j["physics"]["puncture"]["max_holes"] = 17;
  auto p = parse(j);
  ASSERT_TRUE(p.ok()) << p.error().message();
  auto glazing = scene_for_task(*p, *p->find_task("glazing"), std::nullopt);
  ASSERT_TRUE(glazing.ok()) << glazing.error().message();
  const engine::ContactParams& c = glazing->vase->contact;
  EXPECT_EQ(c.stiffness_N_per_m, p->rigid_contact.stiffness_N_per_m);
  EXPECT_EQ(c.damping_Ns_per_m, 0.5);
  EXPECT_EQ(c.friction_coefficient, 0.2);
  EXPECT_EQ(c.friction_velocity_m_per_s, p->rigid_contact.friction_velocity_m_per_s);
  EXPECT_EQ(c.ramp_time_s, 0.25);
  auto embroidery = scene_for_task(*p, *p->find_task("embroidery"), std::string("blinn_phong"));
  ASSERT_TRUE(embroidery.ok()) << embroidery.error().message();
  const engine::PunctureParams& u = embroidery->hoop->puncture;
  EXPECT_EQ(u.alpha_N_per_m_pow_beta, p->puncture.alpha_N_per_m_pow_beta);
  EXPECT_EQ(u.drop_force_N, 0.7);
  EXPECT_EQ(u.drop_time_s, 0.005);
  EXPECT_EQ(u.grip_normal_force_N, 0.6);
  EXPECT_EQ(u.max_holes, 17);
  EXPECT_EQ(u.hole_radius_m, p->puncture.hole_radius_m);
  // The shader override reshades the task's own material, the fabric.
  EXPECT_EQ(engine::shading_model(embroidery->task_material(engine::TaskKind::embroidery)->shading),
            engine::ShadingModel::blinn_phong);
  EXPECT_FALSE(scene_for_task(*p, *p->find_task("embroidery"), std::string("phong")).ok());
}

TEST_F(ProtocolLoaderTest, StockStiffnessNeedsNoPassivity) {
  nlohmann::json j = replication();
  j["haptics"]["passivity_control"] = false;
  j["physics"]["rigid_contact"]["stiffness_N_per_mm"] = 0.3;
  j["physics"]["rigid_contact"]["damping_Ns_per_m"] = 0.0;
  auto p = parse(j);
  ASSERT_TRUE(p.ok()) << p.error().message();
  EXPECT_TRUE(p->haptics.wall_check.ok()) << p->haptics.wall_check.explanation;
}

}  // namespace
}  // namespace heritage::study
