// An RFC 4180 CSV table held in memory: a header row, quoted fields (with ""
// escapes and embedded newlines), CRLF or LF line ends. Cells are views into
// the table's own buffer; each row remembers its source line so that errors
// can name file:line:column. It does not interpret cells (see dataset.hpp).
#pragma once

#include <cstdint>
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
  std::string_view cell(size_t row, size_t col) const {
    const Span& c = cells_[row * header_.size() + col];
    return (c.begin & kInArena) ? std::string_view(unescaped_.data() + (c.begin & ~kInArena), c.size)
                                : std::string_view(buffer_->data() + c.begin, c.size);
  }
  std::uint32_t line(size_t row) const { return lines_[row]; }  // 1-based source line of the row
  std::optional<size_t> column(std::string_view name) const;    // index of a header name

  friend common::Result<CsvTable> parse_csv(std::string text, std::string file_name);

 private:
  std::string file_;
  std::vector<std::string> header_;
  // A cell as an offset into the buffer, or (top bit set) into unescaped_:
  // 8 bytes a cell, so that a million-row file stays small.
  struct Span {
    std::uint32_t begin = 0;
    std::uint32_t size = 0;
  };
  static constexpr std::uint32_t kInArena = 0x80000000u;

  std::vector<Span> cells_;  // row-major
  std::vector<std::uint32_t> lines_;
  std::unique_ptr<std::string> buffer_;  // the file's text
  std::string unescaped_;                // quoted fields that contained "", unescaped, back to back
};

// Parses text (file_name is only used in messages). Bad input: a ragged row,
// an unterminated quote, text after a closing quote, or no header.
common::Result<CsvTable> parse_csv(std::string text, std::string file_name);
common::Result<CsvTable> read_csv(const std::filesystem::path& path);

// The cell without leading and trailing spaces and tabs.
inline std::string_view trim_cell(std::string_view cell) {
  while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t')) cell.remove_prefix(1);
  while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t')) cell.remove_suffix(1);
  return cell;
}

// True for the cells that mean "missing": empty (after trimming spaces) or NA.
inline bool is_missing_cell(std::string_view cell) {
  cell = trim_cell(cell);
  return cell.empty() || cell == "NA";
}

}  // namespace heritage::analysis
