#include "common/result.hpp"

#include "tests/support/fixture.hpp"

namespace heritage::common {
namespace {

class ResultTest : public testing::HeritageTest {};

Result<int> parse_positive(int x) {
  if (x <= 0) return bad_input("p.json", "/design/target_n", "must be positive");
  return x;
}

Status twice(int x, int& out) {
  auto r = parse_positive(x);
  HERITAGE_TRY(r);
  out = 2 * *r;
  return {};
}

TEST_F(ResultTest, CarriesValueOrError) {
  auto good = parse_positive(3);
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, 3);
  auto bad = parse_positive(-1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message(), "p.json:/design/target_n: must be positive");
  EXPECT_EQ(bad.error().exit_code(), 2);
}

TEST_F(ResultTest, TryPropagates) {
  int out = 0;
  EXPECT_TRUE(twice(4, out).ok());
  EXPECT_EQ(out, 8);
  Status s = twice(0, out);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().field, "/design/target_n");
}

TEST_F(ResultTest, MessageElidesEmptyParts) {
  EXPECT_EQ(failure("", "", "database is locked").message(), "database is locked");
  EXPECT_EQ(failure("a.db", "", "locked").message(), "a.db: locked");
  EXPECT_EQ(failure("a.db", "", "locked").exit_code(), 1);
}

// A refusal echoes the user's text (a CSV cell, a JSON key): its message stays
// one line (found by fuzz/csv_fuzz.cpp).
TEST_F(ResultTest, MessageIsOneLine) {
  EXPECT_EQ(bad_input("f.csv", "3:2", "'1\nx\r\ty\x01' is not a number").message(),
            "f.csv:3:2: '1\\nx\\r\\ty\\x01' is not a number");
  EXPECT_EQ(bad_input("p.json", "/a\nb", "unknown field").message(), "p.json:/a\\nb: unknown field");
  EXPECT_EQ(failure("", "", "caf\xc3\xa9 ~").message(), "caf\xc3\xa9 ~");  // UTF-8 and printable ASCII as they are
}

TEST_F(ResultTest, CheckAbortsWithOperands) {
  EXPECT_DEATH({ CHECK_LT(5, 3); }, "CHECK failed: 5 < 3 with 5 = 5, 3 = 3");
}

TEST_F(ResultTest, FixtureCatchesExpectedWarning) {
  expect_warning("low disk");
  log().warning("low disk space on /work");
  EXPECT_EQ(records().size(), 1u);
}

}  // namespace
}  // namespace heritage::common
