#include "engine/haptics/wall_experiment.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "common/check.hpp"
#include "engine/haptics/servo_loop.hpp"

namespace heritage::engine::haptics {

namespace {

struct Wall {
  double stiffness_N_per_m;
  double damping_Ns_per_m;
  engine::ForceCommand operator()(const engine::DeviceSample& s, double /*dt_s*/) const noexcept {
    const double depth_m = -s.position_m.z;
    engine::ForceCommand f;
    if (depth_m > 0.0) {
      // Eq. (3): F = k d + b (-v), pushing out of the wall; a wall never pulls.
      f.force_N.z = std::max(0.0, stiffness_N_per_m * depth_m - damping_Ns_per_m * s.velocity_m_per_s.z);
    }
    return f;
  }
};

// Least-squares slope of log(rms) over equal chunks: the envelope's growth rate.
double growth_rate_per_s(const std::vector<double>& deviation_m, double period_s, int chunks) {
  const std::size_t n = deviation_m.size() / static_cast<std::size_t>(chunks);
  if (n < 2) return 0.0;
  double st = 0, sl = 0, stt = 0, stl = 0;
  for (int c = 0; c < chunks; ++c) {
    double ss = 0;
    for (std::size_t i = 0; i < n; ++i) ss += deviation_m[c * n + i] * deviation_m[c * n + i];
    const double rms = std::sqrt(ss / static_cast<double>(n));
    const double t = (c + 0.5) * static_cast<double>(n) * period_s;
    const double l = std::log(std::max(rms, 1e-12));
    st += t;
    sl += l;
    stt += t * t;
    stl += t * l;
  }
  const double k = chunks;
  return (k * stl - st * sl) / (k * stt - st * st);
}

}  // namespace

bool is_sustained_oscillation(double rms_m, double growth_per_s, double encoder_resolution_m) {
  // Below a few encoder counts of RMS the "motion" is quantization noise.
  const double floor_m = std::max(3.0 * encoder_resolution_m, 20e-6);
  return rms_m > floor_m && (growth_per_s > -0.3 || rms_m > 1e-3);
}

WallExperimentResult run_wall_experiment(const WallExperimentParams& p) {
  CHECK_GT(p.press_seconds, 0.0);
  CHECK_GT(p.approach_seconds, 0.0);
  const DeviceLimits& limits = p.touch.limits;
  const double T = limits.servo_period_s;

  SimulatedTouchParams touch_params = p.touch;
  touch_params.home_position_m = glm::dvec3(0.0, 0.0, p.approach_from_m);
  SimulatedTouch touch(touch_params);
  touch.set_hand_target(touch_params.home_position_m);

  SafetyParams safety = SafetyParams::for_device(limits);
  if (!p.startup_ramp) {
    safety.ramp_s = 0.0;
    safety.engage_cycles = 0;
  }
  Wall wall{p.stiffness_N_per_m, p.damping_Ns_per_m};
  ServoCore core(touch, bind_step(wall), safety, PassivityParams::for_device(limits, p.passivity));

  const double lead_s = p.startup_ramp ? safety.ramp_s + 0.1 : 0.05;
  const double press_start_s = lead_s;
  const double hold_start_s = press_start_s + std::min(p.approach_seconds, p.press_seconds);
  const double withdraw_start_s = press_start_s + p.press_seconds;
  const double end_s = withdraw_start_s + p.approach_seconds + 0.2;
  const auto ticks = static_cast<std::uint64_t>(std::ceil(end_s / T));
  // The oscillation window: the last half of the hold.
  const double window_start_s = hold_start_s + 0.5 * (withdraw_start_s - hold_start_s);

  WallExperimentResult r;
  std::vector<double> window_z;
  window_z.reserve(static_cast<std::size_t>((withdraw_start_s - window_start_s) / T) + 2);
  const double z_out = p.approach_from_m, z_in = p.press_to_m;
  const double approach_s = p.approach_seconds;
  double window_work_start_J = 0.0, window_stored_start_J = 0.0, window_work_end_J = 0.0, window_stored_end_J = 0.0;
  bool window_started = false;
  auto stored_J = [&](const PlantState& ps) {
    const double d = std::max(0.0, -ps.position_m.z);
    return 0.5 * p.stiffness_N_per_m * d * d;
  };
  auto hand = [&](std::uint64_t, double now_s) {
    double z = z_out, vz = 0.0;
    if (now_s >= press_start_s && now_s < withdraw_start_s) {
      const double u = std::min(1.0, (now_s - press_start_s) / approach_s);
      z = z_out + (z_in - z_out) * u;
      vz = u < 1.0 ? (z_in - z_out) / approach_s : 0.0;
    } else if (now_s >= withdraw_start_s) {
      const double z_from = z_out + (z_in - z_out) * std::min(1.0, p.press_seconds / approach_s);
      const double u = std::min(1.0, (now_s - withdraw_start_s) / approach_s);
      z = z_from + (z_out - z_from) * u;
      vz = u < 1.0 ? (z_out - z_from) / approach_s : 0.0;
    }
    touch.set_hand_target(glm::dvec3(0.0, 0.0, z), glm::dvec3(0.0, 0.0, vz));
  };
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const double now_s = static_cast<double>(k) * T;
    hand(k, now_s);
    core.tick(now_s);
    const PlantState& plant = touch.plant();
    r.peak_force_N = std::max(r.peak_force_N, glm::length(core.last().sent_force_N));
    r.max_penetration_m = std::max(r.max_penetration_m, -plant.position_m.z);
    if (now_s >= window_start_s && now_s < withdraw_start_s) {
      if (!window_started) {
        window_started = true;
        window_work_start_J = plant.motor_work_J;
        window_stored_start_J = stored_J(plant);
      }
      window_z.push_back(plant.position_m.z);
      window_work_end_J = plant.motor_work_J;
      window_stored_end_J = stored_J(plant);
    }
  }
  const PlantState& plant = touch.plant();
  const double depth_end_m = std::max(0.0, -plant.position_m.z);
  r.net_energy_generated_J = plant.motor_work_J + 0.5 * p.stiffness_N_per_m * depth_end_m * depth_end_m;

  // Deviation from a centred 101-tick moving average: it removes the slow
  // settling and thermal drift of the press but keeps any oscillation above
  // ~10 Hz (a wall on the Touch rings at 15-60 Hz).
  constexpr std::size_t kHalf = 50;
  if (window_z.size() >= 8 * kHalf) {
    std::vector<double> prefix(window_z.size() + 1, 0.0);
    for (std::size_t i = 0; i < window_z.size(); ++i) prefix[i + 1] = prefix[i] + window_z[i];
    std::vector<double> dev;
    dev.reserve(window_z.size());
    double ss = 0;
    for (std::size_t i = kHalf; i + kHalf < window_z.size(); ++i) {
      const double mean = (prefix[i + kHalf + 1] - prefix[i - kHalf]) / static_cast<double>(2 * kHalf + 1);
      dev.push_back(window_z[i] - mean);
      ss += dev.back() * dev.back();
    }
    r.oscillation_rms_m = std::sqrt(ss / static_cast<double>(dev.size()));
    r.oscillation_growth_per_s = growth_rate_per_s(dev, T, 4);
    r.window_energy_generated_J =
        (window_work_end_J - window_work_start_J) + (window_stored_end_J - window_stored_start_J);
    r.sustained_oscillation =
        is_sustained_oscillation(r.oscillation_rms_m, r.oscillation_growth_per_s, touch_params.encoder_resolution_m);
  }
  r.safety = core.safety().counters();
  r.passivity = core.passivity().state();
  r.ticks = ticks;
  r.simulated_seconds = static_cast<double>(ticks) * T;
  return r;
}

}  // namespace heritage::engine::haptics
