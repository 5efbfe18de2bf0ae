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

// Found while writing fuzz/csv_fuzz.cpp (by reading the reservation, then
// confirmed on fuzz_csv): the cell reservation was rows x header columns, so
// 2 MiB of commas and blank lines asked for 8 TiB (ASan: allocation-size-too-big;
// a release build: std::bad_alloc).
TEST_F(CsvTest, WideHeaderOverBlankLinesReservesOnlyWhatTheFileHolds) {
  const size_t n = size_t{1} << 20;
  auto t = parse_csv(std::string(n, ',') + "\n" + std::string(n, '\n'), "wide.csv");
  ASSERT_TRUE(t.ok()) << t.error().message();
  EXPECT_EQ(t->columns(), n + 1);
  EXPECT_EQ(t->rows(), 0u);
}

// Found by fuzz/csv_fuzz.cpp (the crash input reduced): a quoted dependent
// variable cell with a line break is refused on one line.
TEST_F(CsvTest, NonNumberWithALineBreakIsRefusedOnOneLine) {
  auto t = parse_csv("s,g,y\nS1,a,\"he\nline said \"\"hi\"\"\"\nS2,b,2\n", "f.csv");
  ASSERT_TRUE(t.ok()) << t.error().message();
  DatasetSpec spec;
  spec.dv = "y";
  spec.subject = "s";
  spec.between = {"g"};
  auto ds = dataset_from_csv(*t, spec);
  ASSERT_FALSE(ds.ok());
  EXPECT_EQ(ds.error().exit_code(), 2);
  EXPECT_EQ(ds.error().message().find('\n'), std::string::npos) << ds.error().message();
  EXPECT_NE(ds.error().message().find("he\\nline"), std::string::npos) << ds.error().message();
}

TEST_F(CsvTest, UnterminatedQuoteIsBadInput) {
  auto t = parse_csv("a,b\n1,\"open\n", "f.csv");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message().find("f.csv:2:2"), std::string::npos) << t.error().message();
}

TEST_F(CsvTest, MissingValuesAreDroppedAndCounted) {
  auto t = parse_csv("s,g,y\n1,a,1.5\n2,a,NA\n3,b,\n4,b,2\n5,,3\n", "f.csv");
  ASSERT_TRUE(t.ok());
  DatasetSpec spec{"y", "s", {"g"}, {}, NumericInput::exact_decimal};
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
  DatasetSpec spec{"tct", "s", {"g"}, {}, NumericInput::exact_decimal};
  auto ds = dataset_from_csv(*t, spec);
  ASSERT_FALSE(ds.ok());
  EXPECT_EQ(ds.error().exit_code(), 2);
  EXPECT_EQ(ds.error().message().rfind("f.csv:tct:", 0), 0u) << ds.error().message();
}

TEST_F(CsvTest, NonNumericValueNamesLineAndColumn) {
  for (NumericInput input : {NumericInput::exact_decimal, NumericInput::plain_double}) {
    auto t = parse_csv("s,g,y\n1,a,1\n2,b,4.2kg\n", "f.csv");
    ASSERT_TRUE(t.ok());
    DatasetSpec spec{"y", "s", {"g"}, {}, input};
    auto ds = dataset_from_csv(*t, spec);
    ASSERT_FALSE(ds.ok());
    EXPECT_EQ(ds.error().message().rfind("f.csv:3:3:", 0), 0u) << ds.error().message();
    EXPECT_NE(ds.error().message().find("4.2kg"), std::string::npos);
  }
}

TEST_F(CsvTest, FactorLevelsAreSortedAsRSortsThem) {
  auto t = parse_csv("g,y\nzeta,1\nalpha,2\nmid,3\nalpha,4\n", "f.csv");
  ASSERT_TRUE(t.ok());
  DatasetSpec spec{"y", std::nullopt, {"g"}, {}, NumericInput::plain_double};
  auto ds = dataset_from_csv(*t, spec);
  ASSERT_TRUE(ds.ok());
  EXPECT_EQ(ds->between[0].levels, (std::vector<std::string>{"alpha", "mid", "zeta"}));
  EXPECT_EQ(ds->between[0].codes, (std::vector<std::uint32_t>{2, 0, 1, 0}));
}

// Subject ids that are a prefix and a number take a direct table; the others
// a hash table. Either way: codes by first appearance, names kept as written,
// and ids that differ only in leading zeros stay different subjects.
TEST_F(CsvTest, SubjectIdsAreCodedByFirstAppearanceWhateverTheirForm) {
  auto codes_of = [](const std::vector<std::string>& ids) {
    std::string csv = "id,y\n";
    for (const auto& id : ids) csv += id + ",1\n";
    auto t = parse_csv(csv, "ids.csv");
    EXPECT_TRUE(t.ok());
    auto ds = dataset_from_csv(*t, DatasetSpec{"y", "id", {}, {}, NumericInput::exact_decimal});
    EXPECT_TRUE(ds.ok());
    std::vector<std::string> names;
    for (size_t k = 0; k < ds->subject->size(); ++k) names.emplace_back(ds->subject->id(k));
    return Factor{ds->subject->name, names, ds->subject->codes};
  };
  const Factor numbered = codes_of({"P003", "P001", "P003", " P002 ", "P001"});
  EXPECT_EQ(numbered.levels, (std::vector<std::string>{"P003", "P001", "P002"}));
  EXPECT_EQ(numbered.codes, (std::vector<std::uint32_t>{0, 1, 0, 2, 1}));
  const Factor plain = codes_of({"10", "9", "100", "9"});
  EXPECT_EQ(plain.levels, (std::vector<std::string>{"10", "9", "100"}));
  EXPECT_EQ(plain.codes, (std::vector<std::uint32_t>{0, 1, 2, 1}));
  const Factor zeros = codes_of({"P01", "P001", "P1", "P01"});
  EXPECT_EQ(zeros.levels, (std::vector<std::string>{"P01", "P001", "P1"}));
  EXPECT_EQ(zeros.codes, (std::vector<std::uint32_t>{0, 1, 2, 0}));
  const Factor sparse = codes_of({"7", "123456789012", "7"});
  EXPECT_EQ(sparse.levels, (std::vector<std::string>{"7", "123456789012"}));
  EXPECT_EQ(sparse.codes, (std::vector<std::uint32_t>{0, 1, 0}));
  // Many string ids (past the linear scan, through table growth).
  std::vector<std::string> many;
  // appends: GCC 12 -O3 flags "x" + std::string&& as -Wrestrict (a false positive)
  for (int i = 0; i < 5000; ++i) many.push_back(std::string("s").append(std::to_string(i * 7919 % 5000)).append("x"));
  for (int i = 0; i < 5000; ++i) many.push_back(std::string("s").append(std::to_string(i)).append("x"));
  const Factor hashed = codes_of(many);
  ASSERT_EQ(hashed.levels.size(), 5000u);
  for (size_t i = 0; i < many.size(); ++i) ASSERT_EQ(hashed.levels[hashed.codes[i]], many[i]) << i;
  for (size_t i = 0; i < 5000; ++i) ASSERT_EQ(hashed.codes[i], i);
}

}  // namespace
}  // namespace heritage::analysis

namespace heritage::analysis {
namespace {

class CsvRangeTest : public testing::HeritageTest {};

TEST_F(CsvRangeTest, ValueBeyondTheDoubleRangeIsBadInputNamingLineAndColumn) {
  for (NumericInput input : {NumericInput::exact_decimal, NumericInput::plain_double})
    for (const char* value : {"1e400", "-1e400"}) {
      auto t = parse_csv(std::string("s,g,y\n1,a,1\n2,b,2\n3,a,") + value + "\n", "f.csv");
      ASSERT_TRUE(t.ok());
      auto ds = dataset_from_csv(*t, DatasetSpec{"y", "s", {"g"}, {}, input});
      ASSERT_FALSE(ds.ok()) << value;
      EXPECT_EQ(ds.error().exit_code(), 2);
      EXPECT_EQ(ds.error().message().rfind("f.csv:4:3:", 0), 0u) << ds.error().message();
      EXPECT_NE(ds.error().message().find("outside the range of a double"), std::string::npos);
    }
}

TEST_F(CsvRangeTest, AnUnderflowingValueIsATinyNumber) {
  auto t = parse_csv("s,g,y\n1,a,1\n2,b,1e-400\n", "f.csv");
  ASSERT_TRUE(t.ok());
  auto ds = dataset_from_csv(*t, DatasetSpec{"y", "s", {"g"}, {}, NumericInput::plain_double});
  ASSERT_TRUE(ds.ok()) << ds.error().message();
  EXPECT_EQ(ds->dv[1], 0.0);
}

}  // namespace
}  // namespace heritage::analysis
