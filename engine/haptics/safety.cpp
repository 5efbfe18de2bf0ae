#include "engine/haptics/safety.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "common/check.hpp"

namespace heritage::engine::haptics {

namespace {
bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

SafetyParams SafetyParams::for_device(const DeviceLimits& limits) {
  SafetyParams p;
  p.peak_force_N = limits.peak_force_N;
  p.max_velocity_m_per_s = limits.max_velocity_m_per_s;
  p.workspace_radius_m = limits.workspace_radius_m;
  p.servo_period_s = limits.servo_period_s;
  p.watchdog_timeout_s = 1.5 * limits.servo_period_s;
  return p;
}

Safety::Safety(const SafetyParams& params) : params_(params) {
  CHECK_GT(params_.peak_force_N, 0.0);
  CHECK_GT(params_.servo_period_s, 0.0);
  CHECK_GT(params_.max_force_rate_N_per_s, 0.0);
  CHECK_GE(params_.ramp_s, 0.0);
  CHECK_GT(params_.watchdog_timeout_s, 0.0);
}

void Safety::rearm() noexcept {
  engaged_ = false;
  small_cycles_ = 0;
}

engine::ForceCommand Safety::safe_state() noexcept {
  if (engaged_ || last_output_N_ != glm::dvec3(0.0)) ++counters_.safe_state_entries;
  last_output_N_ = glm::dvec3(0.0);
  rearm();
  return engine::ForceCommand{};
}

engine::ForceCommand Safety::apply(const engine::DeviceSample& sample, const engine::ForceCommand& command,
                                   double now_s) noexcept {
  const bool first = !have_last_;
  const double dt_s = first ? params_.servo_period_s : now_s - last_now_s_;
  const bool fresh = first || sample.tick != last_sample_tick_ || sample.time_s != last_sample_time_s_;
  if (fresh) last_fresh_s_ = now_s;
  const glm::dvec3 previous_position_m = last_position_m_;
  const bool position_ok = finite(sample.position_m);
  have_last_ = true;
  last_now_s_ = now_s;
  last_sample_tick_ = sample.tick;
  last_sample_time_s_ = sample.time_s;
  if (position_ok) last_position_m_ = sample.position_m;

  // 0. Watchdog.
  if (!first && dt_s > params_.watchdog_timeout_s) {
    ++counters_.watchdog_tick_gap;
    return safe_state();
  }
  if (now_s - last_fresh_s_ > params_.watchdog_timeout_s) {
    ++counters_.watchdog_stale_sample;
    return safe_state();
  }
  // 1. NaN/Inf guard, on the command and on the sample it came from.
  if (!finite(command.force_N) || !position_ok || !finite(sample.velocity_m_per_s) || !std::isfinite(now_s)) {
    ++counters_.nonfinite;
    return safe_state();
  }
  // The limits compare squared magnitudes: a square root is paid only for
  // the direction of a force that is actually clamped.
  // 2. Velocity: the device's estimate, or the jump since the last sample
  // (a teleport), whichever is larger.
  const double max_speed2 = params_.max_velocity_m_per_s * params_.max_velocity_m_per_s;
  bool too_fast = glm::dot(sample.velocity_m_per_s, sample.velocity_m_per_s) > max_speed2;
  if (!too_fast && !first && fresh && dt_s > 0.0) {
    const glm::dvec3 jump_m = sample.position_m - previous_position_m;
    const double reach_m = params_.max_velocity_m_per_s * dt_s;
    too_fast = glm::dot(jump_m, jump_m) > reach_m * reach_m;
  }
  if (too_fast) {
    ++counters_.velocity_limit;
    return safe_state();
  }
  // 3. Workspace.
  const glm::dvec3 from_center_m = sample.position_m - params_.workspace_center_m;
  if (glm::dot(from_center_m, from_center_m) > params_.workspace_radius_m * params_.workspace_radius_m) {
    ++counters_.workspace_limit;
    return safe_state();
  }
  // 4. Magnitude clamp, keeping the direction.
  glm::dvec3 target_N = command.force_N;
  const double magnitude2_N2 = glm::dot(target_N, target_N);
  if (magnitude2_N2 > params_.peak_force_N * params_.peak_force_N) {
    ++counters_.force_clamp;
    target_N *= params_.peak_force_N / std::sqrt(magnitude2_N2);
  }
  // 5. Start-up rule.
  if (!engaged_) {
    small_cycles_ = glm::dot(target_N, target_N) < params_.engage_threshold_N * params_.engage_threshold_N ? small_cycles_ + 1 : 0;
    if (small_cycles_ > params_.engage_cycles) {
      engaged_ = true;
      engaged_at_s_ = now_s;
    } else {
      ++counters_.startup_hold;
      last_output_N_ = glm::dvec3(0.0);
      return engine::ForceCommand{};
    }
  }
  if (params_.ramp_s > 0.0 && now_s - engaged_at_s_ < params_.ramp_s) {
    ++counters_.ramp;
    target_N *= std::max(0.0, (now_s - engaged_at_s_) / params_.ramp_s);
  }
  // 6. Impulse limit against what was actually sent last tick.
  const glm::dvec3 delta_N = target_N - last_output_N_;
  const double delta2_N2 = glm::dot(delta_N, delta_N);
  const double budget_N = params_.max_force_rate_N_per_s * params_.servo_period_s;
  if (delta2_N2 > budget_N * budget_N) {
    ++counters_.impulse_limit;
    target_N = last_output_N_ + delta_N * (budget_N / std::sqrt(delta2_N2));
  }
  last_output_N_ = target_N;
  return engine::ForceCommand{target_N};
}

}  // namespace heritage::engine::haptics
