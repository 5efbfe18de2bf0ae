// Wall-clock timestamps for the store, as ISO 8601 UTC text. Passed in
// explicitly: real sessions use system_utc_now(); simulated studies pass
// timestamps derived from their virtual clock so the same seed gives the same
// database rows.
#pragma once

#include <chrono>
#include <string>

namespace heritage::common {

// "2026-12-12T13:06:05.123Z"
std::string format_utc(std::chrono::system_clock::time_point t);
inline std::string system_utc_now() { return format_utc(std::chrono::system_clock::now()); }

// A fixed epoch plus `seconds`, for virtual clocks (deterministic).
std::string virtual_utc(double seconds_since_epoch_2000);

}  // namespace heritage::common
