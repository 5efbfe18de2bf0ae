// analysis::Dataset: long-format data (one row per observation) with a
// numeric dependent variable, any number of between-subjects and
// within-subjects factors and an optional subject factor. Built from a CSV
// table, or by the study layer from a study database (study/dataset). The dependent variable
// is held either exactly centred (exact-decimal input) or as parsed doubles.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/csv.hpp"
#include "common/result.hpp"

namespace heritage::analysis {

enum class NumericInput {
  exact_decimal,  // parse the text exactly, remove a common decimal offset, then round once
  plain_double,   // std::from_chars straight to double
};

// A categorical design column; codes[i] indexes levels, which are sorted
// (as R sorts factor levels) unless a protocol gives their order.
struct Factor {
  std::string name;
  std::vector<std::string> levels;
  std::vector<std::uint32_t> codes;
};

// The subject column: codes[i] is row i's subject, and each subject's
// identifier is kept as written, packed into one buffer (a million ids take
// 12 MB instead of 32 MB of std::string). From a CSV the subjects are
// numbered in order of first appearance.
struct SubjectIds {
  std::string name;
  std::vector<std::uint32_t> codes;
  std::string ids_text;                 // every identifier, back to back
  std::vector<std::uint32_t> ids_end;   // identifier k ends at ids_end[k] in ids_text

  size_t size() const { return ids_end.size(); }
  std::string_view id(size_t k) const {
    const std::uint32_t begin = k == 0 ? 0 : ids_end[k - 1];
    return std::string_view(ids_text).substr(begin, ids_end[k] - begin);
  }
  void add_id(std::string_view id);  // the next subject code's identifier
};

struct Dataset {
  std::string source;                  // the file or database the data came from (for messages)
  std::string dv_name;
  std::vector<double> dv;              // value - dv_offset for every row (never NaN: missing rows are dropped)
  double dv_offset = 0.0;              // add back to recover the data (means)
  std::string dv_offset_text = "0";    // the offset as exact decimal text ("0" for plain input)
  bool dv_exact = false;               // true when every value went through exact centring without rounding
  NumericInput input = NumericInput::exact_decimal;
  std::vector<Factor> between;         // any number (the ANOVA crosses them all)
  std::vector<Factor> within;          // any number; needs `subject`
  std::optional<SubjectIds> subject;
  std::vector<std::uint32_t> lines;    // source line of each row (0 when not from a file)
  size_t dropped_missing = 0;          // rows dropped because the dv or a factor was missing

  size_t rows() const { return dv.size(); }
};

struct DatasetSpec {
  std::string dv;
  std::optional<std::string> subject;
  std::vector<std::string> between;
  std::vector<std::string> within;
  NumericInput input = NumericInput::exact_decimal;
};

// Bad input: a named column that is not in the header, a column named in two
// roles, a dv cell that is not a number (file:line:column), or no rows left.
common::Result<Dataset> dataset_from_csv(const CsvTable& table, const DatasetSpec& spec);

// Builds a factor from level names given row by row (levels sorted).
Factor make_factor(std::string name, const std::vector<std::string>& values);
// Builds a subject column from identifiers given row by row (sorted too).
SubjectIds make_subject_ids(std::string name, const std::vector<std::string>& values);

}  // namespace heritage::analysis
