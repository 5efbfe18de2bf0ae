#include "engine/haptics/touch_substeps.hpp"

#include <cmath>
#include <random>

#include "engine/haptics/simulated_touch.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::engine::haptics {
namespace {

class TouchSubstepsTest : public testing::HeritageTest {};

// The stock Touch's coefficients at n substeps, gripped or let go.
SubstepCoefficients stock(int n, bool gripping) {
  const SimulatedTouchParams p;
  const double h = p.limits.servo_period_s / n, h_per_m = h / p.mass_kg;
  const double k = gripping ? p.hand.stiffness_N_per_m : 0.0, c = gripping ? p.hand.damping_Ns_per_m : 0.0;
  return {n, h, k * h_per_m, (p.damping_Ns_per_m + c) * h_per_m, p.coulomb_friction_N * h_per_m};
}

TEST_F(TouchSubstepsTest, TheClosedFormAgreesWithTheSubstepLoopOnRandomStates) {
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> pos(-0.1, 0.1), vel(-0.5, 0.5), unit(0.0, 1.0);
  int closed = 0, total = 0;
  for (int n : {1, 2, 3, 8, 64}) {
    for (bool gripping : {false, true}) {
      const SubstepPlan plan = SubstepPlan::build(stock(n, gripping));
      const double f = plan.coefficients().friction_m_per_s, kx = plan.coefficients().kx_per_s;
      for (int trial = 0; trial < 4000; ++trial) {
        const double x = pos(rng);
        const double v = unit(rng) < 0.2 ? 0.0 : vel(rng) * std::pow(10.0, -4.0 * unit(rng));
        // The other forces: around the spring's pull at x, from well inside
        // the friction band to far beyond it.
        const double a0 = kx * x + (unit(rng) - 0.5) * f * std::pow(10.0, 3.0 * unit(rng));
        const double a_step = (unit(rng) - 0.5) * f * 1e-2;
        const SubstepPlan::Axis r = plan.advance(x, v, a0, a_step);
        const SubstepPlan::Axis q = plan.advance_stepwise(x, v, a0, a_step);
        EXPECT_NEAR(r.x_m, q.x_m, 1e-15 + 1e-13 * std::fabs(x)) << "n=" << n << " x=" << x << " v=" << v;
        EXPECT_NEAR(r.v_m_per_s, q.v_m_per_s, 1e-15 + 1e-12 * std::fabs(v)) << "n=" << n << " v=" << v;
        EXPECT_NEAR(r.v2_sum, q.v2_sum, 1e-24 + 1e-11 * q.v2_sum) << "n=" << n;
        closed += r.closed_form;
        ++total;
      }
    }
  }
  EXPECT_GT(closed, total / 2);   // most periods take the map
  EXPECT_LT(closed, total);       // and the loop's cases occur
}

TEST_F(TouchSubstepsTest, SlidingAndHeldPeriodsTakeTheMapStartsAndReversalsTheLoop) {
  const SubstepPlan plan = SubstepPlan::build(stock(8, true));
  const double f = plan.coefficients().friction_m_per_s, kx = plan.coefficients().kx_per_s;
  const double x = 0.02;
  // Sliding well away from zero speed.
  EXPECT_TRUE(plan.advance(x, 0.1, kx * x, 0.0).closed_form);
  EXPECT_TRUE(plan.advance(x, -0.1, kx * x, 0.0).closed_form);
  // Held: the other forces stay inside the friction band, so nothing moves.
  const SubstepPlan::Axis held = plan.advance(x, 0.0, kx * x + 0.5 * f, 0.0);
  EXPECT_TRUE(held.closed_form);
  EXPECT_EQ(held.x_m, x);
  EXPECT_EQ(held.v_m_per_s, 0.0);
  // Breaking away from rest: the first substep's direction comes from the force.
  const SubstepPlan::Axis start = plan.advance(x, 0.0, kx * x + 3.0 * f, 0.0);
  EXPECT_FALSE(start.closed_form);
  EXPECT_GT(start.v_m_per_s, 0.0);
  // A slow slide the friction stops within the period: held at zero, not reversed.
  const SubstepPlan::Axis stop = plan.advance(x, 1e-3 * f, kx * x + 0.5 * f, 0.0);
  EXPECT_FALSE(stop.closed_form);
  EXPECT_EQ(stop.v_m_per_s, 0.0);
  // A force beyond the friction that reverses the motion within the period.
  const SubstepPlan::Axis reverse = plan.advance(x, 1e-3 * f, kx * x - 5.0 * f, 0.0);
  EXPECT_FALSE(reverse.closed_form);
  EXPECT_LT(reverse.v_m_per_s, 0.0);
}

TEST_F(TouchSubstepsTest, ADrivenTrajectoryFollowsTheSubstepLoop) {
  // The hand pulling the tip to and fro at 2 Hz, with a 9.5 Hz tremor, for 2 s.
  const SubstepPlan plan = SubstepPlan::build(stock(8, true));
  const double kx = plan.coefficients().kx_per_s, h = plan.coefficients().h_s;
  double xr = 0.0, vr = 0.0, xq = 0.0, vq = 0.0, max_dx = 0.0;
  int closed = 0;
  const int ticks = 2000;
  for (int t = 0; t < ticks; ++t) {
    const double time = 1e-3 * t;
    const double target = 0.02 * std::sin(2 * M_PI * 2.0 * time) + 1e-4 * std::sin(2 * M_PI * 9.5 * time);
    const double target_v = 0.02 * 2 * M_PI * 2.0 * std::cos(2 * M_PI * 2.0 * time);
    const double a0 = kx * (target + target_v * 0.5 * h), a_step = kx * h * target_v;
    const SubstepPlan::Axis r = plan.advance(xr, vr, a0, a_step);
    const SubstepPlan::Axis q = plan.advance_stepwise(xq, vq, a0, a_step);
    xr = r.x_m;
    vr = r.v_m_per_s;
    xq = q.x_m;
    vq = q.v_m_per_s;
    closed += r.closed_form;
    max_dx = std::max(max_dx, std::fabs(xr - xq));
  }
  EXPECT_LT(max_dx, 1e-12);  // metres: rounding, not a different scheme
  EXPECT_GT(closed, 9 * ticks / 10);
}

}  // namespace
}  // namespace heritage::engine::haptics
