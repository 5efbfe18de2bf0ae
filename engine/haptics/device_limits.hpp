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
  double nominal_max_stiffness_N_per_m;  // [N/m] vendor's "beyond this it buzzes"
  double nominal_max_damping_Ns_per_m;   // [N*s/m]
  double workspace_radius_m;           // [m] reachable sphere around the home position
  double max_velocity_m_per_s;         // [m/s] software velocity limit
  double device_damping_Ns_per_m;      // [N*s/m] physical viscous damping b of the mechanism
  double servo_period_s;               // [s] T of the force loop
  // [s] delay between sampling the position and the force taking effect,
  // beyond the zero-order hold. 0 is Colgate's model (sample, compute, hold).
  double transport_delay_s = 0.0;
};

// The 3D Systems Touch. Force limits from FACTS.md (3.3 N peak, 0.88 N
// continuous); stiffness, damping and workspace from CHAI3D's CPhantomDevices
// (400 N/m, 4.0 N*s/m, 0.075 m). The mechanism's own damping is not published:
// 0.2 N*s/m is the value at which Colgate's condition b > KT/2 reproduces the
// stock 400 N/m limit at T = 1 ms, so it is a calibration, not a measurement.
inline constexpr DeviceLimits touch_limits() {
  return DeviceLimits{"3D Systems Touch", 3.3, 0.88, 400.0, 4.0, 0.075, 1.0, 0.2, 1e-3};
}

struct WallCheck {
  double stiffness_N_per_m = 0;        // K being checked
  double damping_Ns_per_m = 0;         // B being checked (virtual)
  double required_damping_Ns_per_m = 0;  // K (T / 2 + T_d) + |B|
  double max_passive_stiffness_N_per_m = 0;  // the largest K that is passive with this B
  bool passive = false;                // Colgate-Brown: b_device > K T / 2 + |B| (T_d = 0)
  bool within_nominal_stiffness = false;
  bool within_nominal_damping = false;
  bool ok() const { return passive && within_nominal_stiffness && within_nominal_damping; }
  std::string explanation;             // one sentence saying why, for the user
};

// Colgate & Brown's sampled-wall passivity condition, b > K T / 2 + |B|, with
// a transport delay T_d adding K T_d to the right-hand side (Diolaiti et al.,
// IEEE T-RO 22(2), 2006), and the vendor limits.
WallCheck check_wall(const DeviceLimits& device, double stiffness_N_per_m, double damping_Ns_per_m);

}  // namespace heritage::engine::haptics
