// Eqs. (4)-(6): the three phases in order with the pop of the right size,
// F exactly at F_yield and hovering around it, a needle crossing in one tick,
// re-entry through a hole without yield, and bounded forces for any numbers.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "engine/physics/puncture.hpp"
#include "tests/engine/physics/test_scenes.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::engine {
namespace {

using namespace testing_scenes;
using physics::PuncturePhase;

class PunctureTest : public testing::HeritageTest {};

int count(const std::vector<Event>& events, EventKind kind) {
  int n = 0;
  for (const auto& e : events) n += e.kind == kind;
  return n;
}

TEST_F(PunctureTest, ThreePhasesInOrderWithThePop) {
  const Scene scene = hoop_scene();
  const PunctureParams& p = scene.hoop->puncture;
  const Model model = build(scene);
  State state = make_state(model);
  // Press down at 20 mm/s from 2 mm above, for 0.6 s (to 10 mm deep).
  const double speed = 0.02;
  std::vector<PuncturePhase> phases;
  std::vector<double> axial;
  std::vector<double> depth;
  std::vector<Event> events;
  for (int i = 0; i <= 600; ++i) {
    const glm::dvec3 tip{0.01, 0.002 - speed * i * 1e-3, 0.0};
    const ForceCommand f = step(model, state, sample(tip, {0, -speed, 0}), 1e-3);
    events.insert(events.end(), state.events.begin(), state.events.end());
    state.events.clear();
    if (phases.empty() || phases.back() != state.puncture->phase) phases.push_back(state.puncture->phase);
    axial.push_back(f.force_N.y);
    depth.push_back(state.puncture->depth_m);
  }
  const std::vector<PuncturePhase> expected{PuncturePhase::approach, PuncturePhase::deformation, PuncturePhase::yield,
                                            PuncturePhase::friction};
  EXPECT_EQ(phases, expected);
  ASSERT_EQ(count(events, EventKind::puncture), 1);
  // Phase 1 follows Eq. (4) exactly while it lasts.
  const double x_yield = physics::yield_depth_m(p);
  double peak = 0;
  for (std::size_t i = 0; i < axial.size(); ++i) {
    peak = std::max(peak, axial[i]);
    if (depth[i] > 0 && depth[i] < x_yield - 1e-6) { EXPECT_NEAR(axial[i], p.alpha_N_per_m_pow_beta * std::pow(depth[i], 1.5), 1e-12); }
  }
  // The peak is F_yield (1.2 N: within Gurarda & Meric's 1.0-1.4 N) ...
  EXPECT_NEAR(peak, p.yield_force_N, 1e-9);
  EXPECT_GE(peak, 1.0);
  EXPECT_LE(peak, 1.4);
  // ... and after the shaped drop the force is F_yield - dF (Eq. 5), which is mu F_normal (Eq. 6) here.
  const double after = axial.back();
  EXPECT_NEAR(after, p.yield_force_N - p.drop_force_N, 1e-9);
  EXPECT_NEAR(after, p.friction_coefficient * p.grip_normal_force_N, 1e-9);
  EXPECT_NEAR(peak - after, p.drop_force_N, 1e-9);
  // The drop is shaped: no single tick falls by more than half of dF (5 ms at 1 kHz).
  double max_fall = 0;
  for (std::size_t i = 1; i < axial.size(); ++i) max_fall = std::max(max_fall, axial[i - 1] - axial[i]);
  EXPECT_LT(max_fall, 0.5 * p.drop_force_N);
}

TEST_F(PunctureTest, ExactlyAtYieldAndHoveringAroundIt) {
  const Scene scene = hoop_scene(false);
  const PunctureParams& p = scene.hoop->puncture;
  const Model model = build(scene);
  const double x_yield = physics::yield_depth_m(p);
  {  // Just below F_yield: no puncture, however long it is held.
    State state = make_state(model);
    step(model, state, sample({0, 0.001, 0}), 1e-3);
    for (int i = 0; i < 200; ++i) step(model, state, sample({0, -x_yield * (1 - 1e-9), 0}), 1e-3);
    EXPECT_EQ(state.puncture->phase, PuncturePhase::deformation);
    EXPECT_LT(state.force.force_N.y, p.yield_force_N);
    EXPECT_GT(state.force.force_N.y, p.yield_force_N * (1 - 1e-8));
  }
  {  // Exactly at x_yield: it yields.
    State state = make_state(model);
    step(model, state, sample({0, 0.001, 0}), 1e-3);
    step(model, state, sample({0, -x_yield, 0}), 1e-3);
    EXPECT_EQ(state.puncture->phase, PuncturePhase::yield);
    EXPECT_NEAR(state.force.force_N.y, p.yield_force_N, 1e-12);
  }
  {  // Hovering +-1 um around x_yield for 1 s: one puncture, no chattering back to phase 1.
    State state = make_state(model);
    std::vector<Event> events;
    step(model, state, sample({0, 0.001, 0}), 1e-3);
    std::vector<PuncturePhase> phases;
    for (int i = 0; i < 1000; ++i) {
      const double x = x_yield + 1e-6 * std::sin(0.37 * i);
      step(model, state, sample({0, -x, 0}), 1e-3);
      events.insert(events.end(), state.events.begin(), state.events.end());
      state.events.clear();
      if (phases.empty() || phases.back() != state.puncture->phase) phases.push_back(state.puncture->phase);
      ASSERT_LE(std::fabs(state.force.force_N.y), p.yield_force_N + 1e-12);
    }
    EXPECT_EQ(count(events, EventKind::puncture), 1);
    EXPECT_LE(phases.size(), 3u);  // deformation, yield, friction
    EXPECT_EQ(phases.back(), PuncturePhase::friction);
  }
}

TEST_F(PunctureTest, NeedleCrossingTheFabricInOneTickStillPunctures) {
  const Scene scene = hoop_scene();
  const Model model = build(scene);
  State state = make_state(model);
  step(model, state, sample({0.01, 0.005, 0.002}), 1e-3);
  // 5 mm above to 15 mm below in one tick, drifting 1 mm sideways.
  step(model, state, sample({0.011, -0.015, 0.002}, {1, -20, 0}), 1e-3);
  EXPECT_EQ(state.puncture->phase, PuncturePhase::yield);
  ASSERT_EQ(state.events.size(), 1u);
  const Event& e = state.events[0];
  EXPECT_EQ(e.kind, EventKind::puncture);
  EXPECT_FALSE(e.flag);
  EXPECT_DOUBLE_EQ(e.position_m.y, 0.0);  // on the fabric plane
  // Where the depth reached x_yield on the segment: 5 mm + x_yield of the 20 mm.
  const double x_yield = physics::yield_depth_m(scene.hoop->puncture);
  EXPECT_NEAR(e.position_m.x, 0.01 + 0.001 * (0.005 + x_yield) / 0.02, 1e-12);
  EXPECT_LE(std::fabs(state.force.force_N.y), scene.hoop->puncture.yield_force_N + 1e-12);
  EXPECT_LE(glm::length(state.force.force_N),
            scene.hoop->puncture.yield_force_N + scene.hoop->puncture.lateral_max_force_N);
}

TEST_F(PunctureTest, ExitRecordsAHoleAndReentryNeedsNoYield) {
  const Scene scene = hoop_scene();
  const PunctureParams& p = scene.hoop->puncture;
  const Model model = build(scene);
  State state = make_state(model);
  std::vector<Event> events;
  auto stroke = [&](double x) {
    double peak = 0;
    for (int i = 0; i <= 400; ++i) {  // down 8 mm and back up over 0.4 s
      const double y = 0.002 - 0.01 * std::sin(M_PI * i / 400.0);
      step(model, state, sample({x, y, 0.0}), 1e-3);
      peak = std::max(peak, state.force.force_N.y);
      events.insert(events.end(), state.events.begin(), state.events.end());
      state.events.clear();
    }
    return peak;
  };
  const double first = stroke(0.01);
  EXPECT_NEAR(first, p.yield_force_N, 1e-9);
  EXPECT_EQ(state.puncture->holes.size(), 1u);
  EXPECT_EQ(count(events, EventKind::hole_exit), 1);
  EXPECT_EQ(state.puncture->phase, PuncturePhase::approach);
  events.clear();
  const double again = stroke(0.01 + 0.0002);  // within hole_radius (0.5 mm)
  ASSERT_EQ(count(events, EventKind::puncture), 1);
  EXPECT_TRUE(events[0].flag);  // re-entry
  EXPECT_DOUBLE_EQ(events[0].value, 0.0);
  EXPECT_LE(again, p.friction_coefficient * p.grip_normal_force_N + 1e-9);  // only friction, no pop
  EXPECT_EQ(state.puncture->holes.size(), 1u);
  events.clear();
  stroke(0.02);  // elsewhere: a new hole, with the pop
  EXPECT_EQ(state.puncture->holes.size(), 2u);
  ASSERT_GE(events.size(), 1u);
  EXPECT_FALSE(events[0].flag);
}

TEST_F(PunctureTest, TheHoleHoldsTheShaftLaterally) {
  const Scene scene = hoop_scene(false);
  const PunctureParams& p = scene.hoop->puncture;
  const Model model = build(scene);
  State state = make_state(model);
  step(model, state, sample({0.0, 0.001, 0}), 1e-3);
  for (int i = 0; i < 50; ++i) step(model, state, sample({0.0, -0.006, 0}), 1e-3);
  ASSERT_EQ(state.puncture->phase, PuncturePhase::friction);
  step(model, state, sample({0.002, -0.006, 0}), 1e-3);  // 2 mm sideways, at rest
  EXPECT_NEAR(state.force.force_N.x, -std::min(p.lateral_stiffness_N_per_m * 0.002, p.lateral_max_force_N), 1e-9);
  step(model, state, sample({0.02, -0.006, 0}), 1e-3);  // far: the weave gives way, the force stays bounded
  EXPECT_NEAR(std::fabs(state.force.force_N.x), p.lateral_max_force_N, 1e-9);
}

TEST_F(PunctureTest, BesideTheHoopNothingIsPierced) {
  const Model model = build(hoop_scene());
  State state = make_state(model);
  std::vector<Event> events;
  // Down beside the hoop, across under the fabric and back up: no force, no puncture.
  auto path = [](double t) {
    if (t < 1) return glm::dvec3(0.06, 0.01 - 0.02 * t, 0);
    if (t < 2) return glm::dvec3(0.06 - 0.05 * (t - 1), -0.01, 0);
    return glm::dvec3(0.01, -0.01 + 0.02 * (t - 2), 0);
  };
  const auto ticks = drive(model, state, path, 3.0, 1e-3, &events);
  for (const auto& t : ticks) EXPECT_EQ(t.force_N, glm::dvec3(0.0));
  EXPECT_EQ(count(events, EventKind::puncture), 0);
  EXPECT_EQ(state.puncture->phase, PuncturePhase::approach);
}

TEST_F(PunctureTest, ExtremeParametersZeroVelocityAndLongTicksStayBounded) {
  struct Params {
    double alpha, beta, yield, drop, drop_time, mu, grip;
  };
  for (const Params& q : {Params{1e-3, 0.5, 1e-6, 0.0, 0.0, 0.0, 0.0}, Params{7303, 1.5, 1.2, 0.9, 0.005, 0.3, 1.0},
                          Params{1e12, 5.0, 100.0, 100.0, 10.0, 10.0, 1e3}}) {
    for (double dt : {1e-4, 1e-3, 0.05}) {
      Scene scene = hoop_scene();
      PunctureParams& p = scene.hoop->puncture;
      p.alpha_N_per_m_pow_beta = q.alpha;
      p.beta = q.beta;
      p.yield_force_N = q.yield;
      p.drop_force_N = q.drop;
      p.drop_time_s = q.drop_time;
      p.friction_coefficient = q.mu;
      p.grip_normal_force_N = q.grip;
      scene.hoop->fabric.tension_N_per_m = q.alpha > 1e6 ? 1e6 : 1e-3;
      const Model model = build(scene);
      State state = make_state(model);
      auto path = [](double t) { return glm::dvec3(0.03 * std::sin(3 * t), 0.01 * std::cos(11 * t), 0.03 * std::sin(2 * t)); };
      const auto ticks = drive(model, state, path, std::max(40 * dt, 0.3), dt);
      for (int i = 0; i < 20; ++i) step(model, state, sample(state.tool_m), dt);  // zero velocity, held
      for (const auto& t : ticks) {
        ASSERT_TRUE(std::isfinite(glm::length(t.force_N)));
        ASSERT_LE(glm::length(t.force_N), scene.tool.max_force_N + 1e-9);
      }
      EXPECT_TRUE(std::isfinite(physics::fabric_energy_J(*model.fabric(), *state.fabric)));
      EXPECT_EQ(state.warnings.total(), 0u);
    }
  }
}

}  // namespace
}  // namespace heritage::engine
