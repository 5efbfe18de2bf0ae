// The motor half of a simulated participant: how long an aimed movement
// takes (Fitts' law), the path it follows (minimum jerk), where it ends
// (signal-dependent endpoint noise) and the physiological tremor on top.
// Pure value types and functions of time; randomness comes in through the
// caller's seeded stream, so a participant's movements are reproducible.
// This is a model of a person, not of the device: the hand it moves drives
// SimulatedTouch through the hand spring (engine/haptics/simulated_touch.hpp).
#pragma once

#include <array>
#include <cmath>

#include <glm/vec3.hpp>

namespace heritage::study::participants {

// Fitts (1954), Shannon form (MacKenzie 1992): MT = a + b log2(D/W + 1).
struct FittsLaw {
  double intercept_s = 0.2;      // a [s]
  double slope_s_per_bit = 0.15; // b [s/bit]; MacKenzie 1992 reports ~0.1-0.2 for pointing

  double index_of_difficulty_bits(double distance_m, double width_m) const {
    return std::log2(std::fabs(distance_m) / width_m + 1.0);
  }
  double movement_time_s(double distance_m, double width_m) const {
    return intercept_s + slope_s_per_bit * index_of_difficulty_bits(distance_m, width_m);
  }
};

// Flash & Hogan (1985): the minimum-jerk point-to-point path,
// x(tau) = x0 + (x1 - x0)(10 tau^3 - 15 tau^4 + 6 tau^5), tau = t / T.
struct MinimumJerk {
  glm::dvec3 from_m{0.0};
  glm::dvec3 to_m{0.0};
  double duration_s = 1.0;

  glm::dvec3 position_m(double t_s) const {
    const double tau = clamp01(t_s / duration_s);
    const double s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
    return from_m + (to_m - from_m) * s;
  }
  glm::dvec3 velocity_m_per_s(double t_s) const {
    const double tau = clamp01(t_s / duration_s);
    const double ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / duration_s;
    return (to_m - from_m) * ds;
  }
  // The peak speed, at tau = 1/2: 1.875 D / T.
  double peak_speed_m_per_s() const {
    const glm::dvec3 d = to_m - from_m;
    return 1.875 * std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z) / duration_s;
  }

 private:
  static double clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }
};

// Harris & Wolpert (1998), Schmidt et al. (1979): endpoint scatter grows
// with movement speed. SD = floor + k * mean speed (D / T).
struct EndpointNoise {
  double floor_m = 0.2e-3;             // [m] SD of a very slow movement
  double per_speed_s = 4e-3;           // k [s]: SD per unit mean speed [m / (m/s)]

  double sd_m(double distance_m, double duration_s) const {
    return floor_m + per_speed_s * std::fabs(distance_m) / duration_s;
  }
};

// Physiological tremor: 8-12 Hz, amplitude of the order of 0.1 mm at the
// fingertip (Elble & Koller 1990). Three incommensurate sinusoids per axis
// with phases drawn once per participant.
struct Tremor {
  double amplitude_m = 0.1e-3;  // [m] RMS per axis
  double frequency_Hz = 9.5;    // [Hz] centre
  std::array<double, 9> phase_rad{};  // three components x three axes

  static constexpr double kRatios[3] = {1.0, 1.137, 0.891};
  // Three equal sinusoids of amplitude A have RMS A*sqrt(3/2); scale to the requested RMS.
  double component_amplitude_m() const { return amplitude_m / std::sqrt(1.5); }
  // Component k of an axis (index 3 * axis + k): its angular frequency and its phase at t.
  double rate_rad_per_s(int index) const {
    constexpr double kTwoPi = 6.283185307179586;
    return kTwoPi * frequency_Hz * kRatios[index % 3];
  }
  double angle_rad(int index, double t_s) const {
    return rate_rad_per_s(index) * t_s + phase_rad[static_cast<size_t>(index)];
  }
  glm::dvec3 offset_m(double t_s) const {
    const double a = component_amplitude_m();
    glm::dvec3 out(0.0);
    for (int axis = 0; axis < 3; ++axis)
      for (int k = 0; k < 3; ++k) out[axis] += a * std::sin(angle_rad(3 * axis + k, t_s));
    return out;
  }
};

// Tremor::offset_m at successive servo ticks, t, t + dt, t + 2 dt, ...: each
// sinusoid is advanced by a rotation of its (sin, cos) pair instead of a sin
// call per component and tick. The pairs are recomputed exactly every
// kExactTicks calls and whenever t is not the previous t + dt, so the offset
// equals Tremor::offset_m to rounding.
class TremorTrack {
 public:
  explicit TremorTrack(const Tremor& tremor) : tremor_(tremor) {}

  glm::dvec3 offset_m(double t_s, double dt_s) {
    const bool next_tick = calls_since_exact_ > 0 && calls_since_exact_ < kExactTicks && dt_s == dt_s_ &&
                           std::fabs(t_s - (t_s_ + dt_s)) <= kSameTick_s;
    if (next_tick) {
      for (size_t i = 0; i < 9; ++i) {
        const double s = sin_[i] * step_cos_[i] + cos_[i] * step_sin_[i];
        cos_[i] = cos_[i] * step_cos_[i] - sin_[i] * step_sin_[i];
        sin_[i] = s;
      }
      ++calls_since_exact_;
    } else {
      for (int i = 0; i < 9; ++i) {
        const double angle = tremor_.angle_rad(i, t_s);
        sin_[static_cast<size_t>(i)] = std::sin(angle);
        cos_[static_cast<size_t>(i)] = std::cos(angle);
      }
      if (dt_s != dt_s_) {
        dt_s_ = dt_s;
        for (int i = 0; i < 9; ++i) {
          const double step = tremor_.rate_rad_per_s(i) * dt_s;
          step_sin_[static_cast<size_t>(i)] = std::sin(step);
          step_cos_[static_cast<size_t>(i)] = std::cos(step);
        }
      }
      calls_since_exact_ = 1;
    }
    t_s_ = t_s;
    const double a = tremor_.component_amplitude_m();
    glm::dvec3 out(0.0);
    for (int axis = 0; axis < 3; ++axis)
      for (int k = 0; k < 3; ++k) out[axis] += a * sin_[static_cast<size_t>(3 * axis + k)];
    return out;
  }

 private:
  static constexpr int kExactTicks = 256;
  static constexpr double kSameTick_s = 1e-12;  // [s] t within this of the previous t + dt is the next tick
  const Tremor& tremor_;
  std::array<double, 9> sin_{}, cos_{}, step_sin_{}, step_cos_{};
  double t_s_ = 0, dt_s_ = -1;
  int calls_since_exact_ = 0;
};

}  // namespace heritage::study::participants
