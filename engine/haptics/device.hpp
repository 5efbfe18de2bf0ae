// The interface every haptic device offers the servo loop: one sample in and
// one force out per tick, plus the device's published limits. Implemented by
// SimulatedTouch (a plant, always available) and OpenHapticsDevice (the 3D
// Systems runtime, loaded at run time). It is not a scheduler: who calls
// begin_tick()/end_tick(), and when, is the ServoLoop's business (or the
// OpenHaptics scheduler's, for that device).
#pragma once

#include <string_view>

#include "engine/device_io.hpp"
#include "engine/haptics/device_limits.hpp"

namespace heritage::engine::haptics {

class Device {
 public:
  virtual ~Device() = default;

  virtual std::string_view name() const noexcept = 0;
  virtual const DeviceLimits& limits() const noexcept = 0;

  // Servo thread only, once per tick, in this order. Neither allocates,
  // locks, logs or throws. begin_tick() returns the latest sample (position
  // [m], velocity [m/s] in the device frame); end_tick() sends the force [N]
  // that the device holds until the next end_tick() (zero-order hold).
  virtual engine::DeviceSample begin_tick() noexcept = 0;
  virtual void end_tick(const engine::ForceCommand& command) noexcept = 0;
};

}  // namespace heritage::engine::haptics
