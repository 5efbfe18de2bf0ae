#include "engine/haptics/simulated_touch.hpp"

#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "tests/support/fixture.hpp"

namespace heritage::engine::haptics {
namespace {

class SimulatedTouchTest : public testing::HeritageTest {};

SimulatedTouchParams free_mass() {
  SimulatedTouchParams p;
  p.damping_Ns_per_m = 0.0;
  p.coulomb_friction_N = 0.0;
  p.encoder_resolution_m = 0.0;
  p.hand.gripping = false;
  return p;
}

TEST_F(SimulatedTouchTest, HeldForceAcceleratesTheMass) {
  SimulatedTouchParams p = free_mass();
  p.substeps = 64;
  SimulatedTouch touch(p);
  const engine::ForceCommand f{glm::dvec3(0.5, 0.0, 0.0)};
  for (int k = 0; k < 100; ++k) {
    (void)touch.begin_tick();
    touch.end_tick(f);
  }
  const double t = 0.1;
  const double expected_m = 0.5 * t * t / (2 * p.mass_kg);
  // Semi-implicit Euler over 6400 steps: relative error ~ 1/6400; 10x margin.
  EXPECT_NEAR(touch.plant().position_m.x, expected_m, expected_m * 2e-3);
  EXPECT_NEAR(touch.plant().velocity_m_per_s.x, 0.5 * t / p.mass_kg, 1e-9);
  EXPECT_NEAR(touch.plant().motor_work_J, 0.5 * expected_m, 0.5 * expected_m * 2e-3);
}

TEST_F(SimulatedTouchTest, SaturatesAtPeakForce) {
  SimulatedTouch touch(free_mass());
  (void)touch.begin_tick();
  touch.end_tick(engine::ForceCommand{glm::dvec3(0.0, 10.0, 0.0)});
  EXPECT_NEAR(glm::length(touch.plant().applied_force_N), 3.3, 1e-12);
  EXPECT_GT(touch.plant().applied_force_N.y, 0.0);
}

TEST_F(SimulatedTouchTest, ThermalModelEnforcesTheContinuousForce) {
  SimulatedTouchParams p = free_mass();
  p.substeps = 1;
  p.thermal_time_constant_s = 2.0;  // a short constant keeps the test fast; the law is the same
  SimulatedTouch touch(p);
  double early = 0, late_sq = 0;
  int late_n = 0;
  for (int k = 0; k < 30000; ++k) {
    (void)touch.begin_tick();
    touch.end_tick(engine::ForceCommand{glm::dvec3(3.0, 0.0, 0.0)});
    const double f = glm::length(touch.plant().applied_force_N);
    if (k == 0) early = f;
    if (k >= 20000) {
      late_sq += f * f;
      ++late_n;
    }
  }
  EXPECT_NEAR(early, 3.0, 1e-12);  // cool motor: the full command
  const double rms = std::sqrt(late_sq / late_n);
  EXPECT_LE(rms, 0.88 * 1.01);
  EXPECT_GE(rms, 0.88 * 0.9);
}

TEST_F(SimulatedTouchTest, ReportsQuantizedPositionsOneDelayLate) {
  SimulatedTouchParams p = free_mass();
  p.encoder_resolution_m = 0.055e-3;
  p.transport_delay_ticks = 2;
  SimulatedTouch touch(p);
  std::vector<double> truth;
  for (int k = 0; k < 40; ++k) {
    truth.push_back(touch.plant().position_m.x);
    const engine::DeviceSample s = touch.begin_tick();
    const double q = s.position_m.x / p.encoder_resolution_m;
    EXPECT_NEAR(q, std::round(q), 1e-6) << "not on the encoder grid at tick " << k;
    const int src = k >= 2 ? k - 2 : 0;
    EXPECT_NEAR(s.position_m.x, truth[static_cast<std::size_t>(src)], p.encoder_resolution_m / 2 + 1e-12) << k;
    touch.end_tick(engine::ForceCommand{glm::dvec3(0.3, 0.0, 0.0)});
  }
}

TEST_F(SimulatedTouchTest, CoulombFrictionHoldsBelowAndSlidesAbove) {
  SimulatedTouchParams p = free_mass();
  p.coulomb_friction_N = 0.05;
  SimulatedTouch below(p), above(p);
  for (int k = 0; k < 200; ++k) {
    (void)below.begin_tick();
    below.end_tick(engine::ForceCommand{glm::dvec3(0.04, 0.0, 0.0)});
    (void)above.begin_tick();
    above.end_tick(engine::ForceCommand{glm::dvec3(0.06, 0.0, 0.0)});
  }
  EXPECT_EQ(below.plant().position_m.x, 0.0);
  // Net 0.01 N on 45 g for 0.2 s: 4.4 mm.
  EXPECT_NEAR(above.plant().position_m.x, 0.01 * 0.04 / (2 * p.mass_kg), 2e-4);
  // Released, the sliding tip stops and never reverses under friction alone.
  double last = above.plant().position_m.x;
  for (int k = 0; k < 500; ++k) {
    (void)above.begin_tick();
    above.end_tick(engine::ForceCommand{});
    EXPECT_GE(above.plant().position_m.x, last - 1e-15);
    last = above.plant().position_m.x;
  }
  EXPECT_EQ(above.plant().velocity_m_per_s.x, 0.0);
}

TEST_F(SimulatedTouchTest, HandPullsTheTipToItsTarget) {
  SimulatedTouchParams p;
  SimulatedTouch touch(p);
  touch.set_hand_target(glm::dvec3(0.0, 0.0, 0.01));
  for (int k = 0; k < 3000; ++k) {
    (void)touch.begin_tick();
    touch.end_tick(engine::ForceCommand{});
  }
  // Friction 0.02 N over a 200 N/m grip leaves at most 0.1 mm.
  EXPECT_NEAR(touch.plant().position_m.z, 0.01, 0.02 / 200.0 + 1e-6);
}

// The plant's substeps as first written: forces in newtons, one substep at
// a time, the friction rule per axis. The tabulated map must follow it.
struct ReferencePlant {
  glm::dvec3 x{0.0}, v{0.0};
  double work_J = 0.0, loss_J = 0.0;
  void period(const SimulatedTouchParams& p, const glm::dvec3& force_N, const glm::dvec3& target_m,
              const glm::dvec3& target_v_m_per_s) {
    const int n = p.substeps;
    const double h = p.limits.servo_period_s / n, h_per_m = h / p.mass_kg, b = p.damping_Ns_per_m;
    const double fc = p.coulomb_friction_N;
    for (int i = 0; i < n; ++i) {
      glm::dvec3 other = force_N - b * v;
      if (p.hand.gripping) {
        const glm::dvec3 target = target_m + target_v_m_per_s * ((i + 0.5) * h);
        other += p.hand.stiffness_N_per_m * (target - x) + p.hand.damping_Ns_per_m * (target_v_m_per_s - v);
      }
      glm::dvec3 v_new;
      for (int a = 0; a < 3; ++a) {
        if (v[a] == 0.0 && std::fabs(other[a]) <= fc) {
          v_new[a] = 0.0;
          continue;
        }
        const double dir = v[a] != 0.0 ? (v[a] > 0.0 ? 1.0 : -1.0) : (other[a] > 0.0 ? 1.0 : -1.0);
        const double va = v[a] + (other[a] - fc * dir) * h_per_m;
        v_new[a] = (v[a] != 0.0 && va * v[a] < 0.0 && std::fabs(other[a]) <= fc) ? 0.0 : va;
      }
      const glm::dvec3 dx = v_new * h;
      work_J += glm::dot(force_N, dx);
      loss_J += b * glm::dot(v_new, v_new) * h;
      x += dx;
      v = v_new;
    }
  }
};

TEST_F(SimulatedTouchTest, FollowsTheSubstepByStepPlantThroughGripsReleasesStopsAndReversals) {
  SimulatedTouchParams p;
  p.encoder_resolution_m = 0.0;
  SimulatedTouch touch(p);
  ReferencePlant ref;
  double max_dx_m = 0.0, max_dv_m_per_s = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const double t = 1e-3 * k;
    // The hand sweeps each axis at its own rate, lets go for 0.3 s every
    // 1.5 s, and the motor pushes below its continuous rating, so neither
    // saturation nor the thermal derating acts.
    const glm::dvec3 target_m{0.02 * std::sin(2 * M_PI * 1.3 * t), 0.01 * std::sin(2 * M_PI * 0.4 * t) + 0.002,
                              0.004 * std::sin(2 * M_PI * 9.5 * t)};
    const glm::dvec3 target_v{0.02 * 2 * M_PI * 1.3 * std::cos(2 * M_PI * 1.3 * t),
                              0.01 * 2 * M_PI * 0.4 * std::cos(2 * M_PI * 0.4 * t),
                              0.004 * 2 * M_PI * 9.5 * std::cos(2 * M_PI * 9.5 * t)};
    const glm::dvec3 force_N{0.3 * std::cos(2 * M_PI * 0.7 * t), 0.0, 0.2 * std::sin(2 * M_PI * 3.1 * t)};
    const bool gripping = std::fmod(t, 1.5) < 1.2;
    touch.set_gripping(gripping);
    p.hand.gripping = gripping;
    touch.set_hand_target(target_m, target_v);
    (void)touch.begin_tick();
    touch.end_tick(engine::ForceCommand{force_N});
    ref.period(p, force_N, target_m, target_v);
    max_dx_m = std::max(max_dx_m, glm::length(touch.plant().position_m - ref.x));
    max_dv_m_per_s = std::max(max_dv_m_per_s, glm::length(touch.plant().velocity_m_per_s - ref.v));
  }
  EXPECT_LT(max_dx_m, 1e-12);      // rounding, over 6 s
  EXPECT_LT(max_dv_m_per_s, 1e-9);
  EXPECT_NEAR(touch.plant().motor_work_J, ref.work_J, 1e-9 * std::fabs(ref.work_J) + 1e-15);
  EXPECT_NEAR(touch.plant().damping_loss_J, ref.loss_J, 1e-9 * ref.loss_J);
  EXPECT_GT(ref.loss_J, 0.0);
}

double trajectory_error(int substeps) {
  auto run = [](int n) {
    SimulatedTouchParams p;
    p.substeps = n;
    p.encoder_resolution_m = 0.0;
    SimulatedTouch touch(p);
    for (int k = 0; k < 500; ++k) {
      touch.set_hand_target(glm::dvec3(0.0, 0.0, 0.01 * std::sin(0.02 * k)));
      (void)touch.begin_tick();
      touch.end_tick(engine::ForceCommand{glm::dvec3(0.0, 0.0, 0.5 * std::cos(0.05 * k))});
    }
    return touch.plant().position_m.z;
  };
  static const double reference = run(512);
  return std::fabs(run(substeps) - reference);
}

TEST_F(SimulatedTouchTest, IntegrationErrorShrinksWithSubsteps) {
  const double e1 = trajectory_error(1), e4 = trajectory_error(4), e16 = trajectory_error(16);
  EXPECT_GT(e1, e4);
  EXPECT_GT(e4, e16);
  EXPECT_GT(e1, 0.0);
}

TEST_F(SimulatedTouchTest, TransportDelayComesWithTheDampingCalibratedForIt) {
  const SimulatedTouchParams d0 = SimulatedTouchParams::with_transport_delay(0);
  const SimulatedTouchParams d1 = SimulatedTouchParams::with_transport_delay(1);
  EXPECT_EQ(d0.transport_delay_ticks, 0);
  EXPECT_NEAR(d0.damping_Ns_per_m, 500.0 * 0.5e-3, 1e-12);
  EXPECT_EQ(d1.transport_delay_ticks, 1);
  EXPECT_NEAR(d1.limits.transport_delay_s, 1e-3, 1e-15);
  EXPECT_NEAR(d1.damping_Ns_per_m, d1.limits.device_damping_Ns_per_m, 1e-15);
  EXPECT_NEAR(d1.damping_Ns_per_m, 500.0 * 1.5e-3, 1e-12);
  // The default plant is the one-tick one (the Touch's one sample of transport delay).
  const SimulatedTouchParams standard;
  EXPECT_EQ(standard.transport_delay_ticks, 1);
  EXPECT_NEAR(standard.damping_Ns_per_m, d1.damping_Ns_per_m, 1e-15);
  EXPECT_NEAR(standard.limits.transport_delay_s, d1.limits.transport_delay_s, 1e-15);
}

}  // namespace
}  // namespace heritage::engine::haptics
