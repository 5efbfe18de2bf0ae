// Z-width: the range of wall stiffness and damping the simulated Touch can
// render without buzzing, measured in simulated time.
//
// Two boundaries are measured, because they differ. The passivity boundary
// is a property of the device port alone (no hand assumed): the issue's
// condition b > K T / 2 + |B| is exactly that boundary, for either sign of B.
// The oscillation (stability) boundary is what one particular hand sees; it
// is the same line for B <= 0 and lies above it for B > 0. Passivity is
// sufficient for stability with every passive hand, not necessary for
// stability with a given one.
#include <algorithm>
#include <cmath>
#include <vector>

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
  p.touch = SimulatedTouchParams::with_transport_delay(0);
  p.stiffness_N_per_m = K;
  p.damping_Ns_per_m = B;
  p.passivity = false;
  p.press_seconds = 3.0;
  p.startup_ramp = false;
  p.touch.coulomb_friction_N = 0.0;
  p.touch.encoder_resolution_m = 0.0;
  p.tremor.rms_m = 0.0;  // Colgate's analysis: the press is the only input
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
  // The issue's check, where it is physically valid. b > K T / 2 + |B|  =>
  // K* = 2 (b - |B|) / T. For B <= 0 the condition is also the low-frequency
  // stability limit, so the oscillation boundary must match it. Measured
  // ratios were 1.14-1.16.
  for (double B : {0.0, -0.05, -0.1}) {
    const double b = port_damping(ideal(100, B));
    const double predicted = 2.0 * (b - std::fabs(B)) / kT;
    const double measured = measured_boundary_N_per_m([B](double K) { return ideal(K, B); });
    EXPECT_NEAR(measured / predicted, 1.0, 0.2) << "B = " << B << ": measured " << measured << " N/m, predicted " << predicted;
  }
}

TEST_F(ZWidthTest, PositiveVirtualDampingStabilisesBeyondThePassivityLine) {
  // Why the issue's condition is not the oscillation boundary for B > 0.
  // Per frequency w the port is passive iff b > K T / 2 - B cos(w T)
  // (Colgate & Schenkel 1997; the next test measures it). For B > 0 the
  // worst case is the Nyquist frequency, where the backward-difference
  // velocity makes the virtual damper active: hence + |B|. A hand-held wall
  // rings at ~20 Hz (w T ~ 0.13, cos ~ 1), where the same damper dissipates,
  // so what decides its oscillation is b + B > K T / 2 (the form Gil et al.,
  // IEEE TCST 12(4), 2004, derive with Routh-Hurwitz). The measured boundary
  // must never lie below the passivity prediction (that would make the
  // device check unsafe) and sits within 20 % of b + B > K T / 2 (measured
  // ratio 1.14).
  for (double B : {0.05, 0.1}) {
    const double b = port_damping(ideal(100, B));
    const double passive = 2.0 * (b - B) / kT;
    const double low_frequency = 2.0 * (b + B) / kT;
    const double measured = measured_boundary_N_per_m([B](double K) { return ideal(K, B); });
    EXPECT_GT(measured, passive) << "B = " << B;
    EXPECT_NEAR(measured / low_frequency, 1.0, 0.2) << "B = " << B << ": measured " << measured;
  }
}

// The mean power [W] that the device port (the sampled wall of Eq. (3) plus
// the mechanism's damper b) delivers to a hand that moves the tip through
// the samples z_k = z0 + A cos(theta k) at constant speed within each period,
// with samples `delay` ticks old and the backward-difference velocity the
// device reports. Constant speed between samples is the motion that loses
// least in the damper for given samples: Colgate & Schenkel's worst case, so
// this measures the passivity boundary itself (a smooth sinusoid would lose
// up to pi^2/8 times more near Nyquist). Position-driven, so the mass stores
// no net energy; > 0 means the port is active at that frequency.
double port_power_W(double K, double B, double b, int delay, double theta) {
  constexpr int kTicks = 4000;
  const double z0 = -5e-3, A = 0.2e-3;  // always in contact, far from the wall's no-pull clamp
  const int first = -delay - 1;
  std::vector<double> zs;
  for (int k = first; k <= kTicks; ++k) zs.push_back(z0 + A * std::cos(theta * k));
  auto z = [&](int k) { return zs[static_cast<std::size_t>(k - first)]; };
  const PenaltyWall wall{K, B};
  double work_J = 0.0, loss_J = 0.0;
  for (int k = 0; k < kTicks; ++k) {
    engine::DeviceSample s;
    s.position_m.z = z(k - delay);
    s.velocity_m_per_s.z = (z(k - delay) - z(k - delay - 1)) / kT;
    const double dz = z(k + 1) - z(k);
    work_J += wall(s, kT).force_N.z * dz;  // the held force through this period's motion
    loss_J += b * dz * dz / kT;            // b v^2 T at the constant speed dz / T
  }
  const double stored_change_J = 0.5 * K * (z(kTicks) * z(kTicks) - z(0) * z(0));
  return (work_J + stored_change_J - loss_J) / (kTicks * kT);
}

// The largest K at which the port is passive at every frequency of a grid
// that reaches the Nyquist frequency: bisection on K.
double measured_passive_boundary_N_per_m(double B, double b, int delay) {
  std::vector<double> thetas;
  for (int i = 1; i <= 40; ++i) thetas.push_back(M_PI * i / 40.0);
  auto active = [&](double K) {
    return std::any_of(thetas.begin(), thetas.end(), [&](double th) { return port_power_W(K, B, b, delay, th) > 0.0; });
  };
  double lo = 0.0, hi = 20000.0;
  for (int i = 0; i < 24; ++i) {
    const double mid = 0.5 * (lo + hi);
    (active(mid) ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST_F(ZWidthTest, PassivityBoundaryIsTheIssuesConditionForEitherSignOfB) {
  // The issue's condition, measured as what it is: the passivity boundary of
  // the port, with no hand assumed. It holds for B > 0 as well (there the
  // port turns active near Nyquist first). check_wall() must agree.
  const DeviceLimits touch = touch_limits();
  const double b = touch.device_damping_Ns_per_m;
  for (double B : {-0.1, -0.05, 0.0, 0.05, 0.1}) {
    const double measured = measured_passive_boundary_N_per_m(B, b, 0);
    const double predicted = check_wall(touch, 100.0, B).max_passive_stiffness_N_per_m;
    EXPECT_NEAR(predicted, 2.0 * (b - std::fabs(B)) / kT, 1e-9);
    // Measured ratios 1.0000-1.0021: the grid's lowest frequency is pi/40
    // (cos = 0.997), so for B < 0 the measured boundary sits a fraction of a
    // percent above the w -> 0 limit; for B >= 0 it is exact.
    EXPECT_NEAR(measured / predicted, 1.0, 0.2) << "B = " << B << ": measured " << measured << ", predicted " << predicted;
    EXPECT_NEAR(measured / predicted, 1.0, 0.02) << "B = " << B;
  }
  // One tick of transport delay: b > K (T / 2 + T_d) (Diolaiti et al. 2006).
  const DeviceLimits delayed = touch_limits(kT);
  const double measured = measured_passive_boundary_N_per_m(0.0, delayed.device_damping_Ns_per_m, 1);
  EXPECT_NEAR(measured / check_wall(delayed, 100.0, 0.0).max_passive_stiffness_N_per_m, 1.0, 0.2) << measured;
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
  // The ideal plant without delay (Colgate's): no energy generated at all.
  for (double K : {100.0, 400.0, 800.0, 1600.0, 3200.0, 5000.0}) {
    for (double B : {0.0, 0.05}) {
      WallExperimentParams p = ideal(K, B);
      p.passivity = true;
      const WallExperimentResult r = run_wall_experiment(p);
      SCOPED_TRACE(::testing::Message() << "ideal plant, K = " << K << ", B = " << B);
      EXPECT_FALSE(r.sustained_oscillation) << "RMS " << r.oscillation_rms_m << " m, growth " << r.oscillation_growth_per_s;
      // Net energy over press and release: dissipated, never generated
      // beyond 0.1 mJ (measured <= 0 everywhere); without control K = 5000
      // generates ~0.25 J.
      EXPECT_LT(r.net_energy_generated_J, 1e-4);
      EXPECT_GT(r.passivity.min_energy_J, -0.05);
    }
  }
}

TEST_F(ZWidthTest, PassivityControlKeepsEnergyBoundedUpTo5000NPerMWithTheDefaultDelayedPlant) {
  // The default plant and hand: one tick of transport delay, friction,
  // quantization, tremor. The controller's damping is bounded by the Touch's
  // nominal 4 N s/m, which makes a delayed wall passive only up to
  // K = 4 / (T/2 + T_d) = 2667 N/m; above it the contact transient
  // generates a bounded amount of energy (measured 18-56 mJ at 3200-5000 N/m,
  // the same or less after a 9 s press than after a 3 s one) and the ringing
  // dies out. Without control the same wall generates seven times as much.
  const double T = touch_limits().servo_period_s;
  const double passive_limit = touch_limits().nominal_max_damping_Ns_per_m / (1.5 * T);
  for (double K : {100.0, 800.0, 2400.0, 3200.0, 5000.0}) {
    for (double B : {0.0, 0.05}) {
      WallExperimentParams p;
      p.stiffness_N_per_m = K;
      p.damping_Ns_per_m = B;
      p.passivity = true;
      ASSERT_EQ(p.touch.transport_delay_ticks, 1);
      p.press_seconds = 3.0;
      const WallExperimentResult short_press = run_wall_experiment(p);
      p.press_seconds = 9.0;
      const WallExperimentResult long_press = run_wall_experiment(p);
      SCOPED_TRACE(::testing::Message() << "delayed plant, K = " << K << ", B = " << B);
      EXPECT_FALSE(short_press.sustained_oscillation) << "RMS " << short_press.oscillation_rms_m;
      EXPECT_FALSE(long_press.sustained_oscillation) << "RMS " << long_press.oscillation_rms_m;
      EXPECT_LT(long_press.oscillation_rms_m, 1e-4);
      // Bounded: six more seconds of pressing add no more than 1 mJ.
      EXPECT_LT(long_press.net_energy_generated_J, short_press.net_energy_generated_J + 1e-3);
      if (K < passive_limit) {
        EXPECT_LT(short_press.net_energy_generated_J, 1e-4);
        EXPECT_LT(long_press.net_energy_generated_J, 1e-4);
      } else {
        EXPECT_LT(long_press.net_energy_generated_J, 0.1);
      }
      if (K == 5000.0 && B == 0.0) {
        p.passivity = false;
        const WallExperimentResult off = run_wall_experiment(p);
        // Measured 0.38 J against 0.053 J with control (the motor saturates, so the buzz is a limit cycle).
        EXPECT_GT(off.net_energy_generated_J, 5 * long_press.net_energy_generated_J);
      }
    }
  }
}

// The simulated Touch as `heritage haptics wall` runs it: friction, encoder
// quantization, a light grip and physiological tremor, with its mechanism
// damping calibrated for the transport delay assumed.
WallExperimentParams touch_wall(double K, int delay_ticks, bool passivity) {
  WallExperimentParams p;
  p.stiffness_N_per_m = K;
  p.passivity = passivity;
  p.press_seconds = 3.0;
  p.startup_ramp = false;
  p.touch = SimulatedTouchParams::with_transport_delay(delay_ticks);
  return p;
}

TEST_F(ZWidthTest, StockStiffnessIsStableWithAndWithoutTransportDelay) {
  // The stock 400 N/m (CHAI3D) must not buzz whatever delay is assumed; an
  // earlier calibration (b fixed for T_d = 0) buzzed at 175 N/m with one tick.
  for (int delay : {0, 1}) {
    SCOPED_TRACE(::testing::Message() << "delay " << delay << " ticks");
    const WallExperimentParams p = touch_wall(400.0, delay, false);
    EXPECT_TRUE(check_wall(p.touch.limits, 400.0, 0.0).passive);
    const WallExperimentResult r = run_wall_experiment(p);
    EXPECT_FALSE(r.sustained_oscillation) << "RMS " << r.oscillation_rms_m << " m";
    // The port gives the hand no energy: measured -0.0004 and -0.16 uJ in
    // the window (quantization noise); a buzz gives ~ +15 mJ.
    EXPECT_LT(r.window_port_energy_generated_J, 3e-5);
    EXPECT_LT(r.port_energy_generated_J, 0.0);
    EXPECT_EQ(r.safety.force_clamp, 0u);
  }
  // The ideal plant's oscillation boundary with one tick of delay stays
  // above the stock stiffness (b > K (T/2 + T_d) at 500 N/m by calibration).
  auto make = [](double K) {
    WallExperimentParams p = ideal(K, 0.0);
    p.touch = SimulatedTouchParams::with_transport_delay(1);
    p.touch.coulomb_friction_N = 0.0;
    p.touch.encoder_resolution_m = 0.0;
    return p;
  };
  EXPECT_GT(measured_boundary_N_per_m(make), 400.0);
}

TEST_F(ZWidthTest, TremorShowsTheSeedsWallBuzzingAndPassivityControlStopsIt) {
  // K = 800 N/m (the seed's 0.8 N/mm) with one tick of transport delay: the
  // port is active (b = 0.75 < K (T/2 + T_d) = 1.2 N*s/m) and the trembling
  // hand's press sets off a buzz the wall keeps feeding. Measured: RMS
  // 2.2 mm, +15 mJ from the port in the window.
  const WallExperimentResult off = run_wall_experiment(touch_wall(800.0, 1, false));
  EXPECT_TRUE(off.sustained_oscillation);
  EXPECT_GT(off.oscillation_rms_m, 0.5e-3);
  EXPECT_GT(off.window_port_energy_generated_J, 1e-3);
  EXPECT_GT(off.net_energy_generated_J, 1e-3);

  // Passivity control on: no oscillation, the wall generates nothing over
  // the run (measured -0.09 mJ) and the port feeds nothing in the window
  // (measured +3.8 uJ, quantization noise).
  const WallExperimentResult on = run_wall_experiment(touch_wall(800.0, 1, true));
  EXPECT_FALSE(on.sustained_oscillation) << "RMS " << on.oscillation_rms_m << " m";
  EXPECT_LT(on.net_energy_generated_J, 1e-4);
  EXPECT_LT(on.window_port_energy_generated_J, 3e-5);
  EXPECT_GT(on.passivity.active_ticks, 0u);
}

TEST_F(ZWidthTest, TremorExcitesAFrictionlessWallAtZeroDelay) {
  // Without friction the zero-delay plant is unstable at 800 N/m too
  // (b + b_hand = 0.3 < K T / 2 = 0.4 N*s/m); tremor keeps it ringing, and
  // passivity control ends it.
  auto make = [](bool passivity) {
    WallExperimentParams p = touch_wall(800.0, 0, passivity);
    p.touch.coulomb_friction_N = 0.0;
    return p;
  };
  const WallExperimentResult off = run_wall_experiment(make(false));
  EXPECT_TRUE(off.sustained_oscillation);
  EXPECT_GT(off.window_port_energy_generated_J, 1e-3);  // measured 8.9 mJ
  const WallExperimentResult on = run_wall_experiment(make(true));
  EXPECT_FALSE(on.sustained_oscillation) << "RMS " << on.oscillation_rms_m << " m";
  EXPECT_LT(on.net_energy_generated_J, 1e-4);
}

TEST_F(ZWidthTest, FrictionHidesTheZeroDelayInstabilityFromTremor) {
  // What the default `heritage haptics wall` shows at 800 N/m: the device
  // check says the port is active, but with 0.02 N of Coulomb friction an
  // oscillation must exceed ~4 f_c / (pi (K T/2 - b_total) w) ~ 1.7 mm before
  // the wall's net negative damping beats the friction (Abbott & Okamura
  // 2005 describe this friction margin), and tremor moves the tip by ~0.03
  // mm. So no buzz and no energy from the port; one tick of delay (above)
  // is enough to make it buzz.
  const WallExperimentParams p = touch_wall(800.0, 0, false);
  EXPECT_FALSE(check_wall(p.touch.limits, 800.0, 0.0).passive);
  const WallExperimentResult r = run_wall_experiment(p);
  EXPECT_FALSE(r.sustained_oscillation);
  EXPECT_LT(r.window_port_energy_generated_J, 3e-5);  // measured +0.13 uJ
}

TEST_F(ZWidthTest, TheDetectorSeparatesTheTremorResponseFromABuzz) {
  // On a stable wall the tip follows the tremor; that forced motion is
  // removed before judging oscillation, so it cannot be mistaken for a buzz.
  WallExperimentParams p = touch_wall(400.0, 0, false);
  p.tremor.rms_m = 0.3e-3;
  const WallExperimentResult r = run_wall_experiment(p);
  EXPECT_FALSE(r.sustained_oscillation);
  EXPECT_GT(r.tremor_response_rms_m, 10.0 * r.oscillation_rms_m)
      << "tremor " << r.tremor_response_rms_m << " m, residual " << r.oscillation_rms_m << " m";
}

TEST_F(ZWidthTest, WithOneTickOfDelayPassivityControlHoldsWithinItsDampingBound) {
  // With T_d = T the controller can absorb what the wall generates only while
  // K (T/2 + T_d) - b stays below its damping bound (4 N*s/m):
  // K < (4 + 0.75) / 1.5 ms ~ 3200 N/m. Tested to 2400 N/m; beyond, the bound
  // is the limit (measured at 3200: force clamped, +0.15 mJ from the port).
  for (double K : {400.0, 1600.0, 2400.0}) {
    SCOPED_TRACE(::testing::Message() << "K = " << K);
    const WallExperimentResult r = run_wall_experiment(touch_wall(K, 1, true));
    EXPECT_FALSE(r.sustained_oscillation) << "RMS " << r.oscillation_rms_m << " m";
    EXPECT_LT(r.net_energy_generated_J, 1e-4);
    EXPECT_LT(r.port_energy_generated_J, 0.0);
  }
}

}  // namespace
}  // namespace heritage::engine::haptics
