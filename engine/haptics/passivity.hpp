// PassivityController: a time-domain passivity observer and controller
// (Hannaford & Ryu, IEEE T-RO 18(1), 2002) on the device port. The observer
// integrates the energy the user has put into the virtual environment,
// E_k = E_(k-1) - F_(k-1) . (x_k - x_(k-1)), from the force actually sent
// over the last period and the displacement it acted through. While E < 0
// the environment has been generating energy, and the controller adds a
// damping force -alpha v with alpha = -E / (max(|v|^2, v2_floor) T), bounded
// by max_damping. It cannot make an active model "correct"; it only stops it
// from pumping energy into the hand. No allocation, locks or throws.
// With a transport delay of d ticks the sample at tick k shows where the tip
// was d ticks earlier, so the observer pairs each displacement with the force
// that was acting through it, F_(k-1-d): its energy is d ticks late but is
// the port's true energy, not a mix of forces and unrelated motion.
#pragma once

#include <array>
#include <cstdint>

#include <glm/vec3.hpp>

#include "engine/device_io.hpp"
#include "engine/haptics/device_limits.hpp"

namespace heritage::engine::haptics {

struct PassivityParams {
  bool enabled = true;                // false: observe only (the energy is still reported)
  double max_damping_Ns_per_m = 4.0;  // [N*s/m] bound on alpha (the Touch's nominal max damping)
  double v2_floor_m2_per_s2 = 1e-6;   // [m^2/s^2] floor on |v|^2 in alpha's denominator
  double servo_period_s = 1e-3;       // [s] T
  int transport_delay_ticks = 0;      // samples are this many ticks old (0..kMaxDelayTicks)

  static constexpr int kMaxDelayTicks = 7;

  static PassivityParams for_device(const DeviceLimits& limits, bool enabled);
};

struct PassivityState {
  double energy_J = 0.0;           // [J] observed energy absorbed by the environment (>= 0 is passive)
  double min_energy_J = 0.0;       // [J] the most negative E seen
  double alpha_Ns_per_m = 0.0;     // [N*s/m] damping added this tick
  double max_alpha_Ns_per_m = 0.0;
  std::uint64_t active_ticks = 0;  // ticks where the controller added damping
  std::uint64_t saturated_ticks = 0;  // ticks where alpha hit its bound
};

class PassivityController {
 public:
  explicit PassivityController(const PassivityParams& params);

  // The environment's force for this sample in, the (possibly damped) force out.
  engine::ForceCommand apply(const engine::DeviceSample& sample, const engine::ForceCommand& environment) noexcept;
  // What was finally sent to the device this tick (after Safety): the observer's input.
  void sent(const engine::ForceCommand& sent) noexcept {
    sent_N_[sent_count_ % sent_N_.size()] = sent.force_N;
    ++sent_count_;
  }

  const PassivityState& state() const noexcept { return state_; }

 private:
  PassivityParams params_;
  PassivityState state_;
  std::array<glm::dvec3, PassivityParams::kMaxDelayTicks + 1> sent_N_{};  // ring of the forces sent
  std::uint64_t sent_count_ = 0;
  glm::dvec3 last_position_m_{0.0};
  bool have_last_ = false;
};

}  // namespace heritage::engine::haptics
