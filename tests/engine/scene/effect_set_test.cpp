// The effect set: each scene's Model instantiates only the effects it names,
// visible through model.effects(), the State's slots and its memory footprint.
#include <gtest/gtest.h>

#include "engine/model.hpp"
#include "engine/scene/scene.hpp"
#include "engine/state.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::engine {
namespace {

class EffectSetTest : public testing::HeritageTest {
 protected:
  static Model build(const char* name) {
    auto scene = load_scene(testing::source_dir() / "protocols/scenes" / name);
    EXPECT_TRUE(scene.ok()) << (scene.ok() ? "" : scene.error().message());
    auto model = Model::build(*scene);
    EXPECT_TRUE(model.ok()) << (model.ok() ? "" : model.error().message());
    return std::move(model).value();
  }
  static bool listed(const State& s, std::string_view item) {
    for (const auto& i : memory_breakdown(s))
      if (i.name == item) return true;
    return false;
  }
};

static_assert(EffectSet{Effect::puncture}.has(Effect::puncture));
static_assert(!EffectSet{Effect::puncture}.has(Effect::rigid_contact));
static_assert(EffectSet{Effect::puncture, Effect::shading_kajiya_kay}.shading() == EffectSet{Effect::shading_kajiya_kay});
static_assert(EffectSet{Effect::puncture, Effect::shading_kajiya_kay}.simulated() == EffectSet{Effect::puncture});
static_assert(EffectSet{Effect::puncture}.with(Effect::glaze_deposition).without(Effect::puncture) ==
              EffectSet{Effect::glaze_deposition});
static_assert(parse_effect("shading:kajiya_kay") == Effect::shading_kajiya_kay);
static_assert(!parse_effect("shading:phong").has_value());

TEST_F(EffectSetTest, CeramicSceneHasNoPunctureOrFabric) {
  const Model model = build("ceramic_glazing.json");
  EXPECT_EQ(model.effects(), (EffectSet{Effect::rigid_contact, Effect::glaze_deposition, Effect::shading_cook_torrance}));
  EXPECT_EQ(model.fabric(), nullptr);
  EXPECT_EQ(model.stencil(), nullptr);
  EXPECT_NE(model.vase_surface(), nullptr);
  EXPECT_NE(model.glaze_map(), nullptr);
  const State state = make_state(model);
  EXPECT_FALSE(state.puncture);
  EXPECT_FALSE(state.fabric);
  EXPECT_FALSE(state.embroidery);
  EXPECT_TRUE(state.contact);
  EXPECT_TRUE(state.glaze);
  EXPECT_FALSE(listed(state, "puncture"));
  EXPECT_FALSE(listed(state, "fabric_deformation"));
  EXPECT_TRUE(listed(state, "glaze_deposition"));
}

TEST_F(EffectSetTest, EmbroiderySceneHasNoGlazeOrContact) {
  const Model model = build("silk_embroidery.json");
  EXPECT_TRUE(model.has(Effect::puncture));
  EXPECT_TRUE(model.has(Effect::fabric_deformation));
  EXPECT_TRUE(model.has(Effect::shading_kajiya_kay));
  EXPECT_FALSE(model.has(Effect::glaze_deposition));
  EXPECT_FALSE(model.has(Effect::rigid_contact));
  EXPECT_EQ(model.glaze_map(), nullptr);
  EXPECT_EQ(model.vase_surface(), nullptr);
  const State state = make_state(model);
  EXPECT_FALSE(state.glaze);
  EXPECT_FALSE(state.glazing);
  EXPECT_FALSE(state.contact);
  EXPECT_FALSE(listed(state, "glaze_deposition"));
  EXPECT_TRUE(listed(state, "puncture"));
  EXPECT_TRUE(listed(state, "fabric_deformation"));
}

TEST_F(EffectSetTest, FootprintIsTheSumOfThePresentEffects) {
  const State ceramic = make_state(build("ceramic_glazing.json"));
  const State silk = make_state(build("silk_embroidery.json"));
  const State combined = make_state(build("combined_test.json"));
  // An absent effect costs one null pointer inline and nothing else: the
  // difference between scenes is exactly the buffers of the effects they name.
  auto bytes_of = [](const State& s, std::string_view item) -> std::size_t {
    for (const auto& i : memory_breakdown(s))
      if (i.name == item) return i.bytes;
    return 0;
  };
  EXPECT_EQ(bytes_of(ceramic, "core"), bytes_of(silk, "core"));
  EXPECT_EQ(memory_bytes(ceramic), bytes_of(ceramic, "core") + bytes_of(ceramic, "events") +
                                        bytes_of(ceramic, "rigid_contact") + bytes_of(ceramic, "glaze_deposition") +
                                        bytes_of(ceramic, "glazing_task"));
  // The ceramic glaze map (128 x 64 doubles) dominates its State; silk has none of it.
  EXPECT_GE(bytes_of(ceramic, "glaze_deposition"), 128u * 64u * sizeof(double));
  EXPECT_LT(memory_bytes(silk), memory_bytes(ceramic));
  EXPECT_GT(bytes_of(combined, "puncture"), 0u);
  EXPECT_GT(bytes_of(combined, "glaze_deposition"), 0u);
}

TEST_F(EffectSetTest, RemovingAnEffectRemovesItsState) {
  auto scene = load_scene(testing::source_dir() / "protocols/scenes/combined_test.json");
  ASSERT_TRUE(scene.ok());
  Scene no_fabric = *scene;
  no_fabric.effects = no_fabric.effects.without(Effect::fabric_deformation);
  auto a = Model::build(*scene);
  auto b = Model::build(no_fabric);
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  const State sa = make_state(*a), sb = make_state(*b);
  EXPECT_TRUE(sa.fabric);
  EXPECT_FALSE(sb.fabric);
  EXPECT_EQ(b->fabric(), nullptr);
  EXPECT_LT(memory_bytes(sb), memory_bytes(sa));
}

}  // namespace
}  // namespace heritage::engine
