#include "engine/haptics/simulated_touch.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "common/check.hpp"

namespace heritage::engine::haptics {

namespace {

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

double quantize(double x_m, double resolution_m) {
  return resolution_m > 0.0 ? std::round(x_m / resolution_m) * resolution_m : x_m;
}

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
  state_.position_m = params_.home_position_m;
  state_.force_limit_N = params_.limits.peak_force_N;
  hand_target_m_ = params_.home_position_m;
  history_[0] = measure();
  history_count_ = 1;
}

SimulatedTouch::Measurement SimulatedTouch::measure() const noexcept {
  const double r = params_.encoder_resolution_m;
  Measurement m;
  m.position_m = {quantize(state_.position_m.x, r), quantize(state_.position_m.y, r), quantize(state_.position_m.z, r)};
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
  if (have_last_reported_) s.velocity_m_per_s = (m.position_m - last_reported_position_m_) / params_.limits.servo_period_s;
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

  const int n = params_.substeps;
  const double h = T / n;
  const double h_per_m = h / params_.mass_kg;  // [s/kg] velocity change per newton over a substep
  const double b = params_.damping_Ns_per_m;
  const double fc = params_.coulomb_friction_N;
  const HandParams& hand = params_.hand;
  glm::dvec3 x = state_.position_m;
  glm::dvec3 v = state_.velocity_m_per_s;
  for (int i = 0; i < n; ++i) {
    const double tau = (i + 0.5) * h;  // mid-substep, for the moving target
    glm::dvec3 other = force_N - b * v;
    if (hand.gripping) {
      const glm::dvec3 target = hand_target_m_ + hand_target_velocity_m_per_s_ * tau;
      other += hand.stiffness_N_per_m * (target - x) + hand.damping_Ns_per_m * (hand_target_velocity_m_per_s_ - v);
    }
    // Coulomb friction per axis: it opposes sliding, holds a stuck axis while
    // the other forces are below it, and never reverses the motion it brakes.
    glm::dvec3 v_new;
    for (int a = 0; a < 3; ++a) {
      if (v[a] == 0.0 && std::fabs(other[a]) <= fc) {
        v_new[a] = 0.0;
        continue;
      }
      const double dir = v[a] != 0.0 ? (v[a] > 0.0 ? 1.0 : -1.0) : (other[a] > 0.0 ? 1.0 : -1.0);
      const double va = v[a] + (other[a] - fc * dir) * h_per_m;
      v_new[a] = (v[a] != 0.0 && va * v[a] < 0.0 && std::fabs(other[a]) <= fc) ? 0.0 : va;
    }
    const glm::dvec3 dx = v_new * h;  // semi-implicit Euler
    state_.motor_work_J += glm::dot(force_N, dx);
    state_.damping_loss_J += b * glm::dot(v_new, v_new) * h;
    x += dx;
    v = v_new;
  }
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
