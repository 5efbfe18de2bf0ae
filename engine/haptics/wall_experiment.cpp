#include "engine/haptics/wall_experiment.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "common/check.hpp"
#include "engine/haptics/servo_loop.hpp"

namespace heritage::engine::haptics {

namespace {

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

// Removes, in place, the components of `x` (sampled every period_s) at the
// tremor frequency and its harmonics 2..kHarmonics: the forced response and
// the distortion that friction adds to it. x is first cut to a whole number
// of tremor periods, over which those sinusoids are orthogonal, so each
// projection is independent. Returns the RMS of what was removed.
double remove_tremor_locked(std::vector<double>& x, double period_s, const HandTremor& tremor) {
  constexpr int kHarmonics = 5;
  constexpr double kTwoPi = 6.283185307179586;
  const double whole_periods = std::floor(static_cast<double>(x.size()) * period_s * tremor.frequency_Hz);
  const auto n = static_cast<std::size_t>(std::llround(whole_periods / (tremor.frequency_Hz * period_s)));
  if (whole_periods < 2.0 || n < 16 || n > x.size()) return 0.0;
  x.resize(n);
  std::vector<double> removed(n, 0.0);
  for (int h = 1; h <= kHarmonics; ++h) {
    const double w = kTwoPi * tremor.frequency_Hz * h;
    if (w * period_s >= kTwoPi / 2.0) break;  // at or above Nyquist
    double cs = 0, cc = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) * period_s;
      cs += x[i] * std::sin(w * t);
      cc += x[i] * std::cos(w * t);
    }
    cs *= 2.0 / static_cast<double>(n);
    cc *= 2.0 / static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) * period_s;
      const double c = cs * std::sin(w * t) + cc * std::cos(w * t);
      x[i] -= c;
      removed[i] += c;
    }
  }
  double ss = 0;
  for (double r : removed) ss += r * r;
  return std::sqrt(ss / static_cast<double>(n));
}

}  // namespace

engine::ForceCommand PenaltyWall::operator()(const engine::DeviceSample& s, double /*dt_s*/) const noexcept {
  const double depth_m = -s.position_m.z;
  engine::ForceCommand f;
  if (depth_m > 0.0) {
    // Eq. (3): F = k d + b (-v), pushing out of the wall; a wall never pulls.
    f.force_N.z = std::max(0.0, stiffness_N_per_m * depth_m - damping_Ns_per_m * s.velocity_m_per_s.z);
  }
  return f;
}

bool is_sustained_oscillation(double rms_m, double growth_per_s, double encoder_resolution_m) {
  // Below a few encoder counts of RMS the "motion" is quantization noise.
  const double floor_m = std::max(3.0 * encoder_resolution_m, 20e-6);
  return rms_m > floor_m && (growth_per_s > -0.3 || rms_m > 1e-3);
}

WallExperimentResult run_wall_experiment(const WallExperimentParams& p) {
  CHECK_GT(p.press_seconds, 0.0);
  CHECK_GT(p.approach_seconds, 0.0);
  CHECK_GE(p.tremor.rms_m, 0.0);
  CHECK(!p.tremor.on() || p.tremor.frequency_Hz > 0.0);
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
  PenaltyWall wall{p.stiffness_N_per_m, p.damping_Ns_per_m};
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
  double window_loss_start_J = 0.0, window_loss_end_J = 0.0;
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
    if (p.tremor.on()) {
      constexpr double kTwoPi = 6.283185307179586;
      const double amplitude_m = p.tremor.rms_m * std::sqrt(2.0);
      const double w = kTwoPi * p.tremor.frequency_Hz;
      z += amplitude_m * std::sin(w * now_s + p.tremor.phase_rad);
      vz += amplitude_m * w * std::cos(w * now_s + p.tremor.phase_rad);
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
        window_loss_start_J = plant.damping_loss_J;
      }
      window_z.push_back(plant.position_m.z);
      window_work_end_J = plant.motor_work_J;
      window_stored_end_J = stored_J(plant);
      window_loss_end_J = plant.damping_loss_J;
    }
  }
  const PlantState& plant = touch.plant();
  const double depth_end_m = std::max(0.0, -plant.position_m.z);
  r.net_energy_generated_J = plant.motor_work_J + 0.5 * p.stiffness_N_per_m * depth_end_m * depth_end_m;
  r.port_energy_generated_J = r.net_energy_generated_J - plant.damping_loss_J;

  // Deviation from a centred 101-tick moving average: it removes the slow
  // settling and thermal drift of the press but keeps any oscillation above
  // ~10 Hz (a wall on the Touch rings at 15-60 Hz).
  constexpr std::size_t kHalf = 50;
  if (window_z.size() >= 8 * kHalf) {
    std::vector<double> prefix(window_z.size() + 1, 0.0);
    for (std::size_t i = 0; i < window_z.size(); ++i) prefix[i + 1] = prefix[i] + window_z[i];
    std::vector<double> dev;
    dev.reserve(window_z.size());
    for (std::size_t i = kHalf; i + kHalf < window_z.size(); ++i) {
      const double mean = (prefix[i + kHalf + 1] - prefix[i - kHalf]) / static_cast<double>(2 * kHalf + 1);
      dev.push_back(window_z[i] - mean);
    }
    // The moving average is linear and time-invariant, so the tremor-locked
    // motion is still at the tremor frequency and its harmonics in `dev`.
    if (p.tremor.on()) r.tremor_response_rms_m = remove_tremor_locked(dev, T, p.tremor);
    double ss = 0;
    for (double d : dev) ss += d * d;
    r.oscillation_rms_m = std::sqrt(ss / static_cast<double>(dev.size()));
    r.oscillation_growth_per_s = growth_rate_per_s(dev, T, 4);
    r.window_energy_generated_J =
        (window_work_end_J - window_work_start_J) + (window_stored_end_J - window_stored_start_J);
    r.window_port_energy_generated_J = r.window_energy_generated_J - (window_loss_end_J - window_loss_start_J);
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
