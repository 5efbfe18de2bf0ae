#include "engine/haptics/simulated_touch.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "common/check.hpp"
#include "engine/haptics/quantize.hpp"
#include "engine/haptics/touch_substeps.hpp"

namespace heritage::engine::haptics {

namespace {

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The motor's force limit given its heat state: the full peak while cool,
// derated linearly to the continuous force as the low-passed F^2 rises from
// half to all of continuous^2. In steady state the RMS force therefore
// settles at the continuous rating.
double thermal_force_limit_N(const DeviceLimits& limits, double heat_N2) {
  const double c2 = limits.continuous_force_N * limits.continuous_force_N;
  const double start = 0.5 * c2;
  if (heat_N2 <= start) return limits.peak_force_N;
  const double u = std::min(1.0, (heat_N2 - start) / (c2 - start));
  return limits.peak_force_N + (limits.continuous_force_N - limits.peak_force_N) * u;
}

}  // namespace

SimulatedTouchParams SimulatedTouchParams::with_transport_delay(int ticks) {
  SimulatedTouchParams p;
  p.limits = touch_limits(static_cast<double>(ticks) * p.limits.servo_period_s);
  p.damping_Ns_per_m = p.limits.device_damping_Ns_per_m;
  p.transport_delay_ticks = ticks;
  return p;
}

SimulatedTouch::SimulatedTouch(const SimulatedTouchParams& params)
    : params_(params), thermal_decay_(std::exp(-params.limits.servo_period_s / params.thermal_time_constant_s)) {
  CHECK_GT(params_.mass_kg, 0.0);
  CHECK_GE(params_.substeps, 1);
  CHECK_GE(params_.transport_delay_ticks, 0);
  CHECK_LE(params_.transport_delay_ticks, kMaxDelay);
  CHECK_GT(params_.limits.servo_period_s, 0.0);
  per_period_ = 1.0 / params_.limits.servo_period_s;
  per_count_ = params_.encoder_resolution_m > 0.0 ? 1.0 / params_.encoder_resolution_m : 0.0;
  const double h = params_.limits.servo_period_s / params_.substeps;
  const double h_per_m = h / params_.mass_kg;
  for (int gripping = 0; gripping < 2; ++gripping) {
    const double k = gripping ? params_.hand.stiffness_N_per_m : 0.0;
    const double c = gripping ? params_.hand.damping_Ns_per_m : 0.0;
    plans_[gripping] = SubstepPlan::build({params_.substeps, h, k * h_per_m, (params_.damping_Ns_per_m + c) * h_per_m,
                                           params_.coulomb_friction_N * h_per_m});
  }
  state_.position_m = params_.home_position_m;
  state_.force_limit_N = params_.limits.peak_force_N;
  hand_target_m_ = params_.home_position_m;
  history_[0] = measure();
  history_count_ = 1;
}

SimulatedTouch::Measurement SimulatedTouch::measure() const noexcept {
  const double r = params_.encoder_resolution_m;
  Measurement m;
  if (r > 0.0) {
    // Counts by the reciprocal, as the mouse's steps (MouseMapping).
    m.position_m = {round_half_away(state_.position_m.x * per_count_) * r,
                    round_half_away(state_.position_m.y * per_count_) * r,
                    round_half_away(state_.position_m.z * per_count_) * r};
  } else {
    m.position_m = state_.position_m;
  }
  m.time_s = state_.time_s;
  m.tick = state_.tick;
  return m;
}

engine::DeviceSample SimulatedTouch::begin_tick() noexcept {
  const std::uint64_t delay = static_cast<std::uint64_t>(params_.transport_delay_ticks);
  const std::uint64_t newest = history_count_ - 1;
  const std::uint64_t index = newest >= delay ? newest - delay : 0;
  const Measurement& m = history_[index % history_.size()];
  engine::DeviceSample s;
  s.position_m = m.position_m;
  // Backward difference of the reported (quantized, delayed) positions, as a
  // device driver estimates velocity from its encoders.
  if (have_last_reported_) s.velocity_m_per_s = (m.position_m - last_reported_position_m_) * per_period_;
  last_reported_position_m_ = m.position_m;
  have_last_reported_ = true;
  s.buttons = buttons_;
  s.time_s = state_.time_s;
  s.tick = state_.tick;
  return s;
}

void SimulatedTouch::end_tick(const engine::ForceCommand& command) noexcept {
  const double T = params_.limits.servo_period_s;
  const DeviceLimits& lim = params_.limits;

  // Motor: the amplifier ignores a non-finite command (Safety never sends one).
  glm::dvec3 force_N = finite(command.force_N) ? command.force_N : glm::dvec3(0.0);
  const double limit_N = thermal_force_limit_N(lim, state_.motor_heat_N2);
  const double magnitude_N = glm::length(force_N);
  if (magnitude_N > limit_N) force_N *= limit_N / magnitude_N;
  state_.applied_force_N = force_N;
  state_.force_limit_N = limit_N;

  // The substeps, axis by axis (touch_substeps.hpp): every force pre-scaled
  // by h/m, the hand's pull toward its target taken at each mid-substep (the
  // target moves linearly, so that term does too).
  const SubstepPlan& plan = plans_[params_.hand.gripping ? 1 : 0];
  const double h = plan.coefficients().h_s;
  const double h_per_m = h / params_.mass_kg;  // [s/kg] velocity change per newton over a substep
  const double k = params_.hand.gripping ? params_.hand.stiffness_N_per_m : 0.0;
  const double c = params_.hand.gripping ? params_.hand.damping_Ns_per_m : 0.0;
  const glm::dvec3 a0 =
      (force_N + c * hand_target_velocity_m_per_s_ + k * (hand_target_m_ + hand_target_velocity_m_per_s_ * (0.5 * h))) *
      h_per_m;
  const glm::dvec3 a_step = (k * h * h_per_m) * hand_target_velocity_m_per_s_;
  const glm::dvec3 x0 = state_.position_m;
  glm::dvec3 x, v;
  double v2_sum = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const SubstepPlan::Axis r = plan.advance(x0[axis], state_.velocity_m_per_s[axis], a0[axis], a_step[axis]);
    x[axis] = r.x_m;
    v[axis] = r.v_m_per_s;
    v2_sum += r.v2_sum;
  }
  // The motor's work over the period: F is held, so it is F . (x_end - x_start).
  state_.motor_work_J += glm::dot(force_N, x - x0);
  state_.damping_loss_J += params_.damping_Ns_per_m * v2_sum * h;
  state_.position_m = x;
  state_.velocity_m_per_s = v;

  const double f2 = glm::dot(force_N, force_N);
  state_.motor_heat_N2 = f2 + (state_.motor_heat_N2 - f2) * thermal_decay_;
  hand_target_m_ += hand_target_velocity_m_per_s_ * T;
  state_.time_s += T;
  ++state_.tick;
  history_[history_count_ % history_.size()] = measure();
  ++history_count_;
}

}  // namespace heritage::engine::haptics
