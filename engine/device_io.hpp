// The two values that cross between a haptic device and the engine every
// servo tick: the sample read from the device and the force written back.
// Plain value types, shared by engine::step, the haptic device layer and
// simulated participants. Positions are in the device frame, metres.
#pragma once

#include <cstdint>

#include <glm/vec3.hpp>

namespace heritage::engine {

struct DeviceSample {
  glm::dvec3 position_m{0.0};        // [m] stylus tip
  glm::dvec3 velocity_m_per_s{0.0};  // [m/s]
  std::uint32_t buttons = 0;         // bit 0: primary, bit 1: secondary
  double time_s = 0.0;               // [s] device timestamp (virtual in simulated time)
  std::uint64_t tick = 0;            // servo tick counter
};

struct ForceCommand {
  glm::dvec3 force_N{0.0};  // [N] force on the stylus tip, device frame
};

}  // namespace heritage::engine
