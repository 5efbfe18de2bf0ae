// The 7-point realism Likert item (1 = not at all realistic, 7 = completely
// realistic). A response outside 1..7 is refused, never clamped.
#pragma once

#include <string>

#include "common/result.hpp"

namespace heritage::study {

inline constexpr int kRealismMin = 1;
inline constexpr int kRealismMax = 7;

inline common::Status validate_realism(int rating, const std::string& field = "realism_likert7") {
  if (rating < kRealismMin || rating > kRealismMax)
    return common::bad_input(field, "", "realism rating " + std::to_string(rating) + " is outside the 7-point scale 1..7");
  return {};
}

}  // namespace heritage::study
