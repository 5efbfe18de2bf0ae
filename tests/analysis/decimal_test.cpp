// Exact-decimal parsing and centring (analysis/decimal.hpp).
#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace heritage::analysis
