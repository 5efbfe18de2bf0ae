// The visual-only arm's input device model: a desktop mouse moving the tool
// directly, at the mouse's resolution (one pixel at the working distance in
// the tool's plane, one wheel notch of depth), with no force display. The
// simulated participants (study/participants/trial_runner.cpp) and the live
// session app (study/app/hand_devices.hpp) both turn hand positions into
// device samples through this one class, so both arms of a study see the
// same quantization.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/vec3.hpp>

#include "engine/device_io.hpp"
#include "engine/haptics/quantize.hpp"

namespace heritage::engine::haptics {

class MouseMapping {
 public:
  static constexpr double kPlaneResolution_m = 0.1e-3;  // one pixel at the working distance
  static constexpr double kWheelStep_m = 0.25e-3;       // one wheel notch of depth

  // hand_m: where the mouse puts the tool [m]; x and z are plane axes, y is
  // depth (the wheel). dt_s: the servo period, for the velocity.
  engine::DeviceSample sample(const glm::dvec3& hand_m, double time_s, std::uint64_t tick, std::uint32_t buttons,
                              double dt_s) {
    // Multiplications by the reciprocals, not divisions: the quotient moves by
    // an ulp at most, which changes a step only at an exact half step.
    const glm::dvec3 q{round_half_away(hand_m.x * kPerPlaneStep) * kPlaneResolution_m,
                       round_half_away(hand_m.y * kPerWheelStep) * kWheelStep_m,
                       round_half_away(hand_m.z * kPerPlaneStep) * kPlaneResolution_m};
    if (dt_s != dt_s_) {
      dt_s_ = dt_s;
      per_dt_ = 1.0 / dt_s;
    }
    engine::DeviceSample s;
    s.position_m = q;
    s.velocity_m_per_s = have_last_ ? (q - last_m_) * per_dt_ : glm::dvec3(0.0);
    s.time_s = time_s;
    s.tick = tick;
    s.buttons = buttons;
    last_m_ = q;
    have_last_ = true;
    return s;
  }

 private:
  static constexpr double kPerPlaneStep = 1.0 / kPlaneResolution_m;  // [1/m]
  static constexpr double kPerWheelStep = 1.0 / kWheelStep_m;        // [1/m]
  glm::dvec3 last_m_{0.0};
  bool have_last_ = false;
  // The last servo period and its reciprocal (NaN: none yet, so any first
  // period, 0 included, is taken as given: 1/0 gives the velocity 1/0 gave).
  double dt_s_ = std::numeric_limits<double>::quiet_NaN(), per_dt_ = 0.0;
};

}  // namespace heritage::engine::haptics
