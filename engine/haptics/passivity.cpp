#include "engine/haptics/passivity.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "common/check.hpp"

namespace heritage::engine::haptics {

PassivityParams PassivityParams::for_device(const DeviceLimits& limits, bool enabled) {
  PassivityParams p;
  p.enabled = enabled;
  p.max_damping_Ns_per_m = limits.nominal_max_damping_Ns_per_m;
  p.servo_period_s = limits.servo_period_s;
  const long ticks = std::lround(limits.transport_delay_s / limits.servo_period_s);
  p.transport_delay_ticks = static_cast<int>(std::clamp(ticks, 0L, static_cast<long>(PassivityParams::kMaxDelayTicks)));
  return p;
}

PassivityController::PassivityController(const PassivityParams& params) : params_(params) {
  CHECK_GT(params_.servo_period_s, 0.0);
  CHECK_GE(params_.max_damping_Ns_per_m, 0.0);
  CHECK_GT(params_.v2_floor_m2_per_s2, 0.0);
  CHECK_GE(params_.transport_delay_ticks, 0);
  CHECK_LE(params_.transport_delay_ticks, PassivityParams::kMaxDelayTicks);
}

engine::ForceCommand PassivityController::apply(const engine::DeviceSample& sample,
                                                const engine::ForceCommand& environment) noexcept {
  const glm::dvec3 x = sample.position_m;
  const bool usable = std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z);
  if (!usable) return environment;  // Safety zeroes this tick; the observer skips it
  if (have_last_) {
    // The force that acted through this displacement: sent 1 + d ticks ago.
    const auto back = static_cast<std::uint64_t>(1 + params_.transport_delay_ticks);
    const glm::dvec3 acting_N = sent_count_ >= back ? sent_N_[(sent_count_ - back) % sent_N_.size()] : glm::dvec3(0.0);
    state_.energy_J -= glm::dot(acting_N, x - last_position_m_);
    state_.min_energy_J = std::min(state_.min_energy_J, state_.energy_J);
  }
  last_position_m_ = x;
  have_last_ = true;
  state_.alpha_Ns_per_m = 0.0;
  if (!params_.enabled || !(state_.energy_J < 0.0)) return environment;

  const glm::dvec3 v = sample.velocity_m_per_s;
  const double v2 = glm::dot(v, v);
  if (!std::isfinite(v2)) return environment;
  double alpha = -state_.energy_J / (std::max(v2, params_.v2_floor_m2_per_s2) * params_.servo_period_s);
  if (alpha >= params_.max_damping_Ns_per_m) {
    alpha = params_.max_damping_Ns_per_m;
    ++state_.saturated_ticks;
  }
  state_.alpha_Ns_per_m = alpha;
  state_.max_alpha_Ns_per_m = std::max(state_.max_alpha_Ns_per_m, alpha);
  ++state_.active_ticks;
  return engine::ForceCommand{environment.force_N - alpha * v};
}

}  // namespace heritage::engine::haptics
