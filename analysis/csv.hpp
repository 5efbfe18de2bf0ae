// An RFC 4180 CSV table held in memory: a header row, quoted fields (with ""
// escapes and embedded newlines), CRLF or LF line ends. Cells are views into
// the table's own buffer; each row remembers its source line so that errors
// can name file:line:column. It does not interpret cells (see dataset.hpp).
#pragma once

#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.hpp"

namespace heritage::analysis {

class CsvTable {
 public:
  const std::string& file() const { return file_; }
  const std::vector<std::string>& header() const { return header_; }
  size_t rows() const { return lines_.size(); }
  size_t columns() const { return header_.size(); }
  std::string_view cell(size_t row, size_t col) const { return cells_[row * header_.size() + col]; }
  std::uint32_t line(size_t row) const { return lines_[row]; }  // 1-based source line of the row
  std::optional<size_t> column(std::string_view name) const;    // index of a header name

  friend common::Result<CsvTable> parse_csv(std::string text, std::string file_name);

 private:
  std::string file_;
  std::vector<std::string> header_;
  std::vector<std::string_view> cells_;  // row-major
  std::vector<std::uint32_t> lines_;
  std::unique_ptr<std::string> buffer_;  // owns the text the views point into
  std::deque<std::string> unescaped_;    // owns quoted fields that contained ""
};

// Parses text (file_name is only used in messages). Bad input: a ragged row,
// an unterminated quote, text after a closing quote, or no header.
common::Result<CsvTable> parse_csv(std::string text, std::string file_name);
common::Result<CsvTable> read_csv(const std::filesystem::path& path);

// True for the cells that mean "missing": empty (after trimming spaces) or NA.
bool is_missing_cell(std::string_view cell);
// The cell without leading and trailing spaces and tabs.
std::string_view trim_cell(std::string_view cell);

}  // namespace heritage::analysis
