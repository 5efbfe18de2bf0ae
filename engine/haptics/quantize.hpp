// The rounding of an encoder's counts and a mouse's steps (SimulatedTouch,
// MouseMapping): half away from zero, as std::round, inline. Without SSE4.1
// (the Debian baseline) std::round is a libm call, and a haptic tick makes
// three to six of them (2 % of a power-sim replicate).
#pragma once

#include <cmath>
#include <cstdint>

namespace heritage::engine::haptics {

// std::round(x), bit for bit: the same ties, signed zeros, infinities and NaNs.
// Adding the largest double below 1/2 (not 1/2, which would carry
// 0.49999999999999994 up) and truncating is exact below 2^52, and it has no
// data-dependent branch: a compare-and-select here became a jump that the
// encoder's noise mispredicts half the time.
inline double round_half_away(double x) noexcept {
  if (!(std::fabs(x) < 0x1p52)) return x;  // already integral (|x| >= 2^52), or inf, or NaN
  const double r = static_cast<double>(static_cast<std::int64_t>(x + std::copysign(0.49999999999999994, x)));
  return std::copysign(r, x);  // -0.3 rounds to -0.0, as std::round's
}

}  // namespace heritage::engine::haptics
