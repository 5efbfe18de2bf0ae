// engine::step as a whole: bit-for-bit determinism, the NaN and bad-dt guards,
// a 50 ms stall, the event buffer's fixed capacity, and the snapshot.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include <glm/geometric.hpp>

#include "engine/snapshot.hpp"
#include "tests/engine/physics/test_scenes.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::engine {
namespace {

using namespace testing_scenes;

class StepTest : public testing::HeritageTest {
 protected:
  static Model combined() {
    auto scene = load_scene(testing::source_dir() / "protocols/scenes/combined_test.json");
    CHECK(scene.ok());
    return build(*scene);
  }
  // A scripted session over both tasks: glaze the vase, then stitch the stencil.
  static glm::dvec3 script(const Model& model, double t) {
    const Scene& s = model.scene();
    if (t < 6.0) {
      const glm::dvec3 b = s.vase->base_center_m;
      return b + glm::dvec3(0.0448 + 0.001 * std::sin(9 * t), 0.03 + 0.01 * std::sin(0.7 * t), 0.0);
    }
    const auto& stencil = *model.stencil();
    const double u = (t - 6.0) / 0.3;
    const std::size_t k = static_cast<std::size_t>(u) % stencil.size();
    const double phase = u - std::floor(u);
    const glm::dvec3 target = stencil[k].position_m + glm::dvec3(0.0002 * std::sin(3.0 * k), 0, 0.0003 * std::cos(5.0 * k));
    return target + glm::dvec3(0.0, 0.002 - 0.009 * std::sin(M_PI * phase), 0.0);
  }
  struct Run {
    std::vector<glm::dvec3> forces;
    std::vector<Event> events;
    tasks::GlazingMetrics glazing;
    tasks::EmbroideryMetrics embroidery;
  };
  static Run run(const Model& model) {
    State state = make_state(model);
    Run r;
    glm::dvec3 previous = script(model, 0);
    for (int i = 0; i < 10000; ++i) {
      const double t = i * 1e-3;
      const glm::dvec3 p = script(model, t);
      r.forces.push_back(step(model, state, sample(p, (p - previous) / 1e-3), 1e-3).force_N);
      r.events.insert(r.events.end(), state.events.begin(), state.events.end());
      state.events.clear();
      previous = p;
    }
    r.glazing = glazing_metrics(model, state);
    r.embroidery = embroidery_metrics(model, state);
    return r;
  }
};

TEST_F(StepTest, SameInputGivesTheSameEventsAndMetricsBitForBit) {
  const Model model = combined();
  const Run a = run(model);
  const Model model2 = combined();  // a separately built model, too
  const Run b = run(model2);
  ASSERT_EQ(a.forces.size(), b.forces.size());
  EXPECT_EQ(std::memcmp(a.forces.data(), b.forces.data(), a.forces.size() * sizeof(glm::dvec3)), 0);
  EXPECT_EQ(a.events, b.events);
  EXPECT_EQ(a.glazing.uneven_percent, b.glazing.uneven_percent);
  EXPECT_EQ(a.glazing.cv, b.glazing.cv);
  EXPECT_EQ(a.glazing.coverage_fraction, b.glazing.coverage_fraction);
  EXPECT_EQ(a.glazing.mean_thickness_m, b.glazing.mean_thickness_m);
  EXPECT_EQ(a.glazing.tct_s, b.glazing.tct_s);
  EXPECT_EQ(a.embroidery.mean_error_mm, b.embroidery.mean_error_mm);
  EXPECT_EQ(a.embroidery.stitched, b.embroidery.stitched);
  EXPECT_EQ(a.embroidery.tct_s, b.embroidery.tct_s);
  // The script really exercised both tasks.
  EXPECT_GT(a.embroidery.stitched, 5);
  EXPECT_GT(a.glazing.mean_thickness_m, 0.0);
  int contacts = 0;
  for (const auto& e : a.events) contacts += e.kind == EventKind::contact_begin;
  EXPECT_GT(contacts, 0);
}

TEST_F(StepTest, NonFiniteInputGivesZeroForceAndACountedWarning) {
  const Model model = combined();
  State state = make_state(model);
  const glm::dvec3 inside = model.scene().vase->base_center_m + glm::dvec3(0.03, 0.03, 0.0);
  for (int i = 0; i < 600; ++i) step(model, state, sample(inside), 1e-3);
  ASSERT_GT(glm::length(state.force.force_N), 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(step(model, state, sample({nan, 0, 0}), 1e-3).force_N, glm::dvec3(0.0));
  EXPECT_EQ(step(model, state, sample(inside, {0, inf, 0}), 1e-3).force_N, glm::dvec3(0.0));
  EXPECT_EQ(state.warnings.nonfinite_input, 2u);
  EXPECT_EQ(step(model, state, sample(inside), nan).force_N, glm::dvec3(0.0));
  EXPECT_EQ(step(model, state, sample(inside), 0.0).force_N, glm::dvec3(0.0));
  EXPECT_EQ(step(model, state, sample(inside), -1e-3).force_N, glm::dvec3(0.0));
  EXPECT_EQ(state.warnings.bad_dt, 3u);
  // The next good sample carries on from a consistent state.
  const ForceCommand f = step(model, state, sample(inside), 1e-3);
  EXPECT_TRUE(std::isfinite(glm::length(f.force_N)));
  EXPECT_GT(glm::length(f.force_N), 1.0);
  EXPECT_EQ(state.warnings.nonfinite_force, 0u);
}

TEST_F(StepTest, FiftyMillisecondStall) {
  const Model model = combined();
  State state = make_state(model);
  const auto& hoop = *model.scene().hoop;
  step(model, state, sample(hoop.center_m + glm::dvec3(0, 0.002, 0)), 1e-3);
  for (int i = 0; i < 3; ++i) step(model, state, sample(hoop.center_m + glm::dvec3(0, -0.0005 * i, 0)), 1e-3);
  // A stall: the next sample comes 50 ms later, 8 mm deeper, then 0.5 s later.
  const ForceCommand a = step(model, state, sample(hoop.center_m + glm::dvec3(0, -0.008, 0)), 0.05);
  const ForceCommand b = step(model, state, sample(hoop.center_m + glm::dvec3(0, -0.009, 0)), 0.5);
  EXPECT_LE(glm::length(a.force_N), hoop.puncture.yield_force_N + 1e-12);
  EXPECT_TRUE(std::isfinite(glm::length(b.force_N)));
  EXPECT_EQ(state.puncture->phase, physics::PuncturePhase::friction);
  EXPECT_EQ(state.warnings.dt_clamped, 1u);  // 0.5 s is integrated as max_step_s
  EXPECT_EQ(state.warnings.total(), 0u);
  for (double w : state.fabric->displacement_m) ASSERT_TRUE(std::isfinite(w));
}

TEST_F(StepTest, EventBufferHasFixedCapacityAndCountsDrops) {
  Scene scene = cylinder_scene();
  scene.event_capacity = 4;
  const Model model = build(scene);
  State state = make_state(model);
  EXPECT_EQ(state.events.capacity(), 4u);
  for (int i = 0; i < 10; ++i) {  // in, out, in, out...: 10 events, never drained
    step(model, state, sample({0.05, 0.05, 0}), 1e-3);
    step(model, state, sample({0.039, 0.05, 0}), 1e-3);
  }
  EXPECT_EQ(state.events.size(), 4u);
  EXPECT_EQ(state.events.dropped(), 15u);
  state.events.clear();
  EXPECT_EQ(state.events.capacity(), 4u);
}

TEST_F(StepTest, SnapshotCopiesTheStateForTheRenderer) {
  const Model model = combined();
  State state = make_state(model);
  Snapshot snap = make_snapshot(model);
  EXPECT_EQ(snap.fabric_nodes_per_side, model.scene().hoop->fabric.grid_nodes);
  EXPECT_EQ(snap.glaze_thickness_m.size(), static_cast<std::size_t>(model.glaze_map()->texel_count()));
  const auto& hoop = *model.scene().hoop;
  step(model, state, sample(hoop.center_m + glm::dvec3(0, 0.001, 0)), 1e-3);
  for (int i = 0; i < 50; ++i) step(model, state, sample(hoop.center_m + glm::dvec3(0, -0.002, 0)), 1e-3);
  write_snapshot(model, state, snap);
  EXPECT_EQ(snap.tick, state.tick);
  EXPECT_EQ(snap.puncture_phase, physics::PuncturePhase::deformation);
  EXPECT_NEAR(snap.needle_depth_m, 0.002, 1e-12);
  double min_w = 0;
  for (float w : snap.fabric_displacement_m) min_w = std::min(min_w, static_cast<double>(w));
  EXPECT_NEAR(min_w, -0.002, 1e-7);

  const Model silk = build(hoop_scene(false));
  const Snapshot s2 = make_snapshot(silk);
  EXPECT_EQ(s2.fabric_nodes_per_side, 0);
  EXPECT_TRUE(s2.glaze_thickness_m.empty());
}

}  // namespace
}  // namespace heritage::engine
