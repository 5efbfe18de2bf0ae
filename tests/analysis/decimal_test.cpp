// Exact-decimal parsing and centring (analysis/decimal.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "analysis/decimal.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis {
namespace {

class DecimalTest : public testing::HeritageTest {};

TEST_F(DecimalTest, ParsesSignificandAndExponent) {
  auto d = parse_decimal("1000000000000.4");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->significand, 10000000000004);
  EXPECT_EQ(d->exponent, -1);
  auto e = parse_decimal("-0.00125e3");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->significand, -125);
  EXPECT_EQ(e->exponent, -2);
  EXPECT_DOUBLE_EQ(e->to_double(), -1.25);
  EXPECT_EQ(parse_decimal("+7")->significand, 7);
  EXPECT_EQ(parse_decimal(".5")->to_double(), 0.5);
  EXPECT_EQ(parse_decimal("5.")->to_double(), 5.0);
}

TEST_F(DecimalTest, RejectsWhatIsNotANumber) {
  for (const char* s : {"", "-", ".", "abc", "1.2.3", "1e", "1e+", "0x10", "1,5", " 1", "inf", "nan", "1e5x"})
    EXPECT_FALSE(parse_decimal(s)) << s;
}

TEST_F(DecimalTest, ToDoubleIsCorrectlyRounded) {
  EXPECT_EQ(parse_decimal("0.1")->to_double(), 0.1);
  EXPECT_EQ(parse_decimal("107.8681568")->to_double(), 107.8681568);
  EXPECT_EQ(parse_decimal("1000000000000.4")->to_double(), 1000000000000.4);
  EXPECT_EQ(parse_decimal("123456789012345678")->to_double(), 123456789012345678.0);
  EXPECT_EQ(parse_decimal("1.5e-30")->to_double(), 1.5e-30);
}

TEST_F(DecimalTest, MoreThanEighteenDigitsAreRoundedAndFlagged) {
  auto d = parse_decimal("1234567890123456789.6");
  ASSERT_TRUE(d);
  EXPECT_TRUE(d->rounded);
  EXPECT_EQ(d->significand, 123456789012345679);
  EXPECT_EQ(d->exponent, 1);
  EXPECT_FALSE(parse_decimal("12345678901234567.8")->rounded);
}

TEST_F(DecimalTest, ToStringRoundTrips) {
  EXPECT_EQ(parse_decimal("1000000000000.4")->to_string(), "1000000000000.4");
  EXPECT_EQ(parse_decimal("-0.005")->to_string(), "-0.005");
  EXPECT_EQ(parse_decimal("12e2")->to_string(), "1200");
}

TEST_F(DecimalTest, CentringIsExactForNistStyleData) {
  std::vector<std::optional<Decimal>> col{parse_decimal("1000000000000.4"), parse_decimal("1000000000000.3"),
                                          std::nullopt, parse_decimal("1000000000000.5")};
  const CentredColumn c = centre_exactly(col);
  EXPECT_TRUE(c.exact);
  EXPECT_EQ(c.offset.to_string(), "1000000000000.4");
  EXPECT_EQ(c.values[0], 0.0);
  EXPECT_EQ(c.values[1], -0.1);  // exactly the double nearest -0.1
  EXPECT_TRUE(std::isnan(c.values[2]));
  EXPECT_EQ(c.values[3], 0.1);
}

TEST_F(DecimalTest, CentringHandlesMixedExponentsAndNegatives) {
  std::vector<std::optional<Decimal>> col{parse_decimal("-2.5"), parse_decimal("1e3"), parse_decimal("0")};
  const CentredColumn c = centre_exactly(col);
  EXPECT_TRUE(c.exact);
  for (size_t i = 0; i < col.size(); ++i) EXPECT_DOUBLE_EQ(c.values[i] + c.offset_value, col[i]->to_double());
}

TEST_F(DecimalTest, WidelySpreadExponentsFallBackToPlainValues) {
  std::vector<std::optional<Decimal>> col{parse_decimal("1e-15"), parse_decimal("1e15")};
  const CentredColumn c = centre_exactly(col);
  EXPECT_FALSE(c.exact);
  EXPECT_EQ(c.values[0], 1e-15);
  EXPECT_EQ(c.values[1], 1e15);
}

// The fast path (at most 18 digits, no exponent) against values built from
// known significands: random widths, signs, leading zeros, points at every
// position, and the same numbers with an exponent (the general loop).
TEST_F(DecimalTest, RandomDecimalsParseToTheirExactValue) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 20000; ++i) {
    const int digits = 1 + static_cast<int>(rng() % 18);
    std::string body;
    for (int k = 0; k < digits; ++k) body += static_cast<char>('0' + rng() % 10);
    const int point = static_cast<int>(rng() % (digits + 1));  // digits after the point
    const int zeros = static_cast<int>(rng() % 3);
    std::string text = std::string(static_cast<size_t>(zeros), '0') + body;
    if (point > 0) text.insert(text.size() - static_cast<size_t>(point), ".");
    const int sign = static_cast<int>(rng() % 3);
    if (sign == 1) text = "-" + text;
    if (sign == 2) text = "+" + text;
    const std::int64_t magnitude = std::stoll(body);
    const std::int64_t expected = sign == 1 ? -magnitude : magnitude;
    for (const std::string& t : {text, text + "e0"}) {
      const auto d = parse_decimal(t);
      ASSERT_TRUE(d.has_value()) << t;
      EXPECT_FALSE(d->rounded) << t;
      // value = expected * 10^-point; compare with the trailing zeros removed.
      std::int64_t sig = d->significand, want = expected;
      int exp = d->exponent, want_exp = want == 0 ? 0 : -point;
      while (sig != 0 && sig % 10 == 0) sig /= 10, ++exp;
      while (want != 0 && want % 10 == 0) want /= 10, ++want_exp;
      ASSERT_EQ(sig, want) << t;
      if (want != 0) {
        ASSERT_EQ(exp, want_exp) << t;
      }
    }
  }
  for (const char* bad : {"", "+", "-", ".", "1.2.3", "1,5", "12a", "1e", " 1"}) EXPECT_FALSE(parse_decimal(bad)) << bad;
  EXPECT_EQ(parse_decimal("5.")->significand, 5);
  EXPECT_EQ(parse_decimal(".25")->exponent, -2);
}

// The extremes are tracked in one pass at the smallest exponent seen so far;
// here it drops after the extremes were found, and must rescale them exactly.
TEST_F(DecimalTest, CentringRescalesWhenASmallerExponentComesLate) {
  std::vector<std::optional<Decimal>> col{parse_decimal("100"), parse_decimal("-3"), std::nullopt,
                                          parse_decimal("0.001"), parse_decimal("7.5")};
  const CentredColumn c = centre_exactly(col);
  EXPECT_TRUE(c.exact);
  EXPECT_EQ(c.offset.to_string(), "48.500");  // the midpoint of -3 and 100, at the finest exponent
  EXPECT_EQ(c.values[0], 51.5);
  EXPECT_EQ(c.values[1], -51.5);
  EXPECT_TRUE(std::isnan(c.values[2]));
  EXPECT_EQ(c.values[3], -48.499);
  EXPECT_EQ(c.values[4], -41.0);
  // A spread of more than 19 decades appearing late still falls back.
  std::vector<std::optional<Decimal>> wide{parse_decimal("5"), parse_decimal("7"), parse_decimal("1e-20")};
  const CentredColumn w = centre_exactly(wide);
  EXPECT_FALSE(w.exact);
  EXPECT_EQ(w.values[2], 1e-20);
}

}  // namespace
}  // namespace heritage::analysis
