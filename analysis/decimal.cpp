#include "analysis/decimal.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

#include "analysis/bulk_memory.hpp"

namespace heritage::analysis {

namespace {

constexpr int kMaxDigits = 18;

constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// __extension__: __int128 is a GCC/Clang extension, which -Wpedantic would reject.
__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;

i128 pow10_i128(int k) {
  i128 r = 1;
  for (int i = 0; i < k; ++i) r *= 10;
  return r;
}

// value = v * 10^e, rounded once where possible.
double scaled_to_double(i128 v, int e, bool* exact) {
  const i128 limit = static_cast<i128>(1) << 53;
  if (v < limit && v > -limit) {
    // Both operands exact, so the one IEEE operation rounds correctly. The
    // int64 step avoids the slow library conversion from __int128.
    const auto x = static_cast<double>(static_cast<std::int64_t>(v));
    if (e == 0) return x;
    if (e > 0 && e <= 22) return x * kPow10[e];
    if (e < 0 && e >= -22) return x / kPow10[-e];
  }
  // Rare: go through text, which from_chars rounds correctly.
  const bool negative = v < 0;
  u128 u = negative ? static_cast<u128>(-v) : static_cast<u128>(v);
  char buf[64];
  int pos = 63;
  buf[pos] = '\0';
  do {
    buf[--pos] = static_cast<char>('0' + static_cast<int>(u % 10));
    u /= 10;
  } while (u != 0);
  if (negative) buf[--pos] = '-';
  std::string text = std::string(buf + pos) + "e" + std::to_string(e);
  double out = 0.0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), out);
  if (res.ec != std::errc()) {
    if (exact) *exact = false;
    return static_cast<double>(v) * std::pow(10.0, e);
  }
  return out;
}

}  // namespace

double Decimal::to_double() const {
  bool exact = true;
  return scaled_to_double(significand, exponent, &exact);
}

std::string Decimal::to_string() const {
  std::string digits = std::to_string(significand < 0 ? -significand : significand);
  std::string out = significand < 0 ? "-" : "";
  if (exponent >= 0) {
    out += digits;
    if (significand != 0) out.append(static_cast<size_t>(exponent), '0');
    return out;
  }
  const size_t frac = static_cast<size_t>(-exponent);
  if (digits.size() <= frac) digits.insert(0, frac - digits.size() + 1, '0');
  out += digits.substr(0, digits.size() - frac);
  out += '.';
  out += digits.substr(digits.size() - frac);
  return out;
}

namespace {

// Eight ASCII digits at once (the SWAR method of Lemire's fast_float):
// little-endian load, test that every byte is '0'..'9', combine pairwise.
std::uint64_t load8(const char* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap64(v);
  return v;
}

bool all_eight_digits(std::uint64_t v) {
  return (((v & 0xF0F0F0F0F0F0F0F0ull) | (((v + 0x0606060606060606ull) & 0xF0F0F0F0F0F0F0F0ull) >> 4)) ==
          0x3333333333333333ull);
}

std::uint64_t eight_digits_value(std::uint64_t v) {
  constexpr std::uint64_t mask = 0x000000FF000000FFull;
  constexpr std::uint64_t mul1 = 0x000F424000000064ull;  // 100 + (1000000 << 32)
  constexpr std::uint64_t mul2 = 0x0000271000000001ull;  // 1 + (10000 << 32)
  v -= 0x3030303030303030ull;
  v = (v * 10) + (v >> 8);
  return (((v & mask) * mul1) + (((v >> 16) & mask) * mul2)) >> 32;
}

// Appends the run of digits at p to sig; returns the end of the run. sig
// wraps if the run is long, which the caller detects from the digit count.
[[gnu::always_inline]] inline const char* take_digits(const char* p, const char* end, std::uint64_t& sig) {
  while (end - p >= 8) {
    const std::uint64_t v = load8(p);
    if (!all_eight_digits(v)) break;
    sig = sig * 100000000u + eight_digits_value(v);
    p += 8;
  }
  for (; p != end && static_cast<unsigned>(*p - '0') < 10u; ++p) sig = sig * 10 + static_cast<unsigned>(*p - '0');
  return p;
}

}  // namespace

std::optional<Decimal> parse_decimal(std::string_view text) {
  const char* p = text.data();
  const char* end = p + text.size();
  if (p == end) return std::nullopt;
  {
    // Fast path: at most 18 digits and no exponent, so nothing can round and
    // the result equals the general loop's below.
    const char* q = p;
    const bool negative = *q == '-';
    if (*q == '+' || *q == '-') ++q;
    std::uint64_t sig = 0;
    const char* int_end = take_digits(q, end, sig);
    const char* frac_end = int_end;
    if (int_end != end && *int_end == '.') frac_end = take_digits(int_end + 1, end, sig);
    const std::ptrdiff_t frac = frac_end == int_end ? 0 : frac_end - int_end - 1;
    const std::ptrdiff_t digits = (int_end - q) + frac;
    if (frac_end == end && digits > 0 && digits <= kMaxDigits) {
      Decimal out;
      out.significand = negative ? -static_cast<std::int64_t>(sig) : static_cast<std::int64_t>(sig);
      out.exponent = sig == 0 ? 0 : -static_cast<std::int32_t>(frac);
      return out;
    }
  }
  bool negative = false;
  if (*p == '+' || *p == '-') {
    negative = *p == '-';
    ++p;
  }
  std::uint64_t sig = 0;
  int digits = 0;       // significant digits kept
  int exponent = 0;
  bool any_digit = false;
  bool rounded = false;
  bool round_up = false;
  bool dropped_first = false;
  for (; p != end && *p >= '0' && *p <= '9'; ++p) {
    any_digit = true;
    const unsigned d = static_cast<unsigned>(*p - '0');
    if (digits < kMaxDigits) {
      if (sig != 0 || d != 0) {
        sig = sig * 10 + d;
        ++digits;
      }
    } else {
      ++exponent;
      if (!dropped_first) {
        round_up = d >= 5;
        dropped_first = true;
      }
      if (d != 0) rounded = true;
    }
  }
  if (p != end && *p == '.') {
    ++p;
    for (; p != end && *p >= '0' && *p <= '9'; ++p) {
      any_digit = true;
      const unsigned d = static_cast<unsigned>(*p - '0');
      if (digits < kMaxDigits) {
        if (sig != 0 || d != 0) {
          sig = sig * 10 + d;
          ++digits;
        }
        --exponent;
      } else {
        if (!dropped_first) {
        round_up = d >= 5;
        dropped_first = true;
      }
        if (d != 0) rounded = true;
      }
    }
  }
  if (!any_digit) return std::nullopt;
  if (p != end && (*p == 'e' || *p == 'E')) {
    ++p;
    bool eneg = false;
    if (p != end && (*p == '+' || *p == '-')) {
      eneg = *p == '-';
      ++p;
    }
    if (p == end) return std::nullopt;
    int e = 0;
    for (; p != end && *p >= '0' && *p <= '9'; ++p) {
      if (e < 100000) e = e * 10 + (*p - '0');
    }
    if (e >= 100000) return std::nullopt;
    exponent += eneg ? -e : e;
  }
  if (p != end) return std::nullopt;
  if (round_up) {
    ++sig;
    if (sig >= 1000000000000000000ULL) {
      sig /= 10;
      ++exponent;
    }
  }
  if (sig == 0) exponent = 0;
  Decimal out;
  out.significand = negative ? -static_cast<std::int64_t>(sig) : static_cast<std::int64_t>(sig);
  out.exponent = exponent;
  out.rounded = rounded;
  return out;
}

namespace {

// column(i): a pointer to value i, or nullptr where it is missing.
template <typename Get>
CentredColumn centre_impl(size_t size, Get column) {
  CentredColumn out;
  reserve_bulk(out.values, size);
  out.values.assign(size, std::numeric_limits<double>::quiet_NaN());
  i128 pow_table[21];
  for (int k = 0; k <= 20; ++k) pow_table[k] = pow10_i128(k);
  // One pass for the exponent range and the extremes, the extremes kept
  // aligned to the smallest exponent so far (rescaled exactly when it drops).
  constexpr int kNoExponent = std::numeric_limits<int>::max();
  int e_min = kNoExponent, e_max = std::numeric_limits<int>::min();
  size_t present = 0;
  bool too_wide = false;  // exponents more than 19 apart: 18 digits + 20 shifts must stay below 2^127
  bool first = true;
  i128 lo = 0, hi = 0;
  for (size_t i = 0; i < size; ++i) {
    const Decimal* d = column(i);
    if (!d) continue;
    ++present;
    if (d->rounded) out.exact = false;
    if (too_wide) continue;
    const int e = d->exponent;
    if (d->significand != 0) {
      if (e_min == kNoExponent) {
        e_min = e_max = e;  // the values so far are zeros, 0 at any scale
      } else if (e < e_min) {
        if (e_max - e > 19) {
          too_wide = true;
          continue;
        }
        lo *= pow_table[e_min - e];
        hi *= pow_table[e_min - e];
        e_min = e;
      } else if (e > e_max) {
        if (e - e_min > 19) {
          too_wide = true;
          continue;
        }
        e_max = e;
      }
    }
    const i128 v = d->significand == 0 || e == e_min ? static_cast<i128>(d->significand)
                                                     : static_cast<i128>(d->significand) * pow_table[e - e_min];
    if (first || v < lo) lo = v;
    if (first || v > hi) hi = v;
    first = false;
  }
  if (present == 0) return out;
  if (too_wide) {
    out.exact = false;
    for (size_t i = 0; i < size; ++i)
      if (const Decimal* d = column(i)) out.values[i] = d->to_double();
    return out;
  }
  if (e_min == kNoExponent) {  // every value is zero
    for (size_t i = 0; i < size; ++i)
      if (column(i)) out.values[i] = 0.0;
    return out;
  }
  auto aligned = [&](const Decimal& d) -> i128 {
    // Most columns have one exponent throughout: no multiplication then.
    if (d.exponent == e_min || d.significand == 0) return d.significand;
    return static_cast<i128>(d.significand) * pow_table[d.exponent - e_min];
  };
  i128 mid = lo + (hi - lo) / 2;  // |values| < 10^37, so no overflow
  int off_exp = e_min;
  const i128 sig_limit = static_cast<i128>(1000000000000000000LL);
  while (mid >= sig_limit || mid <= -sig_limit) {
    mid /= 10;
    ++off_exp;
  }
  out.offset.significand = static_cast<std::int64_t>(mid);
  out.offset.exponent = mid == 0 ? 0 : off_exp;
  out.offset_value = out.offset.to_double();
  const i128 off_aligned = mid * pow_table[off_exp - e_min];
  const i128 kExactLimit = static_cast<i128>(1) << 53;
  const bool fast_exponent = e_min >= -22 && e_min <= 22;
  const double scale = fast_exponent ? kPow10[e_min >= 0 ? e_min : -e_min] : 1.0;
  for (size_t i = 0; i < size; ++i) {
    const Decimal* d = column(i);
    if (!d) continue;
    const i128 v = aligned(*d) - off_aligned;
    // Inline the common case of scaled_to_double: a centred value below 2^53.
    if (v < kExactLimit && v > -kExactLimit && fast_exponent) {
      const auto x = static_cast<double>(static_cast<std::int64_t>(v));
      out.values[i] = e_min >= 0 ? x * scale : x / scale;
    } else {
      out.values[i] = scaled_to_double(v, e_min, &out.exact);
    }
  }
  return out;
}

}  // namespace

CentredColumn centre_exactly(std::span<const std::optional<Decimal>> column) {
  return centre_impl(column.size(), [&](size_t i) { return column[i] ? &*column[i] : nullptr; });
}

CentredColumn centre_exactly(std::span<const Decimal> column) {
  return centre_impl(column.size(), [&](size_t i) { return &column[i]; });
}


}  // namespace heritage::analysis
