// Building what the renderer draws from the shipped scene files: the lathed
// vase follows the scene's profile, the satin thread map follows the
// stencil's stitch directions, the fabric takes the engine's displacement
// field, only the scene's shading models are used, and the shader cache
// compiles exactly the variants those materials need.
#include <cmath>

#include "engine/physics/vase_surface.hpp"
#include "engine/render/offscreen_render.hpp"
#include "engine/render/renderer.hpp"
#include "engine/scene/scene.hpp"
#include "engine/tasks/stencil.hpp"
#include "tests/engine/render/gl_test.hpp"
#include "tests/engine/render/test_scenes.hpp"

namespace heritage::render {
namespace {

engine::Scene load(const char* name) { return testing::load_test_scene(name); }
RenderSceneOptions small() { return testing::small_render_options(); }

class RenderSceneTest : public heritage::testing::HeritageTest {};

TEST_F(RenderSceneTest, VaseIsTheLathedProfile) {
  const engine::Scene scene = load("ceramic_glazing.json");
  ASSERT_TRUE(scene.vase.has_value());
  const RenderScene rs = build_render_scene(scene, {}, small());
  ASSERT_TRUE(rs.has_vase);
  const RenderObject* vase = nullptr;
  for (const auto& o : rs.objects)
    if (o.role == ObjectRole::vase) vase = &o;
  ASSERT_NE(vase, nullptr);
  // Every outer-side vertex lies on r(h) of the contact model's profile curve.
  double worst = 0.0;
  int checked = 0;
  for (const Vertex& v : vase->mesh.vertices) {
    if (v.uv.y <= 0.0f || v.uv.y >= 1.0f) continue;  // foot and lip/neck
    const double r = std::hypot(v.position_m.x, v.position_m.z);
    worst = std::max(worst, std::abs(r - engine::physics::profile_radius_m(*scene.vase, v.position_m.y)));
    ++checked;
  }
  EXPECT_GT(checked, 1000);
  EXPECT_LT(worst, 1e-6);
  // Only Cook-Torrance, and the body has the blue-and-white albedo map.
  ASSERT_EQ(rs.allowed_models.size(), 1u);
  EXPECT_EQ(rs.allowed_models[0], ShadingModel::cook_torrance);
  for (const auto& m : rs.materials) EXPECT_EQ(model_of(m.shading), ShadingModel::cook_torrance) << m.name;
  EXPECT_TRUE(rs.materials[vase->material].albedo_map.has_value());
}

TEST_F(RenderSceneTest, SatinThreadMapFollowsTheStencilDirections) {
  engine::Scene scene = load("silk_embroidery.json");
  ASSERT_TRUE(scene.hoop && scene.embroidery);
  for (double direction : {0.0, 0.7}) {
    scene.embroidery->direction_rad = direction;
    const auto stencil = engine::tasks::make_stencil(*scene.hoop, *scene.embroidery);
    const ThreadMap map = satin_thread_map(*scene.hoop, stencil, scene.embroidery->spacing_m, 512);
    const float r = static_cast<float>(scene.hoop->radius_m);
    int checked = 0;
    for (std::size_t k = 0; k + 1 < stencil.size(); k += 2) {
      // The middle of stitch k, in the map's uv.
      const glm::vec2 mid = 0.5f * glm::vec2(stencil[k].plane_m + stencil[k + 1].plane_m);
      const int x = static_cast<int>((mid.x + r) / (2.0f * r) * 512.0f);
      const int y = static_cast<int>((r - mid.y) / (2.0f * r) * 512.0f);
      const glm::vec4 t = map.texels[static_cast<std::size_t>(y * 512 + x)];
      EXPECT_EQ(t.w, 1.0f) << "stitch " << k / 2 << " not covered";
      const glm::vec2 dir = glm::normalize(brdf::decode_thread_tangent(glm::vec2(t)));
      const float want = uv_thread_angle(stencil[k].stitch_direction);
      // Threads are lines: compare up to sign.
      EXPECT_NEAR(std::abs(dir.x * std::cos(want) + dir.y * std::sin(want)), 1.0f, 1e-3f);
      ++checked;
    }
    EXPECT_EQ(checked, scene.embroidery->stitch_count);
    // Away from the stencil: the ground, woven along the hoop's thread direction.
    const glm::vec4 ground = map.texels[static_cast<std::size_t>(10 * 512 + 256)];
    EXPECT_EQ(ground.w, 0.0f);
    const glm::vec2 gdir = glm::normalize(brdf::decode_thread_tangent(glm::vec2(ground)));
    const float gwant = uv_thread_angle(glm::dvec3(std::cos(scene.hoop->thread_direction_rad), 0.0,
                                                   std::sin(scene.hoop->thread_direction_rad)));
    EXPECT_NEAR(std::abs(gdir.x * std::cos(gwant) + gdir.y * std::sin(gwant)), 1.0f, 1e-3f);
  }
}

TEST_F(RenderSceneTest, FabricTakesTheEngineDisplacementField) {
  const engine::Scene scene = load("silk_embroidery.json");
  ASSERT_TRUE(scene.hoop.has_value());
  const int n = 21;
  std::vector<float> field(static_cast<std::size_t>(n * n), 0.0f);
  const int ci = 13, cj = 8;  // an off-centre node pressed down 4 mm
  field[static_cast<std::size_t>(cj * n + ci)] = -0.004f;
  const FabricDisplacement disp{n, field};
  const float r = static_cast<float>(scene.hoop->radius_m);
  const float h = 2.0f * r / static_cast<float>(n - 1);
  const glm::vec2 node(-r + ci * h, -r + cj * h);
  EXPECT_NEAR(displacement_at(*scene.hoop, disp, node), -0.004f, 1e-7f);
  EXPECT_NEAR(displacement_at(*scene.hoop, disp, node + glm::vec2(0.5f * h, 0.0f)), -0.002f, 1e-7f);
  const Mesh flat = fabric_mesh(*scene.hoop, 80);
  const Mesh dented = fabric_mesh(*scene.hoop, 80, disp);
  ASSERT_EQ(flat.vertices.size(), dented.vertices.size());
  float lowest = 0.0f;
  glm::vec3 lowest_at(0.0f);
  for (const Vertex& v : dented.vertices)
    if (v.position_m.y < lowest) {
      lowest = v.position_m.y;
      lowest_at = v.position_m;
    }
  EXPECT_NEAR(lowest - static_cast<float>(scene.hoop->center_m.y), -0.004f, 2e-4f);
  EXPECT_NEAR(lowest_at.x - static_cast<float>(scene.hoop->center_m.x), node.x, h);
  EXPECT_NEAR(lowest_at.z - static_cast<float>(scene.hoop->center_m.z), node.y, h);
  // The slope tilts the normals away from +y around the dent; flat stays flat.
  float max_tilt = 0.0f;
  for (std::size_t i = 0; i < dented.vertices.size(); ++i) {
    EXPECT_NEAR(flat.vertices[i].normal.y, 1.0f, 1e-6f);
    max_tilt = std::max(max_tilt, 1.0f - dented.vertices[i].normal.y);
  }
  EXPECT_GT(max_tilt, 0.01f);
}

TEST_F(RenderSceneTest, ShaderOverrideMovesEveryMaterialToOneModel) {
  const engine::Scene scene = load("silk_embroidery.json");
  RenderSceneOptions o = small();
  o.shader_override = ShadingModel::blinn_phong;
  const RenderScene rs = build_render_scene(scene, {}, o);
  for (const auto& m : rs.materials) EXPECT_EQ(model_of(m.shading), ShadingModel::blinn_phong) << m.name;
  // The silk keeps its thread map (its stitch shading), only the highlight model changes.
  bool silk_has_map = false;
  for (const auto& m : rs.materials) silk_has_map |= (m.name == "silk" && m.thread_map.has_value());
  EXPECT_TRUE(silk_has_map);
  const RenderScene plain = build_render_scene(scene, {}, small());
  for (const auto& m : plain.materials)
    if (m.name == "silk") {
      EXPECT_EQ(model_of(m.shading), ShadingModel::kajiya_kay);
    }
}

class RendererVariantTest : public testing::GlTest {};

TEST_F(RendererVariantTest, CompilesOnlyTheVariantsTheSceneUses) {
  struct Case {
    const char* file;
    std::optional<ShadingModel> override_model;
    std::vector<ShaderVariant::Key> expected;
  };
  using V = ShaderVariant;
  const std::vector<Case> cases = {
      {"ceramic_glazing.json", std::nullopt, {V::kCookTorrance, V::kCookTorrance | V::kAlbedoMap | V::kGlazeMap}},
      {"ceramic_glazing.json", ShadingModel::blinn_phong, {V::kBlinnPhong, V::kBlinnPhong | V::kAlbedoMap | V::kGlazeMap}},
      {"silk_embroidery.json", std::nullopt, {V::kCookTorrance, V::kKajiyaKay | V::kTangentMap}},
      {"silk_embroidery.json", ShadingModel::blinn_phong, {V::kBlinnPhong, V::kBlinnPhong | V::kTangentMap}},
  };
  for (const Case& c : cases) {
    RenderSceneOptions o = small();
    o.shader_override = c.override_model;
    const RenderScene rs = build_render_scene(load(c.file), {}, o);
    auto r = Renderer::create(rs);
    ASSERT_TRUE(r.ok()) << r.error().message();
    std::vector<ShaderVariant::Key> got;
    for (ShaderVariant v : (*r)->shaders().compiled()) got.push_back(v.key);
    std::vector<ShaderVariant::Key> want = c.expected;
    std::sort(want.begin(), want.end());
    EXPECT_EQ(got, want) << c.file;
  }
}

}  // namespace
}  // namespace heritage::render
