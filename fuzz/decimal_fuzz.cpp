// Exact decimals (analysis/decimal): the input's lines as a numeric column.
// Each number the parser accepts must print back to the same value, and,
// unless it had to round (more than 18 digits), convert to the double that
// strtod gives; the column then goes through exact centring.
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/decimal.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

using heritage::analysis::Decimal;

// The same value with trailing zeros of the significand folded into the exponent.
Decimal normalized(Decimal d) {
  if (d.significand == 0) return Decimal{};
  while (d.significand % 10 == 0) {
    d.significand /= 10;
    ++d.exponent;
  }
  d.rounded = false;
  return d;
}

void check_number(std::string_view text, const Decimal& d) {
  using heritage::fuzz::violated;
  const std::string where(text);
  if (d.significand <= -1000000000000000000LL || d.significand >= 1000000000000000000LL)
    violated("|significand| < 10^18", where);
  const std::string printed = d.to_string();
  const auto back = heritage::analysis::parse_decimal(printed);
  if (!back) violated("to_string's output parses", where + " -> " + printed);
  const Decimal a = normalized(d), b = normalized(*back);
  if (a.significand != b.significand || a.exponent != b.exponent || back->rounded)
    violated("a decimal prints back to the same value", where + " -> " + printed);
  if (d.rounded) return;
  errno = 0;
  const double expected = std::strtod(where.c_str(), nullptr);
  if (errno == ERANGE || !std::isfinite(expected)) return;  // overflow and underflow: no promise
  const double got = d.to_double();
  if (std::memcmp(&got, &expected, sizeof got) != 0 && !(got == 0 && expected == 0))
    violated("to_double is correctly rounded", where + " -> " + std::to_string(got));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace heritage;
  const std::string text = fuzz::as_text(data, size);
  std::vector<std::optional<analysis::Decimal>> column;
  std::size_t begin = 0;
  while (begin <= text.size() && column.size() < 256) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + begin, end - begin);
    auto d = analysis::parse_decimal(line);
    if (d) check_number(line, *d);
    column.push_back(d);
    begin = end + 1;
  }
  const auto centred = analysis::centre_exactly(column);
  if (centred.values.size() != column.size()) fuzz::violated("centring keeps every row", std::to_string(column.size()));
  for (std::size_t i = 0; i < column.size(); ++i)
    if (!column[i] && !std::isnan(centred.values[i])) fuzz::violated("a missing entry centres to NaN", std::to_string(i));
  return 0;
}
