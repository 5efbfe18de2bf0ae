// Eq. (3) rigid contact through the god-object proxy: the penalty force, a
// tool that can never pass through, no kick when starting inside, the rim and
// concave corners, passivity of a slow press-and-release, long ticks.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "tests/engine/physics/test_scenes.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::engine {
namespace {

using namespace testing_scenes;

class RigidContactTest : public testing::HeritageTest {};

TEST_F(RigidContactTest, StaticPenetrationGivesKd) {
  const Model model = build(cylinder_scene());
  State state = make_state(model);
  step(model, state, sample({0.05, 0.05, 0}), 1e-3);
  EXPECT_FALSE(state.contact->in_contact);
  step(model, state, sample({0.039, 0.05, 0}), 1e-3);  // 1 mm in, zero velocity
  ASSERT_TRUE(state.contact->in_contact);
  const glm::dvec3 f = state.force.force_N;
  EXPECT_NEAR(f.x, 800 * 0.001, 1e-9);  // k_c d, outward (+x)
  EXPECT_NEAR(f.y, 0, 1e-12);
  EXPECT_NEAR(f.z, 0, 1e-12);
  EXPECT_NEAR(state.contact->proxy_m.x, 0.04, 1e-12);
  ASSERT_EQ(state.events.size(), 1u);
  EXPECT_EQ(state.events[0].kind, EventKind::contact_begin);
  state.events.clear();
  step(model, state, sample({0.045, 0.05, 0}), 1e-3);
  EXPECT_FALSE(state.contact->in_contact);
  EXPECT_EQ(state.force.force_N, glm::dvec3(0.0));
  ASSERT_EQ(state.events.size(), 1u);
  EXPECT_EQ(state.events[0].kind, EventKind::contact_end);
}

TEST_F(RigidContactTest, DampingOpposesPenetrationButNeverPulls) {
  const Model model = build(cylinder_scene());
  State state = make_state(model);
  step(model, state, sample({0.05, 0.05, 0}), 1e-3);
  step(model, state, sample({0.039, 0.05, 0}, {-0.1, 0, 0}), 1e-3);
  EXPECT_NEAR(state.force.force_N.x, 800 * 0.001 + 1.0 * 0.1, 1e-9);
  // Withdrawing fast: k d - b v < 0 would pull the tool in; the surface cannot pull.
  step(model, state, sample({0.0399, 0.05, 0}, {+1.0, 0, 0}), 1e-3);
  EXPECT_GE(state.force.force_N.x, 0.0);
  EXPECT_NEAR(glm::length(state.force.force_N), 0.0, 1e-12);
}

TEST_F(RigidContactTest, FastToolNeverPassesThrough) {
  const Model model = build(cylinder_scene());
  State state = make_state(model);
  step(model, state, sample({0.06, 0.05, 0}), 1e-3);
  // Across the whole vase in one tick: the proxy stays on the entry side and pushes back.
  step(model, state, sample({-0.06, 0.05, 0}), 1e-3);
  ASSERT_TRUE(state.contact->in_contact);
  EXPECT_NEAR(state.contact->proxy_m.x, 0.04, 1e-9);
  EXPECT_GT(state.force.force_N.x, 0);
  EXPECT_LE(glm::length(state.force.force_N), model.scene().tool.max_force_N + 1e-12);
  // Staying on the far side keeps it in contact; coming back releases it.
  step(model, state, sample({-0.06, 0.05, 0.001}), 1e-3);
  EXPECT_TRUE(state.contact->in_contact);
  EXPECT_GT(state.contact->proxy_m.x, 0.03);
  step(model, state, sample({0.06, 0.05, 0}), 1e-3);
  EXPECT_FALSE(state.contact->in_contact);
}

TEST_F(RigidContactTest, StartingInsideRampsOutWithoutKick) {
  const Model model = build(cylinder_scene());
  State state = make_state(model);
  const glm::dvec3 inside{0.03, 0.05, 0};  // 10 mm deep: 8 N at full stiffness
  double previous = 0, max_step_change = 0;
  for (int i = 0; i < 600; ++i) {
    const ForceCommand f = step(model, state, sample(inside), 1e-3);
    const double m = glm::length(f.force_N);
    if (i == 0) { EXPECT_LT(m, 0.05); }
    max_step_change = std::max(max_step_change, std::fabs(m - previous));
    previous = m;
  }
  EXPECT_TRUE(state.contact->in_contact);
  EXPECT_NEAR(previous, model.scene().tool.max_force_N, 1e-9);  // full force after the ramp, clamped
  // Ramp over 0.5 s: about 8 N / 500 ticks per tick, far from a kick.
  EXPECT_LT(max_step_change, 0.05);
}

TEST_F(RigidContactTest, RimSlideStaysBoundedAndContinuous) {
  const Model model = build(cylinder_scene());
  State state = make_state(model);
  // Press 1 mm into the side and slide up over the rim and across the lid.
  auto path = [](double t) {
    if (t < 1.0) return glm::dvec3(0.039, 0.05 + 0.06 * t, 0);         // up the side to above the rim
    if (t < 1.5) return glm::dvec3(0.039, 0.11 - 0.022 * (t - 1.0), 0);  // down onto the lid, 1 mm in
    return glm::dvec3(0.039 - 0.03 * (t - 1.5), 0.099, 0);              // then in across the lid
  };
  const auto ticks = drive(model, state, path, 2.5);
  double max_force = 0, max_proxy_jump = 0;
  State replay = make_state(model);
  bool was_in_contact = false;
  glm::dvec3 last_proxy{0.0};
  int releases = 0;
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    const double m = glm::length(ticks[i].force_N);
    ASSERT_TRUE(std::isfinite(m));
    max_force = std::max(max_force, m);
    step(model, replay, sample(ticks[i].position_m), 1e-3);
    const bool in = replay.contact->in_contact;
    if (in && was_in_contact) max_proxy_jump = std::max(max_proxy_jump, glm::length(replay.contact->proxy_m - last_proxy));
    releases += was_in_contact && !in;
    was_in_contact = in;
    last_proxy = replay.contact->proxy_m;
  }
  EXPECT_EQ(releases, 1);  // over the rim
  EXPECT_TRUE(was_in_contact);  // back on the lid
  EXPECT_LE(max_force, 800 * 0.0015);  // never more than k times the ~1 mm press (plus the corner)
  EXPECT_LT(max_proxy_jump, 0.0015);   // the proxy slides; it never jumps across the vase
  EXPECT_EQ(state.warnings.total(), 0u);
}

TEST_F(RigidContactTest, ConcaveCornerHoldsTheProxy) {
  const Model model = build(shoulder_scene());
  State state = make_state(model);
  // Approach the neck's concave corner (r = 20 mm, h = 60 mm) from outside along its bisector and push in.
  const glm::dvec2 corner{0.02, 0.06};
  const glm::dvec2 bisector = glm::normalize(glm::dvec2(1, 2) / std::sqrt(5.0) + glm::dvec2(1, 0));
  auto path = [&](double t) {
    const double s = 0.01 - 0.012 * t;  // from 10 mm outside to 2 mm inside
    const glm::dvec2 q = corner + s * bisector;
    return glm::dvec3(q.x, q.y, 0);
  };
  const auto ticks = drive(model, state, path, 1.0);
  ASSERT_TRUE(state.contact->in_contact);
  const auto* surface = model.vase_surface();
  const glm::dvec2 proxy = surface->to_meridian(state.contact->proxy_m);
  EXPECT_LT(glm::length(proxy - corner), 0.0021);  // at (or next to) the corner
  for (const auto& t : ticks) {
    ASSERT_TRUE(std::isfinite(glm::length(t.force_N)));
    EXPECT_LE(glm::length(t.force_N), 800 * 0.0021);
  }
}

TEST_F(RigidContactTest, SlowPressAndReleaseIsPassive) {
  const Model model = build(cylinder_scene());
  State state = make_state(model);
  // 2 s in, 2 s out, 3 mm deep: the energy the wall gives the tool is <= 0.
  auto path = [](double t) {
    const double depth = 0.003 * std::sin(M_PI * t / 4.0);
    return glm::dvec3(0.0405 - depth, 0.05, 0);
  };
  const auto ticks = drive(model, state, path, 4.0);
  double work_on_tool = 0;
  for (std::size_t i = 0; i + 1 < ticks.size(); ++i)
    work_on_tool += glm::dot(ticks[i].force_N, ticks[i + 1].position_m - ticks[i].position_m);
  EXPECT_LE(work_on_tool, 0.0);
  // And without damping the sampled spring would not be (Colgate): the damping is what makes it passive.
  Scene undamped = cylinder_scene();
  undamped.vase->contact.damping_Ns_per_m = 0;
  const Model m0 = build(undamped);
  State s0 = make_state(m0);
  const auto t0 = drive(m0, s0, path, 4.0);
  double w0 = 0;
  for (std::size_t i = 0; i + 1 < t0.size(); ++i) w0 += glm::dot(t0[i].force_N, t0[i + 1].position_m - t0[i].position_m);
  EXPECT_GT(w0, 0.0);
}

TEST_F(RigidContactTest, LongTickAndExtremeParametersStayFinite) {
  for (double k : {1e-6, 800.0, 1e9}) {
    for (double dt : {1e-6, 1e-3, 0.05, 0.5}) {
      Scene scene = shoulder_scene();
      scene.vase->contact.stiffness_N_per_m = k;
      scene.vase->contact.damping_Ns_per_m = k > 1e6 ? 1e3 : 1.0;
      scene.vase->contact.friction_coefficient = 0.5;
      scene.vase->angular_velocity_rad_per_s = 3.0;
      const Model model = build(scene);
      State state = make_state(model);
      auto path = [](double t) { return glm::dvec3(0.045 * std::cos(7 * t), 0.11 * std::fabs(std::sin(3 * t)), 0.045 * std::sin(5 * t)); };
      const auto ticks = drive(model, state, path, std::max(200 * dt, 0.05), dt);
      for (const auto& t : ticks) {
        ASSERT_TRUE(std::isfinite(t.force_N.x) && std::isfinite(t.force_N.y) && std::isfinite(t.force_N.z));
        ASSERT_LE(glm::length(t.force_N), scene.tool.max_force_N + 1e-9);
      }
      EXPECT_EQ(state.warnings.total(), 0u);
    }
  }
}

}  // namespace
}  // namespace heritage::engine
