// The embroidery task: the stencil's geometry, the mm error of a known
// offset, the error rate against the tolerance, completion and time limit.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "engine/tasks/embroidery_task.hpp"
#include "engine/tasks/stencil.hpp"
#include "tests/engine/physics/test_scenes.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::engine {
namespace {

using namespace testing_scenes;

class EmbroideryTaskTest : public testing::HeritageTest {
 protected:
  static Scene scene() {
    Scene s = hoop_scene();
    EmbroideryTaskSpec e;
    e.stitch_count = 4;
    e.spacing_m = 0.003;
    e.line_separation_m = 0.008;
    e.tolerance_m = 0.001;
    e.time_limit_s = 30;
    s.embroidery = e;
    return s;
  }
  // One vertical stroke through the fabric at plane point (x, z).
  static void stitch_at(const Model& model, State& state, glm::dvec2 at, std::vector<Event>& events) {
    for (int i = 0; i <= 300; ++i) {
      const double y = 0.002 - 0.009 * std::sin(M_PI * i / 300.0);
      step(model, state, sample({at.x, y, at.y}), 1e-3);
      events.insert(events.end(), state.events.begin(), state.events.end());
      state.events.clear();
    }
  }
};

TEST_F(EmbroideryTaskTest, StencilHasTwoParallelLines) {
  const Scene s = scene();
  const auto stencil = tasks::make_stencil(*s.hoop, *s.embroidery);
  ASSERT_EQ(stencil.size(), 8u);
  for (int k = 0; k < 4; ++k) {
    const auto& a = stencil[static_cast<std::size_t>(2 * k)];
    const auto& b = stencil[static_cast<std::size_t>(2 * k + 1)];
    EXPECT_EQ(a.line, 0);
    EXPECT_EQ(b.line, 1);
    EXPECT_NEAR(glm::distance(a.plane_m, b.plane_m), 0.008, 1e-15);
    EXPECT_NEAR(a.plane_m.x, (k - 1.5) * 0.003, 1e-15);
    if (k > 0) { EXPECT_NEAR(glm::distance(a.plane_m, stencil[static_cast<std::size_t>(2 * k - 2)].plane_m), 0.003, 1e-15); }
  }
  Scene rotated = s;
  rotated.embroidery->direction_rad = M_PI / 2;  // lines along +z
  const auto r = tasks::make_stencil(*rotated.hoop, *rotated.embroidery);
  EXPECT_NEAR(r[2].plane_m.y - r[0].plane_m.y, 0.003, 1e-15);
  EXPECT_NEAR(std::fabs(r[1].plane_m.x - r[0].plane_m.x), 0.008, 1e-15);
}

TEST_F(EmbroideryTaskTest, KnownOffsetGivesKnownError) {
  const Model model = build(scene());
  State state = make_state(model);
  std::vector<Event> events;
  const glm::dvec2 offset{0.0003, 0.0004};  // 0.5 mm
  for (const auto& t : *model.stencil()) stitch_at(model, state, t.plane_m + offset, events);
  int stitched = 0, done = 0;
  for (const auto& e : events) {
    if (e.kind == EventKind::stitch_completed) {
      EXPECT_NEAR(e.value, 0.0005, 1e-12);
      EXPECT_EQ(e.index, stitched);
      ++stitched;
    }
    if (e.kind == EventKind::task_done) {
      ++done;
      EXPECT_EQ(e.index, embroidery_task_index);
      EXPECT_TRUE(e.flag);
    }
  }
  EXPECT_EQ(stitched, 8);
  EXPECT_EQ(done, 1);
  const auto m = embroidery_metrics(model, state);
  EXPECT_EQ(m.stitched, 8);
  EXPECT_NEAR(m.mean_error_mm, 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(m.error_rate_percent, 0.0);
  EXPECT_TRUE(m.completed);
  EXPECT_GT(m.tct_s, 0.0);
  EXPECT_LT(m.tct_s, state.time_s);
}

TEST_F(EmbroideryTaskTest, ErrorRateCountsPuncturesBeyondTolerance) {
  const Model model = build(scene());
  State state = make_state(model);
  std::vector<Event> events;
  const auto& stencil = *model.stencil();
  for (std::size_t i = 0; i < stencil.size(); ++i) {
    // Every fourth stitch 1.5 mm off (beyond the 1 mm tolerance), the others 0.2 mm.
    const glm::dvec2 off = i % 4 == 0 ? glm::dvec2(0.0, 0.0015) : glm::dvec2(0.0002, 0.0);
    stitch_at(model, state, stencil[i].plane_m + off, events);
  }
  const auto m = embroidery_metrics(model, state);
  EXPECT_DOUBLE_EQ(m.error_rate_percent, 25.0);
  EXPECT_NEAR(m.mean_error_mm, (2 * 1.5 + 6 * 0.2) / 8, 1e-9);
  EXPECT_NEAR(m.max_error_mm, 1.5, 1e-9);
}

TEST_F(EmbroideryTaskTest, TimeLimitEndsTheTask) {
  const Model model = build(scene());
  State state = make_state(model);
  std::vector<Event> events;
  stitch_at(model, state, (*model.stencil())[0].plane_m, events);
  for (int i = 0; i < 30000; ++i) {
    step(model, state, sample({0.0, 0.01, 0.0}), 1e-3);
    events.insert(events.end(), state.events.begin(), state.events.end());
    state.events.clear();
  }
  const auto m = embroidery_metrics(model, state);
  EXPECT_TRUE(m.done);
  EXPECT_FALSE(m.completed);
  EXPECT_DOUBLE_EQ(m.tct_s, 30.0);
  EXPECT_EQ(m.stitched, 1);
  int done = 0;
  for (const auto& e : events) done += e.kind == EventKind::task_done && !e.flag;
  EXPECT_EQ(done, 1);
}

}  // namespace
}  // namespace heritage::engine
