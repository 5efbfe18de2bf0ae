// The simulated virtual-wall experiment behind `heritage haptics wall` and the
// Z-width tests: a simulated hand presses the SimulatedTouch into a wall
// (the plane z = 0, solid below) rendered by the penalty law of the seed's
// Eq. (3), F = K d - B v_z for penetration d > 0, through the full servo body
// (passivity control, Safety) under the virtual clock. The hand trembles
// (physiological tremor, 8-12 Hz), as every real hand does: that small
// persistent excitation is what lets an unstable wall show itself instead of
// hiding below the plant's friction. It reports what a person would feel:
// peak force, deepest penetration, the net energy the wall generated,
// whether it buzzed, and each safety intervention.
#pragma once

#include <cstdint>

#include "engine/haptics/passivity.hpp"
#include "engine/haptics/safety.hpp"
#include "engine/haptics/simulated_touch.hpp"

namespace heritage::engine::haptics {

// The wall as the servo step computes it: F_z = K d - B v_z for penetration
// d = -z > 0, never pulling; v_z is the device's velocity estimate.
struct PenaltyWall {
  double stiffness_N_per_m = 0.0;
  double damping_Ns_per_m = 0.0;
  engine::ForceCommand operator()(const engine::DeviceSample& sample, double dt_s) const noexcept;
};

// Physiological tremor of the hand holding the stylus, added to the hand
// target along the wall normal (the axis that couples to the wall) as one
// sinusoid in the physiological 8-12 Hz band. 0.1 mm RMS is of the order
// Elble & Koller (Tremor, 1990) give at the fingertip, and the value the
// simulated participants use (study/participants/motor_model.hpp).
struct HandTremor {
  double rms_m = 0.1e-3;       // [m] RMS displacement of the hand target; 0 turns tremor off
  double frequency_Hz = 9.5;   // [Hz]
  double phase_rad = 0.0;
  bool on() const { return rms_m > 0.0; }
};

struct WallExperimentParams {
  double stiffness_N_per_m = 400.0;  // K
  double damping_Ns_per_m = 0.0;     // B (virtual)
  bool passivity = false;
  double press_seconds = 2.0;        // [s] from first approach to the start of the withdrawal
  double approach_from_m = 0.02;     // [m] hand target height before and after the press
  double press_to_m = -0.01;         // [m] hand target depth while pressing
  double approach_seconds = 0.3;     // [s] ramp of the hand target in and out
  bool startup_ramp = true;          // run Safety's start-up rule (adds its 2 s before the press)
  HandTremor tremor{};
  SimulatedTouchParams touch{};
};

struct WallExperimentResult {
  double peak_force_N = 0.0;          // [N] largest |force| sent
  double max_penetration_m = 0.0;     // [m] deepest true penetration
  // [J] work the motor did on the tip over the run plus the spring energy
  // still stored at the end: > 0 means the wall generated energy.
  double net_energy_generated_J = 0.0;
  // [J] the same less what the mechanism's viscous damping b dissipated: the
  // energy the device port (wall + mechanism) gave the hand, which passivity
  // bounds by 0. The wall alone is always slightly active when sampled (by
  // about K T / 2 per unit v^2), so under a persistent input such as tremor
  // net_energy_generated_J grows even on a passive port; this one does not.
  double port_energy_generated_J = 0.0;
  bool sustained_oscillation = false;
  // [m] RMS of the tip's own oscillation in the last half of the hold: its
  // deviation from the slow press, less the motion locked to the tremor
  // (the forced response at the tremor frequency and its first harmonics).
  double oscillation_rms_m = 0.0;
  double tremor_response_rms_m = 0.0;  // [m] RMS of the removed tremor-locked motion
  double oscillation_growth_per_s = 0.0;  // [1/s] fitted growth rate of that deviation (< 0: decaying)
  // [J] energy the wall generated during that window (motor work plus the
  // change of the spring's stored energy): what feeds a sustained oscillation.
  double window_energy_generated_J = 0.0;
  // [J] the same for the port (less the mechanism's damping loss in the
  // window): > 0 means the device fed the oscillation in that window.
  double window_port_energy_generated_J = 0.0;
  SafetyCounters safety{};
  PassivityState passivity{};
  std::uint64_t ticks = 0;
  double simulated_seconds = 0.0;
};

WallExperimentResult run_wall_experiment(const WallExperimentParams& params);

// Whether a recorded oscillation is sustained: its RMS deviation exceeds a few
// encoder counts and its envelope is not dying out (decaying slower than
// 0.3 /s), or it still exceeds 1 mm RMS a second after contact, which any
// hand feels as a buzz. Exposed for the tests.
bool is_sustained_oscillation(double rms_m, double growth_per_s, double encoder_resolution_m);

}  // namespace heritage::engine::haptics
