// An exact decimal number (significand x 10^exponent) parsed from text, and
// the per-column centring that makes ill-conditioned data (NIST SmLs07-09,
// offsets of 1e9) exact: subtract a common decimal offset in integer
// arithmetic, and only then round to double. Not a general decimal library:
// it holds up to 18 significant digits and does no division.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace heritage::analysis {

struct Decimal {
  std::int64_t significand = 0;  // signed, |significand| < 10^18
  std::int32_t exponent = 0;     // value = significand * 10^exponent
  bool rounded = false;          // true when the text had more than 18 significant digits

  double to_double() const;      // correctly rounded where the value allows (|sig| < 2^53, |exp| <= 22)
  std::string to_string() const; // plain decimal notation
};

// Parses a decimal number: optional sign, digits with an optional point,
// optional exponent (e/E). No spaces, no hex, no inf/nan. nullopt if the text
// is not such a number.
std::optional<Decimal> parse_decimal(std::string_view text);

// A numeric column after centring: values[i] = x[i] - offset, computed exactly
// in decimal and then rounded once to double. Missing entries are NaN.
struct CentredColumn {
  std::vector<double> values;
  Decimal offset;              // the common offset that was removed
  double offset_value = 0.0;   // offset as a double (to undo it on means)
  bool exact = true;           // false when a value was rounded or could not be aligned exactly
};

// Centres the column on a decimal near the middle of its range. Missing
// entries (nullopt) become NaN.
CentredColumn centre_exactly(std::span<const std::optional<Decimal>> column);
CentredColumn centre_exactly(std::span<const Decimal> column);  // no missing entries

}  // namespace heritage::analysis
