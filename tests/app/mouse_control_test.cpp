// The live mouse mapping: the tool lands on the working plane under the
// cursor (projection round trip), the wheel and the drag move it by the
// documented steps, and orbiting the camera keeps the glazing plane facing it.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "engine/render/offscreen_render.hpp"
#include "study/app/mouse_control.hpp"
#include "engine/haptics/mouse_mapping.hpp"
#include "study/protocol/loader.hpp"
#include "study/protocol/scene_overrides.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::testing {
namespace {

using study::app::MouseControl;

class MouseControlTest : public HeritageTest {
 protected:
  engine::Scene scene(const std::string& task_id) {
    auto protocol = study::load_protocol(source_dir() / "protocols/session-test.json");
    EXPECT_TRUE(protocol.ok());
    auto s = study::scene_for_task(*protocol, *protocol->find_task(task_id), std::nullopt);
    EXPECT_TRUE(s.ok());
    return *s;
  }
  render::OrbitCamera camera(const engine::Scene& s) {
    render::RenderSceneOptions ro;
    ro.thread_map_resolution = 32;
    ro.albedo_width = 64;
    ro.albedo_height = 32;
    ro.fabric_resolution = 8;
    render::RenderRequest r;
    r.width_px = 640;
    r.height_px = 400;
    return render::resolve_view(render::build_render_scene(s, {}, ro), r).camera;
  }
};

TEST_F(MouseControlTest, EmbroideryNeedleFollowsTheCursorOnTheFabricPlane) {
  const engine::Scene s = scene("embroidery");
  MouseControl c(s, camera(s), 640, 400);
  const glm::dvec3 target = s.hoop->center_m + glm::dvec3(0.004, 0.0, -0.003);
  const glm::dvec2 px = c.viewport_px_of(target);
  c.cursor(px.x, px.y);
  const glm::dvec3 hand = c.hand_m();
  // Float matrices: a pixel position round trip is good to well under the 0.1 mm mouse resolution.
  EXPECT_NEAR(hand.x, target.x, 2e-5);
  EXPECT_NEAR(hand.z, target.z, 2e-5);
  EXPECT_NEAR(hand.y, s.hoop->center_m.y + MouseControl::kHoverHeight_m, 1e-12);
  c.wheel(-4);
  EXPECT_NEAR(c.hand_m().y - hand.y, -4 * engine::haptics::MouseMapping::kWheelStep_m, 1e-12);
  c.left_drag(20);  // down the screen pushes in
  EXPECT_NEAR(c.hand_m().y - hand.y, -4 * 0.25e-3 - 20 * MouseControl::kDragStep_m, 1e-12);
  c.set_offset_m(1.0);
  EXPECT_DOUBLE_EQ(c.offset_m(), MouseControl::kMaxOffset_m);
}

TEST_F(MouseControlTest, GlazingPlaneFacesTheCameraAndTheOutlineIsTheSurface) {
  const engine::Scene s = scene("glazing");
  MouseControl c(s, camera(s), 640, 400);
  for (int turn = 0; turn < 3; ++turn) {
    const glm::dvec3 n = c.plane_normal();
    glm::dvec3 to_eye = glm::dvec3(c.camera().eye_position_m()) - s.vase->base_center_m;
    to_eye.y = 0;
    EXPECT_GT(glm::dot(n, glm::normalize(to_eye)), 1.0 - 1e-9);
    EXPECT_NEAR(glm::dot(c.plane_right(), n), 0.0, 1e-9);
    // A point of the plane at radius r round-trips through the viewport.
    const glm::dvec3 p = s.vase->base_center_m + c.plane_right() * 0.04 + glm::dvec3(0.0, 0.05, 0.0);
    const glm::dvec2 px = c.viewport_px_of(p);
    c.cursor(px.x, px.y);
    EXPECT_LT(glm::length(c.hand_m() - p), 3e-5);
    c.wheel(2);
    EXPECT_NEAR(glm::dot(c.hand_m() - p, n), 2 * 0.25e-3, 1e-9) << "the wheel moves the brush towards the viewer";
    c.set_offset_m(0);
    c.right_drag(60, -10);
  }
}

}  // namespace
}  // namespace heritage::testing
