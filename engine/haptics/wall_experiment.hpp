// The simulated virtual-wall experiment behind `heritage haptics wall` and the
// Z-width tests: a simulated hand presses the SimulatedTouch into a wall
// (the plane z = 0, solid below) rendered by the penalty law of the seed's
// Eq. (3), F = K d - B v_z for penetration d > 0, through the full servo body
// (passivity control, Safety) under the virtual clock. It reports what a
// person would feel: peak force, deepest penetration, the net energy the
// wall generated, whether it buzzed, and each safety intervention.
#pragma once

#include <cstdint>

#include "engine/haptics/passivity.hpp"
#include "engine/haptics/safety.hpp"
#include "engine/haptics/simulated_touch.hpp"

namespace heritage::engine::haptics {

struct WallExperimentParams {
  double stiffness_N_per_m = 400.0;  // K
  double damping_Ns_per_m = 0.0;     // B (virtual)
  bool passivity = false;
  double press_seconds = 2.0;        // [s] from first approach to the start of the withdrawal
  double approach_from_m = 0.02;     // [m] hand target height before and after the press
  double press_to_m = -0.01;         // [m] hand target depth while pressing
  double approach_seconds = 0.3;     // [s] ramp of the hand target in and out
  bool startup_ramp = true;          // run Safety's start-up rule (adds its 2 s before the press)
  SimulatedTouchParams touch{};
};

struct WallExperimentResult {
  double peak_force_N = 0.0;          // [N] largest |force| sent
  double max_penetration_m = 0.0;     // [m] deepest true penetration
  // [J] work the motor did on the tip over the run plus the spring energy
  // still stored at the end: > 0 means the wall generated energy.
  double net_energy_generated_J = 0.0;
  bool sustained_oscillation = false;
  double oscillation_rms_m = 0.0;     // [m] RMS of the tip's deviation in the last half of the hold
  double oscillation_growth_per_s = 0.0;  // [1/s] fitted growth rate of that deviation (< 0: decaying)
  // [J] energy the wall generated during that window (motor work plus the
  // change of the spring's stored energy): what feeds a sustained oscillation.
  double window_energy_generated_J = 0.0;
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
