// Safety: the last stage between any force model and the motors, applied
// after every step on the servo thread. It guarantees that what reaches the
// device is finite, within the device's peak force, free of kicks, and
// engaged gently. Stages, in order:
//   0. the watchdog: zero force when samples go stale or ticks stop arriving;
//   1. the NaN/Inf guard;
//   2. the velocity limit;
//   3. the workspace limit;
//   4. the force-magnitude clamp to the device's peak;
//   5. the start-up rule: engage only after the command stayed small for more
//      than N cycles, then ramp in (CHAI3D cGenericTool: 3 cycles, 2 s);
//   6. the force-rate (impulse) limit, HD_SOFTWARE_FORCE_IMPULSE_LIMIT's job.
// The impulse limit runs after the ramp (not before it) so that the bound
// |F_k - F_(k-1)| <= rate * T holds exactly on the wire. A trip of stages 0-3
// moves the device to the safe state (zero force, which is always allowed)
// and re-arms the start-up rule. Nothing here allocates, locks, logs or
// throws; every intervention is counted in SafetyCounters instead.
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

#include "engine/device_io.hpp"
#include "engine/haptics/device_limits.hpp"

namespace heritage::engine::haptics {

struct SafetyParams {
  double peak_force_N = 3.3;             // [N] clamp
  double max_velocity_m_per_s = 1.0;     // [m/s] above this the force is zeroed
  double workspace_radius_m = 0.075;     // [m] outside this sphere the force is zeroed
  glm::dvec3 workspace_center_m{0.0};    // [m]
  double max_force_rate_N_per_s = 1000.0;  // [N/s] impulse limit: 1 N per 1 ms tick
  double engage_threshold_N = 0.1;       // [N] "small" for the start-up rule
  int engage_cycles = 3;                 // engage after more than this many small cycles
  double ramp_s = 2.0;                   // [s] ramp-in duration once engaged (0: none)
  double watchdog_timeout_s = 1.5e-3;    // [s] stale samples or tick gaps beyond this zero the force
  double servo_period_s = 1e-3;          // [s] T, for the per-tick impulse budget

  static SafetyParams for_device(const DeviceLimits& limits);
};

// How often each stage intervened (ticks). The haptic thread's counted warnings.
struct SafetyCounters {
  std::uint64_t watchdog_stale_sample = 0;
  std::uint64_t watchdog_tick_gap = 0;
  std::uint64_t nonfinite = 0;
  std::uint64_t velocity_limit = 0;
  std::uint64_t workspace_limit = 0;
  std::uint64_t force_clamp = 0;
  std::uint64_t startup_hold = 0;   // ticks held at zero waiting to engage
  std::uint64_t ramp = 0;           // ticks scaled by the ramp-in
  std::uint64_t impulse_limit = 0;
  std::uint64_t safe_state_entries = 0;  // times a trip zeroed the force and re-armed start-up
};

class Safety {
 public:
  explicit Safety(const SafetyParams& params);

  // now_s: the servo clock (monotonic, or virtual in simulated time).
  engine::ForceCommand apply(const engine::DeviceSample& sample, const engine::ForceCommand& command,
                             double now_s) noexcept;

  const SafetyCounters& counters() const noexcept { return counters_; }
  const SafetyParams& params() const noexcept { return params_; }
  bool engaged() const noexcept { return engaged_; }
  // Re-arms the start-up rule (e.g. when a trial starts).
  void rearm() noexcept;

 private:
  engine::ForceCommand safe_state() noexcept;

  SafetyParams params_;
  SafetyCounters counters_;
  glm::dvec3 last_output_N_{0.0};
  glm::dvec3 last_position_m_{0.0};
  double last_now_s_ = 0.0;
  double last_fresh_s_ = 0.0;      // servo time of the last sample that was new
  std::uint64_t last_sample_tick_ = 0;
  double last_sample_time_s_ = 0.0;
  bool have_last_ = false;
  bool engaged_ = false;
  int small_cycles_ = 0;
  double engaged_at_s_ = 0.0;
};

}  // namespace heritage::engine::haptics
