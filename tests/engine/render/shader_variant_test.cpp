// The variant bitmask and its filters (compile time), and the shader cache
// compiling only what was asked for (run time, needs GL).
#include "engine/render/shader_program.hpp"
#include "engine/render/shader_sources.hpp"
#include "engine/render/shader_variant.hpp"
#include "tests/engine/render/gl_test.hpp"

namespace heritage::render {
namespace {

using V = ShaderVariant;

// The filters are pure constexpr: their behaviour is checked by the compiler.
static_assert(is_valid(make_variant(ShadingModel::kajiya_kay, {.albedo_map = false, .thread_map = true})));
static_assert(make_variant(ShadingModel::kajiya_kay, {.albedo_map = false, .thread_map = true}).key ==
              (V::kKajiyaKay | V::kTangentMap));
static_assert(make_variant(ShadingModel::cook_torrance, {.albedo_map = true, .thread_map = false}).key ==
              (V::kCookTorrance | V::kAlbedoMap));
static_assert(make_variant(ShadingModel::blinn_phong, {}).key == V::kBlinnPhong);
static_assert(!is_valid(V{V::kCookTorrance | V::kKajiyaKay}));
static_assert(!is_valid(V{V::kAlbedoMap}));
static_assert(!is_valid(V{0x100 | V::kBlinnPhong}));
// The glaze bit only where a material has a glaze map, never with Kajiya-Kay;
// the probe keeps it as asked for.
static_assert(make_variant(ShadingModel::cook_torrance, {.albedo_map = true, .glaze_map = true}).key ==
              (V::kCookTorrance | V::kAlbedoMap | V::kGlazeMap));
static_assert(make_variant(ShadingModel::kajiya_kay, {.glaze_map = true}).key == V::kKajiyaKay);
static_assert(make_probe_variant(ShadingModel::blinn_phong, false, true).key == (V::kBlinnPhong | V::kProbe | V::kGlazeMap));
static_assert(make_probe_variant(ShadingModel::kajiya_kay, false, true).key == (V::kKajiyaKay | V::kProbe));
static_assert(filter_variant(make_probe_variant(ShadingModel::cook_torrance, true), {true, true}).key ==
              (V::kCookTorrance | V::kProbe | V::kLinearOutput));

class ShaderVariantTest : public heritage::testing::HeritageTest {};

TEST_F(ShaderVariantTest, DefinesNameTheModelAndFeatures) {
  const V v = make_variant(ShadingModel::kajiya_kay, {.albedo_map = false, .thread_map = true});
  EXPECT_EQ(variant_defines(v), "#define KAJIYA_KAY\n#define TANGENT_MAP\n");
  EXPECT_EQ(variant_name(v), "kajiya_kay+tangent_map");
  ShadingModel m{};
  EXPECT_TRUE(parse_shading_model("blinn_phong", m));
  EXPECT_EQ(m, ShadingModel::blinn_phong);
  EXPECT_FALSE(parse_shading_model("phong", m));
}

TEST_F(ShaderVariantTest, EveryShaderFileIsEmbedded) {
  const auto names = shader_file_names();
  for (const char* f : {"lighting.glsl", "brdf_cook_torrance.glsl", "brdf_kajiya_kay.glsl", "brdf_blinn_phong.glsl",
                        "surface.vert.glsl", "surface.frag.glsl", "probe.vert.glsl", "probe.frag.glsl"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), f), names.end()) << f;
    EXPECT_FALSE(shader_source(f).empty()) << f;
  }
  // Only the selected model's BRDF file goes into a program.
  const auto p = assemble_program(make_variant(ShadingModel::blinn_phong, {}));
  EXPECT_NE(p.fragment.find("uniform float u_bp_shininess"), std::string::npos);
  EXPECT_EQ(p.fragment.find("uniform float u_kk_half_p"), std::string::npos);
  EXPECT_EQ(p.fragment.find("float ggx_distribution"), std::string::npos);
}

class ShaderCacheTest : public testing::GlTest {};

TEST_F(ShaderCacheTest, EveryVariantCompilesAndOnlyRequestedOnesAreBuilt) {
  ShaderCache cache;
  int built = 0;
  for (unsigned key = 0; key <= V::kAllBits; ++key) {
    const V v{static_cast<V::Key>(key)};
    if (!is_valid(v)) continue;
    if (v.has(V::kProbe) && (v.key & (V::kAlbedoMap | V::kTangentMap))) continue;  // filtered away, never built
    if (v.has(V::kKajiyaKay | V::kGlazeMap)) continue;                             // filtered away, never built
    auto p = cache.get(v);
    ASSERT_TRUE(p.ok()) << variant_name(v) << ": " << p.error().message();
    ++built;
    EXPECT_EQ(cache.compiled().size(), static_cast<std::size_t>(built));
  }
  // A second request is served from the cache.
  auto again = cache.get(V{V::kCookTorrance});
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(cache.compiled().size(), static_cast<std::size_t>(built));

  ShaderCache lazy;
  ASSERT_TRUE(lazy.get(make_variant(ShadingModel::cook_torrance, {.albedo_map = true})).ok());
  ASSERT_EQ(lazy.compiled().size(), 1u);
  EXPECT_EQ(lazy.compiled()[0].key, V::kCookTorrance | V::kAlbedoMap);
}

}  // namespace
}  // namespace heritage::render
