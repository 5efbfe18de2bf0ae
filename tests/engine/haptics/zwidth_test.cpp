// Z-width: the range of wall stiffness and damping the simulated Touch can
// render without buzzing, measured in simulated time.
#include <cmath>

#include "engine/haptics/wall_experiment.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::engine::haptics {
namespace {

class ZWidthTest : public testing::HeritageTest {};

constexpr double kT = 1e-3;

// The ideal linear plant Colgate & Brown analysed: no friction, no
// quantization, no transport delay. (Friction and quantization move the
// boundary, as Abbott & Okamura 2005 show; that is tested separately.)
WallExperimentParams ideal(double K, double B) {
  WallExperimentParams p;
  p.stiffness_N_per_m = K;
  p.damping_Ns_per_m = B;
  p.passivity = false;
  p.press_seconds = 3.0;
  p.startup_ramp = false;
  p.touch.coulomb_friction_N = 0.0;
  p.touch.encoder_resolution_m = 0.0;
  p.touch.transport_delay_ticks = 0;
  return p;
}

bool unstable(const WallExperimentParams& p) {
  const WallExperimentResult r = run_wall_experiment(p);
  // Growing, saturating or clearly ringing: the wall is past its stability boundary.
  return r.oscillation_growth_per_s > 0.0 || r.safety.force_clamp > 0 || r.oscillation_rms_m > 1e-3;
}

// The smallest K in [50, 8000] N/m at which the wall goes unstable: a 10 %
// sweep to bracket it, then bisection.
template <typename Make>
double measured_boundary_N_per_m(Make make) {
  double lo = 50.0, hi = 8000.0;
  for (double K = 50.0; K < 8000.0; K *= 1.1) {
    if (unstable(make(K))) {
      hi = K;
      break;
    }
    lo = K;
  }
  for (int i = 0; i < 8; ++i) {
    const double mid = 0.5 * (lo + hi);
    (unstable(make(mid)) ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

// The damping the port sees: the mechanism's b plus the hand's grip damping
// (a parallel damper on the tip).
double port_damping(const WallExperimentParams& p) {
  return p.touch.damping_Ns_per_m + p.touch.hand.damping_Ns_per_m;
}

TEST_F(ZWidthTest, BoundaryAgreesWithColgateBrownWithinTwentyPercent) {
  // b > K T / 2 + |B|  =>  K* = 2 (b - |B|) / T. For B <= 0 the condition is
  // also the low-frequency stability limit, so the oscillation boundary must
  // match it. Measured ratios were 1.14-1.16.
  for (double B : {0.0, -0.05, -0.1}) {
    const double b = port_damping(ideal(100, B));
    const double predicted = 2.0 * (b - std::fabs(B)) / kT;
    const double measured = measured_boundary_N_per_m([B](double K) { return ideal(K, B); });
    EXPECT_NEAR(measured / predicted, 1.0, 0.2) << "B = " << B << ": measured " << measured << " N/m, predicted " << predicted;
  }
}

TEST_F(ZWidthTest, PositiveVirtualDampingIsConservativeInTheCondition) {
  // For B > 0 the |B| term is a passivity requirement (backward-difference
  // damping turns active near Nyquist); at the wall's ~20 Hz ringing it
  // stabilises instead, so the oscillation boundary sits above the passivity
  // prediction, near b + B > K T / 2 (measured ratio 1.14).
  for (double B : {0.05, 0.1}) {
    const double b = port_damping(ideal(100, B));
    const double passive = 2.0 * (b - B) / kT;
    const double low_frequency = 2.0 * (b + B) / kT;
    const double measured = measured_boundary_N_per_m([B](double K) { return ideal(K, B); });
    EXPECT_GT(measured, passive) << "B = " << B;
    EXPECT_NEAR(measured / low_frequency, 1.0, 0.2) << "B = " << B << ": measured " << measured;
  }
}

TEST_F(ZWidthTest, TransportDelayShrinksTheBoundaryAsPredicted) {
  // One sample of transport delay: b > K (T/2 + T) (Diolaiti et al. 2006). Measured ratio 1.05.
  auto make = [](double K) {
    WallExperimentParams p = ideal(K, 0.0);
    p.touch.transport_delay_ticks = 1;
    return p;
  };
  const double predicted = port_damping(make(100)) / (1.5 * kT);
  EXPECT_NEAR(measured_boundary_N_per_m(make) / predicted, 1.0, 0.2);
}

TEST_F(ZWidthTest, WithoutPassivityControlAStiffWallGeneratesEnergyAndBuzzes) {
  WallExperimentParams p = ideal(2000.0, 0.0);
  const WallExperimentResult r = run_wall_experiment(p);
  EXPECT_TRUE(r.sustained_oscillation);
  EXPECT_GT(r.net_energy_generated_J, 1e-3);
}

TEST_F(ZWidthTest, PassivityControlKeepsEnergyBoundedUpTo5000NPerM) {
  for (const bool ideal_plant : {true, false}) {
    for (double K : {100.0, 400.0, 800.0, 1600.0, 3200.0, 5000.0}) {
      for (double B : {0.0, 0.05}) {
        WallExperimentParams p = ideal(K, B);
        if (!ideal_plant) p.touch = SimulatedTouchParams{};  // friction, quantization: the default plant
        p.passivity = true;
        const WallExperimentResult r = run_wall_experiment(p);
        SCOPED_TRACE(::testing::Message() << "K = " << K << ", B = " << B << ", ideal plant " << ideal_plant);
        EXPECT_FALSE(r.sustained_oscillation) << "RMS " << r.oscillation_rms_m << " m, growth " << r.oscillation_growth_per_s;
        // Net energy over press and release: dissipated, never generated
        // beyond 0.1 mJ (measured <= 0 everywhere); without control K = 5000
        // generates ~0.25 J.
        EXPECT_LT(r.net_energy_generated_J, 1e-4);
        EXPECT_GT(r.passivity.min_energy_J, -0.05);
      }
    }
  }
}

}  // namespace
}  // namespace heritage::engine::haptics
