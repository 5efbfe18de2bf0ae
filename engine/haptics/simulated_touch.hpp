// SimulatedTouch: a plant standing in for the 3D Systems Touch in tests, in
// `heritage haptics wall` and for simulated participants. Per axis, the
// stylus tip is an effective mass with viscous damping and Coulomb friction,
// driven by the motor force (zero-order hold over each servo period,
// saturated at the peak force and derated by a thermal model to the
// continuous force) and by a hand: a spring-damper pulling the tip toward a
// target that the simulated participant moves. The reported sample is
// encoder-quantized and arrives a configurable number of ticks late. It is a
// lumped Cartesian model, not the Touch's arm kinematics. Each servo period
// is `substeps` semi-implicit Euler steps, taken as one tabulated linear map
// while an axis slides one way (touch_substeps.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include <glm/vec3.hpp>

#include "engine/haptics/device.hpp"
#include "engine/haptics/touch_substeps.hpp"

namespace heritage::engine::haptics {

// A light grip: the case a stock stiffness limit must survive. A firm grip
// adds far more damping and stabilises the wall (which is why passivity,
// not stability with one hand, is what the device check guarantees).
struct HandParams {
  double stiffness_N_per_m = 200.0;  // grip stiffness between the hand target and the tip
  double damping_Ns_per_m = 0.05;    // grip damping, in parallel with the spring
  bool gripping = true;              // false: the participant let go (no hand force)
};

// The Touch's one sample of transport delay (the plant): what the
// servo step sees is one servo period old.
inline constexpr int kTouchTransportDelayTicks = 1;
inline constexpr DeviceLimits kSimulatedTouchLimits = touch_limits(kTouchTransportDelayTicks * touch_limits().servo_period_s);

struct SimulatedTouchParams {
  DeviceLimits limits = kSimulatedTouchLimits;
  // The Touch's apparent tip mass is not published; 45 g is typical of the
  // Phantom Omni class (assumption, used only to make the plant realistic).
  double mass_kg = 0.045;
  // [N*s/m] the mechanism's viscous damping b; defaults to the value in limits
  // (calibrated from the vendor's buzz stiffness for the assumed delay, see
  // touch_limits()).
  double damping_Ns_per_m = kSimulatedTouchLimits.device_damping_Ns_per_m;
  double coulomb_friction_N = 0.02;          // [N] dry friction at the tip
  double encoder_resolution_m = 0.055e-3;    // [m] 3D Systems quotes > 450 dpi (~0.055 mm)
  // Samples arrive this many ticks late (0..kMaxDelay): one by default. Use
  // with_transport_delay() to change it, so limits and damping follow.
  int transport_delay_ticks = kTouchTransportDelayTicks;
  int substeps = 8;                          // integration steps per servo period: the accuracy knob
  double thermal_time_constant_s = 20.0;     // [s] first-order motor heating of F^2
  glm::dvec3 home_position_m{0.0};           // [m] where the tip starts
  HandParams hand{};

  // The Touch with `ticks` servo periods of transport delay, its limits and
  // its mechanism damping calibrated for that delay (touch_limits()), so the
  // stock stiffness stays stable whatever delay is assumed.
  static SimulatedTouchParams with_transport_delay(int ticks);
};

// A snapshot of the plant's true (unquantized, undelayed) state, for tests
// and the wall experiment.
struct PlantState {
  glm::dvec3 position_m{0.0};
  glm::dvec3 velocity_m_per_s{0.0};
  glm::dvec3 applied_force_N{0.0};  // [N] motor force actually held this period (after saturation)
  double motor_heat_N2 = 0.0;       // [N^2] low-passed |F|^2: the thermal model's state
  double force_limit_N = 0.0;       // [N] the saturation limit in force this period
  double motor_work_J = 0.0;        // [J] work done by the motor on the tip so far
  double damping_loss_J = 0.0;      // [J] energy dissipated by the mechanism's damping so far
  double time_s = 0.0;              // [s] virtual time
  std::uint64_t tick = 0;
};

class SimulatedTouch final : public Device {
 public:
  static constexpr int kMaxDelay = 7;

  explicit SimulatedTouch(const SimulatedTouchParams& params = {});

  std::string_view name() const noexcept override { return "simulated Touch"; }
  const DeviceLimits& limits() const noexcept override { return params_.limits; }
  engine::DeviceSample begin_tick() noexcept override;
  // Latches the force and advances the plant by one servo period.
  void end_tick(const engine::ForceCommand& command) noexcept override;

  // The simulated participant's controls (call between ticks).
  void set_hand_target(const glm::dvec3& position_m, const glm::dvec3& velocity_m_per_s = glm::dvec3(0.0)) noexcept {
    hand_target_m_ = position_m;
    hand_target_velocity_m_per_s_ = velocity_m_per_s;
  }
  void set_gripping(bool gripping) noexcept { params_.hand.gripping = gripping; }
  void set_buttons(std::uint32_t buttons) noexcept { buttons_ = buttons; }

  const PlantState& plant() const noexcept { return state_; }
  const SimulatedTouchParams& params() const noexcept { return params_; }

 private:
  struct Measurement {
    glm::dvec3 position_m{0.0};
    double time_s = 0.0;
    std::uint64_t tick = 0;
  };
  Measurement measure() const noexcept;

  SimulatedTouchParams params_;
  std::array<SubstepPlan, 2> plans_;  // the substeps' linear map, letting go [0] and gripping [1]
  double per_period_ = 1.0;     // 1 / servo period, for the encoder velocity
  double per_count_ = 0.0;      // [1/m] 1 / encoder resolution (0: no quantization)
  double thermal_decay_ = 1.0;  // exp(-servo period / thermal time constant), once: the tick's exp is constant
  PlantState state_;
  glm::dvec3 hand_target_m_{0.0};
  glm::dvec3 hand_target_velocity_m_per_s_{0.0};
  std::uint32_t buttons_ = 0;
  std::array<Measurement, kMaxDelay + 1> history_{};  // ring of past measurements
  std::uint64_t history_count_ = 0;
  glm::dvec3 last_reported_position_m_{0.0};
  bool have_last_reported_ = false;
};

}  // namespace heritage::engine::haptics
