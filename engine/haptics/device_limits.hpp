// A haptic device's published limits, and the check of a virtual wall's
// stiffness and damping against them. This is the one place that decides
// whether a protocol's K and B can be rendered without the device buzzing;
// the protocol loader and `heritage devices` both use it. It is not the
// run-time safety layer (engine/haptics/safety.hpp), which enforces limits
// tick by tick.
#pragma once

#include <string>
#include <string_view>

namespace heritage::engine::haptics {

struct DeviceLimits {
  std::string_view name;
  double peak_force_N;                 // [N] motor saturation
  double continuous_force_N;           // [N] thermally sustainable
  double nominal_max_stiffness_N_per_m;  // [N/m] vendor's stock stiffness limit
  double nominal_max_damping_Ns_per_m;   // [N*s/m]
  double workspace_radius_m;           // [m] reachable sphere around the home position
  double max_velocity_m_per_s;         // [m/s] software velocity limit
  double device_damping_Ns_per_m;      // [N*s/m] physical viscous damping b of the mechanism
  double servo_period_s;               // [s] T of the force loop
  // [s] delay between sampling the position and the force taking effect,
  // beyond the zero-order hold. 0 is Colgate's model (sample, compute, hold).
  double transport_delay_s = 0.0;
};

// The stiffness beyond which the Touch "will likely buzz": the nominal max
// stiffness one OpenHaptics query reported (0.5 N/mm, FACTS.md; weak source).
inline constexpr double kTouchBuzzStiffness_N_per_m = 500.0;

// The 3D Systems Touch. Force limits from FACTS.md (3.3 N peak, 0.88 N
// continuous); stock stiffness, damping and workspace from CHAI3D's
// CPhantomDevices (400 N/m, 4.0 N*s/m, 0.075 m).
//
// The mechanism's own damping b is not published, so it is calibrated, not
// measured: b is the value at which the passivity condition
// b > K (T/2 + T_d) puts the boundary at the vendor's buzz stiffness
// (500 N/m), for the transport delay T_d assumed. CHAI3D's stock 400 N/m is
// then passive with a 25 % margin for any T_d, and the seed's 800 N/m is not.
// Calibrating b for T_d = 0 and then simulating a delay (as an earlier
// version did, with b = 0.2 N*s/m putting 400 N/m exactly on the T_d = 0
// boundary) contradicts the very datum b came from: one tick of delay then
// made the plant buzz at 175 N/m. Whoever assumes a delay must use the b
// calibrated for it; SimulatedTouchParams::with_transport_delay() does.
//
// T_d defaults to 0 here, for the real device's check: FACTS.md gives no
// figure for the Touch's USB / OpenHaptics latency, and the HD servo frame
// reads the newest position (hdBeginFrame) and sends the force computed from
// it (hdEndFrame) within the same 1 ms tick, which is Colgate's
// sample-compute-hold model. The simulated Touch assumes one sample of delay
// (kSimulatedTouchLimits); either way the stock 400 N/m passes and 800 N/m
// does not, because b is calibrated for the delay assumed.
inline constexpr DeviceLimits touch_limits(double transport_delay_s = 0.0) {
  constexpr double T = 1e-3;
  return DeviceLimits{"3D Systems Touch", 3.3,   0.88, 400.0, 4.0, 0.075, 1.0,
                      kTouchBuzzStiffness_N_per_m * (T / 2.0 + transport_delay_s), T, transport_delay_s};
}

struct WallCheck {
  double stiffness_N_per_m = 0;        // K being checked
  double damping_Ns_per_m = 0;         // B being checked (virtual)
  double required_damping_Ns_per_m = 0;  // K (T / 2 + T_d) + |B|
  double max_passive_stiffness_N_per_m = 0;  // the largest K that is passive with this B
  bool passive = false;                // b_device > K (T / 2 + T_d) + |B|
  bool within_nominal_stiffness = false;
  bool within_nominal_damping = false;
  bool ok() const { return passive && within_nominal_stiffness && within_nominal_damping; }
  std::string explanation;             // one sentence saying why, for the user
};

// Colgate & Brown's sampled-wall passivity condition, b > K T / 2 + |B|, with
// a transport delay T_d adding K T_d to the right-hand side (Diolaiti et al.,
// IEEE T-RO 22(2), 2006), and the vendor limits.
//
// Passivity is a guarantee for every passive hand, so it is sufficient for
// stability, not necessary. The condition is exact as a passivity boundary
// for either sign of B: per frequency it reads b > K T / 2 - B cos(w T)
// (Colgate & Schenkel 1997), whose worst case is w -> 0 for B < 0 and the
// Nyquist frequency for B > 0. A hand-held wall rings far below Nyquist
// (15-60 Hz), so its oscillation boundary is b + B > K T / 2: for B <= 0 the
// same line, for B > 0 above it (positive virtual damping stabilises the
// ringing even though it makes the port active near Nyquist). This check is
// the conservative, hand-independent one; tests/engine/haptics/zwidth_test.cpp
// measures both boundaries.
WallCheck check_wall(const DeviceLimits& device, double stiffness_N_per_m, double damping_Ns_per_m);

}  // namespace heritage::engine::haptics
