// RFC 4180 parsing and dataset building, with the file:line:column errors
// of bad input (analysis/csv.hpp, analysis/dataset.hpp).
#include <gtest/gtest.h>

#include "analysis/csv.hpp"
#include "analysis/dataset.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis {
namespace {

class CsvTest : public testing::HeritageTest {};

TEST_F(CsvTest, ParsesQuotedFieldsEscapesAndCrlf) {
  auto t = parse_csv("a,b,c\r\n1,\"x, y\",\"he said \"\"hi\"\"\"\r\n2,\"multi\nline\",\r\n", "f.csv");
  ASSERT_TRUE(t.ok()) << t.error().message();
  ASSERT_EQ(t->rows(), 2u);
  EXPECT_EQ(t->cell(0, 1), "x, y");
  EXPECT_EQ(t->cell(0, 2), "he said \"hi\"");
  EXPECT_EQ(t->cell(1, 1), "multi\nline");
  EXPECT_EQ(t->cell(1, 2), "");
  EXPECT_EQ(t->line(0), 2u);
  EXPECT_EQ(t->line(1), 3u);
}

TEST_F(CsvTest, TableSurvivesAMove) {
  auto t = parse_csv("a\nx\n", "f.csv");
  ASSERT_TRUE(t.ok());
  CsvTable moved = std::move(*t);
  EXPECT_EQ(moved.cell(0, 0), "x");
}

TEST_F(CsvTest, RaggedRowIsBadInputNamingTheLine) {
  auto t = parse_csv("a,b\n1,2\n3\n", "f.csv");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().exit_code(), 2);
  EXPECT_EQ(t.error().message().rfind("f.csv:3:", 0), 0u) << t.error().message();
}

TEST_F(CsvTest, UnterminatedQuoteIsBadInput) {
  auto t = parse_csv("a,b\n1,\"open\n", "f.csv");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message().find("f.csv:2:2"), std::string::npos) << t.error().message();
}

TEST_F(CsvTest, MissingValuesAreDroppedAndCounted) {
  auto t = parse_csv("s,g,y\n1,a,1.5\n2,a,NA\n3,b,\n4,b,2\n5,,3\n", "f.csv");
  ASSERT_TRUE(t.ok());
  DatasetSpec spec{"y", "s", {"g"}, std::nullopt, NumericInput::exact_decimal};
  auto ds = dataset_from_csv(*t, spec);
  ASSERT_TRUE(ds.ok()) << ds.error().message();
  EXPECT_EQ(ds->rows(), 2u);
  EXPECT_EQ(ds->dropped_missing, 3u);
  EXPECT_EQ(ds->between[0].levels, (std::vector<std::string>{"a", "b"}));
  EXPECT_DOUBLE_EQ(ds->dv[0] + ds->dv_offset, 1.5);
  EXPECT_DOUBLE_EQ(ds->dv[1] + ds->dv_offset, 2.0);
}

TEST_F(CsvTest, MissingColumnIsBadInputNamingIt) {
  auto t = parse_csv("s,g,y\n1,a,1\n", "f.csv");
  ASSERT_TRUE(t.ok());
  DatasetSpec spec{"tct", "s", {"g"}, std::nullopt, NumericInput::exact_decimal};
  auto ds = dataset_from_csv(*t, spec);
  ASSERT_FALSE(ds.ok());
  EXPECT_EQ(ds.error().exit_code(), 2);
  EXPECT_EQ(ds.error().message().rfind("f.csv:tct:", 0), 0u) << ds.error().message();
}

TEST_F(CsvTest, NonNumericValueNamesLineAndColumn) {
  for (NumericInput input : {NumericInput::exact_decimal, NumericInput::plain_double}) {
    auto t = parse_csv("s,g,y\n1,a,1\n2,b,4.2kg\n", "f.csv");
    ASSERT_TRUE(t.ok());
    DatasetSpec spec{"y", "s", {"g"}, std::nullopt, input};
    auto ds = dataset_from_csv(*t, spec);
    ASSERT_FALSE(ds.ok());
    EXPECT_EQ(ds.error().message().rfind("f.csv:3:3:", 0), 0u) << ds.error().message();
    EXPECT_NE(ds.error().message().find("4.2kg"), std::string::npos);
  }
}

TEST_F(CsvTest, FactorLevelsAreSortedAsRSortsThem) {
  auto t = parse_csv("g,y\nzeta,1\nalpha,2\nmid,3\nalpha,4\n", "f.csv");
  ASSERT_TRUE(t.ok());
  DatasetSpec spec{"y", std::nullopt, {"g"}, std::nullopt, NumericInput::plain_double};
  auto ds = dataset_from_csv(*t, spec);
  ASSERT_TRUE(ds.ok());
  EXPECT_EQ(ds->between[0].levels, (std::vector<std::string>{"alpha", "mid", "zeta"}));
  EXPECT_EQ(ds->between[0].codes, (std::vector<std::uint32_t>{2, 0, 1, 0}));
}

}  // namespace
}  // namespace heritage::analysis
