// Renderer::update(snapshot), the per-frame live update: a glaze stroke laid
// down by the engine's own deposition shows on the vase where the brush was
// (and turns away with the turntable), a dent in the fabric's displacement
// field changes the pixels around the dent and nowhere far from it, and the
// tool follows snapshot.tool_m.
#include <cmath>

#include "engine/model.hpp"
#include "engine/render/offscreen_render.hpp"
#include "engine/render/offscreen_target.hpp"
#include "engine/render/renderer.hpp"
#include "engine/scene/scene.hpp"
#include "engine/snapshot.hpp"
#include "tests/engine/render/gl_test.hpp"
#include "tests/engine/render/test_scenes.hpp"

namespace heritage::render {
namespace {

constexpr int kWidth = 200, kHeight = 150;

engine::Scene load(const char* name) { return testing::load_test_scene(name); }

RenderSceneOptions small() {
  RenderSceneOptions o = testing::small_render_options();
  o.fabric_resolution = 64;  // the dent spans a few fabric quads
  o.albedo_width = 256;      // the pattern resolves at this picture size
  o.albedo_height = 128;
  return o;
}

struct Frame {
  std::vector<std::uint8_t> rgba;  // top row first
  int at(glm::ivec2 px, int c) const { return rgba[(static_cast<std::size_t>(px.y) * kWidth + px.x) * 4 + c]; }
};

class Viewer {
 public:
  Viewer(const engine::Scene& scene, const std::optional<ShadingModel>& shader = std::nullopt) {
    RenderSceneOptions opts = small();
    opts.shader_override = shader;
    const RenderScene rs = build_render_scene(scene, {}, opts);
    auto r = Renderer::create(rs);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message());
    if (r.ok()) renderer = std::move(r).value();
    RenderRequest req;
    req.width_px = kWidth;
    req.height_px = kHeight;
    const OrbitCameraAndLight view = resolve_view(rs, req);
    camera = {view.camera.view(), view.camera.projection(static_cast<float>(kWidth) / kHeight),
              view.camera.eye_position_m()};
    light = view.light;
  }
  Frame draw() {
    target.bind();
    EXPECT_TRUE(renderer->draw(camera, light).ok());
    Frame f{target.read_rgba8()};
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return f;
  }
  // Scene point to pixel (x right, y down from the top row).
  glm::ivec2 pixel(const glm::dvec3& p) const {
    const glm::vec4 clip = camera.projection * camera.view * glm::vec4(glm::vec3(p), 1.0f);
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    return {static_cast<int>((ndc.x * 0.5f + 0.5f) * kWidth), static_cast<int>((0.5f - ndc.y * 0.5f) * kHeight)};
  }

  std::unique_ptr<Renderer> renderer;
  CameraView camera;
  LightSetup light;
  OffscreenTarget target{kWidth, kHeight, ColorFormat::rgba8};
};

// Largest channel difference in a (2r+1)^2 window around px.
int window_diff(const Frame& a, const Frame& b, glm::ivec2 px, int r) {
  int worst = 0;
  for (int y = std::max(0, px.y - r); y <= std::min(kHeight - 1, px.y + r); ++y)
    for (int x = std::max(0, px.x - r); x <= std::min(kWidth - 1, px.x + r); ++x)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(a.at({x, y}, c) - b.at({x, y}, c)));
  return worst;
}

// Blue minus red, in sRGB codes.
int blueness(const Frame& f, glm::ivec2 px) { return f.at(px, 2) - f.at(px, 0); }

class LiveUpdateTest : public testing::GlTest {};

// The vase's side point at a height, on the side facing the camera [scene frame].
glm::dvec3 facing_side_point(const engine::Scene& scene, const Viewer& v, double height_m, double out_m = 0.0) {
  const glm::dvec3 base = scene.vase->base_center_m;
  glm::dvec3 to_eye = glm::dvec3(v.camera.eye_position_m) - base;
  to_eye.y = 0.0;
  to_eye = glm::normalize(to_eye);
  const double r = engine::physics::profile_radius_m(*scene.vase, height_m);
  return base + glm::dvec3(0.0, height_m, 0.0) + (r + out_m) * to_eye;
}

TEST_F(LiveUpdateTest, GlazeFromTheEnginesDepositionShowsWhereTheBrushWasAndTurnsWithTheVase) {
  const engine::Scene scene = load("ceramic_glazing.json");
  ASSERT_TRUE(scene.vase && scene.glazing);
  auto model = engine::Model::build(scene);
  ASSERT_TRUE(model.ok()) << model.error().message();
  const engine::physics::VaseSurface& surface = *model->vase_surface();
  const engine::physics::GlazeMap& map = *model->glaze_map();
  for (ShadingModel shader : {ShadingModel::cook_torrance, ShadingModel::blinn_phong}) {
    SCOPED_TRACE(to_string(shader));
    Viewer viewer(scene, shader);
    ASSERT_TRUE(viewer.renderer);
    engine::Snapshot snap = engine::make_snapshot(*model);
    ASSERT_EQ(snap.glaze_width, map.width());
    snap.tool_m = scene.vase->base_center_m + glm::dvec3(0.3, 0.0, 0.0);  // the brush out of the picture
    const double angle = 0.4;
    snap.vase_angle_rad = angle;
    viewer.renderer->update(snap);
    const Frame bare = viewer.draw();

    // A short stroke by the engine at the belly, on the camera's side, at the
    // turntable angle the frame is drawn at; a full layer and more.
    const glm::dvec3 brush = facing_side_point(scene, viewer, 0.045);
    engine::physics::GlazeState glaze = engine::physics::make_glaze_state(map);
    for (int i = 0; i < 400; ++i) engine::physics::glaze_deposit(surface, map, glaze, brush, angle, 1e-3);
    double peak = 0.0;
    for (std::size_t i = 0; i < glaze.thickness_m.size(); ++i) {
      snap.glaze_thickness_m[i] = static_cast<float>(glaze.thickness_m[i]);
      peak = std::max(peak, glaze.thickness_m[i]);
    }
    ASSERT_GT(peak, scene.glazing->target_thickness_m);
    viewer.renderer->update(snap);
    const Frame glazed = viewer.draw();

    // Where the brush was: bluer (the cobalt glaze covers the body).
    const glm::ivec2 at = viewer.pixel(brush);
    ASSERT_TRUE(at.x > 2 && at.x < kWidth - 3 && at.y > 2 && at.y < kHeight - 3);
    EXPECT_GE(window_diff(bare, glazed, at, 1), 20);
    EXPECT_GT(blueness(glazed, at), blueness(bare, at) + 10);
    // Far from the stroke (below the foot band, and well above the stroke)
    // nothing changed: the footprint is a few millimetres.
    for (double h : {0.008, 0.090}) {
      const glm::ivec2 far = viewer.pixel(facing_side_point(scene, viewer, h));
      EXPECT_LE(window_diff(bare, glazed, far, 1), 1) << "h = " << h;
    }

    // Half a turn later the stroke faces away: the front is bare again.
    snap.vase_angle_rad = angle + 3.14159265358979;
    viewer.renderer->update(snap);
    const Frame turned = viewer.draw();
    engine::Snapshot clean = snap;
    std::fill(clean.glaze_thickness_m.begin(), clean.glaze_thickness_m.end(), 0.0f);
    viewer.renderer->update(clean);
    const Frame turned_bare = viewer.draw();
    EXPECT_LE(window_diff(turned, turned_bare, at, 1), 1);
    // and the pattern itself moved with the turn.
    EXPECT_GT(window_diff(bare, turned_bare, at, 6), 10);
  }
}

TEST_F(LiveUpdateTest, ThinGlazeChangesTheLookLessThanAFullLayer) {
  const engine::Scene scene = load("ceramic_glazing.json");
  auto model = engine::Model::build(scene);
  ASSERT_TRUE(model.ok());
  Viewer viewer(scene);
  engine::Snapshot snap = engine::make_snapshot(*model);
  snap.tool_m = scene.vase->base_center_m + glm::dvec3(0.3, 0.0, 0.0);
  const glm::ivec2 at = viewer.pixel(facing_side_point(scene, viewer, 0.045));
  int previous = -256;
  for (double fraction : {0.0, 0.25, 0.5, 1.0, 2.0}) {
    std::fill(snap.glaze_thickness_m.begin(), snap.glaze_thickness_m.end(),
              static_cast<float>(fraction * scene.glazing->target_thickness_m));
    viewer.renderer->update(snap);
    const Frame f = viewer.draw();
    // Bluer with thickness up to a full layer; beyond it, the same.
    if (fraction <= 1.0) EXPECT_GT(blueness(f, at), previous + 3) << "fraction " << fraction;
    else EXPECT_EQ(blueness(f, at), previous) << "fraction " << fraction;
    previous = blueness(f, at);
  }
}

TEST_F(LiveUpdateTest, FabricDentChangesPixelsAroundTheDentOnly) {
  const engine::Scene scene = load("silk_embroidery.json");
  ASSERT_TRUE(scene.hoop);
  auto model = engine::Model::build(scene);
  ASSERT_TRUE(model.ok()) << model.error().message();
  const engine::physics::FabricGrid& grid = *model->fabric();
  Viewer viewer(scene);
  ASSERT_TRUE(viewer.renderer);
  engine::Snapshot snap = engine::make_snapshot(*model);
  ASSERT_GT(snap.fabric_nodes_per_side, 2);
  snap.tool_m = scene.hoop->center_m + glm::dvec3(0.0, 0.3, 0.0);  // the needle out of the picture
  viewer.renderer->update(snap);
  const Frame flat = viewer.draw();

  // A 4 mm dent, a Gaussian of 6 mm around a point off the centre.
  const int n = snap.fabric_nodes_per_side;
  const glm::dvec2 dent_plane(0.012, -0.008);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int k = grid.index(i, j);
      if (!grid.is_free(k)) continue;
      const glm::dvec3 p = grid.rest_position_m(i, j) - scene.hoop->center_m;
      const double d2 = (p.x - dent_plane.x) * (p.x - dent_plane.x) + (p.z - dent_plane.y) * (p.z - dent_plane.y);
      snap.fabric_displacement_m[static_cast<std::size_t>(k)] = static_cast<float>(-0.004 * std::exp(-d2 / (2 * 0.006 * 0.006)));
    }
  viewer.renderer->update(snap);
  const Frame dented = viewer.draw();
  const glm::dvec3 centre = scene.hoop->center_m + glm::dvec3(dent_plane.x, 0.0, dent_plane.y);
  EXPECT_GE(window_diff(flat, dented, viewer.pixel(centre), 3), 12);
  // On the far side of the patch the fabric did not move.
  const glm::dvec3 far = scene.hoop->center_m + glm::dvec3(-0.7 * scene.hoop->radius_m, 0.0, 0.0);
  EXPECT_LE(window_diff(flat, dented, viewer.pixel(far), 2), 1);

  // The same field again uploads nothing new and draws the same picture;
  // flat again restores the first frame.
  viewer.renderer->update(snap);
  const Frame again = viewer.draw();
  EXPECT_EQ(window_diff(dented, again, {kWidth / 2, kHeight / 2}, kWidth), 0);
  std::fill(snap.fabric_displacement_m.begin(), snap.fabric_displacement_m.end(), 0.0f);
  viewer.renderer->update(snap);
  const Frame restored = viewer.draw();
  EXPECT_EQ(window_diff(flat, restored, {kWidth / 2, kHeight / 2}, kWidth), 0);
}

TEST_F(LiveUpdateTest, ToolFollowsTheSnapshot) {
  const engine::Scene scene = load("silk_embroidery.json");
  auto model = engine::Model::build(scene);
  ASSERT_TRUE(model.ok());
  Viewer viewer(scene);
  engine::Snapshot snap = engine::make_snapshot(*model);
  snap.tool_m = scene.hoop->center_m + glm::dvec3(0.0, 0.3, 0.0);
  viewer.renderer->update(snap);
  const Frame away = viewer.draw();
  const glm::dvec3 tip = scene.hoop->center_m + glm::dvec3(-0.01, 0.004, 0.01);
  snap.tool_m = tip;
  viewer.renderer->update(snap);
  const Frame here = viewer.draw();
  EXPECT_GE(window_diff(away, here, viewer.pixel(tip + glm::dvec3(0.0, 0.002, 0.0)), 2), 20);
  const glm::dvec3 far = scene.hoop->center_m + glm::dvec3(0.6 * scene.hoop->radius_m, 0.0, -0.5 * scene.hoop->radius_m);
  EXPECT_LE(window_diff(away, here, viewer.pixel(far), 2), 1);
}

}  // namespace
}  // namespace heritage::render
