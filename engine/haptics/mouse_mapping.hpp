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
    const glm::dvec3 q{quantize(hand_m.x, kPlaneResolution_m), quantize(hand_m.y, kWheelStep_m),
                       quantize(hand_m.z, kPlaneResolution_m)};
    engine::DeviceSample s;
    s.position_m = q;
    s.velocity_m_per_s = have_last_ ? (q - last_m_) / dt_s : glm::dvec3(0.0);
    s.time_s = time_s;
    s.tick = tick;
    s.buttons = buttons;
    last_m_ = q;
    have_last_ = true;
    return s;
  }

 private:
  glm::dvec3 last_m_{0.0};
  bool have_last_ = false;
};

}  // namespace heritage::engine::haptics
