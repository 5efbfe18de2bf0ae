#include "analysis/csv.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include "analysis/bulk_memory.hpp"

namespace heritage::analysis {

std::optional<size_t> CsvTable::column(std::string_view name) const {
  for (size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  return std::nullopt;
}

common::Result<CsvTable> parse_csv(std::string text, std::string file_name) {
  CsvTable table;
  table.file_ = std::move(file_name);
  table.buffer_ = std::make_unique<std::string>(std::move(text));
  const std::string& s = *table.buffer_;
  if (s.size() >= CsvTable::kInArena)
    return common::bad_input(table.file_, "", "the file is larger than 2 GiB, which this reader does not support");
  using Span = CsvTable::Span;
  auto view = [&](const Span& c) {
    return (c.begin & CsvTable::kInArena)
               ? std::string_view(table.unescaped_.data() + (c.begin & ~CsvTable::kInArena), c.size)
               : std::string_view(s.data() + c.begin, c.size);
  };
  size_t pos = 0;
  if (s.size() >= 3 && static_cast<unsigned char>(s[0]) == 0xEF && static_cast<unsigned char>(s[1]) == 0xBB &&
      static_cast<unsigned char>(s[2]) == 0xBF)
    pos = 3;
  {
    // Reserve from the line count, so that a large file is not re-copied as it grows.
    size_t lines = 0;
    for (const char* q = s.data(); (q = static_cast<const char*>(std::memchr(q, '\n', static_cast<size_t>(s.data() + s.size() - q)))); ++q)
      ++lines;
    reserve_bulk(table.lines_, lines + 1);
  }
  bool special[256] = {};
  special[static_cast<unsigned char>(',')] = special[static_cast<unsigned char>('\n')] =
      special[static_cast<unsigned char>('\r')] = true;
  std::uint32_t line = 1;
  std::vector<Span> row;
  size_t expected = 0;
  bool have_header = false;
  const size_t n = s.size();

  while (pos < n) {
    const std::uint32_t row_line = line;
    row.clear();
    // Data rows go straight into the table; the header row into `row`.
    std::vector<Span>& out = have_header ? table.cells_ : row;
    const size_t base = out.size();
    // Skip blank lines between records.
    if (s[pos] == '\n' || (s[pos] == '\r' && pos + 1 < n && s[pos + 1] == '\n')) {
      pos += s[pos] == '\r' ? 2 : 1;
      ++line;
      continue;
    }
    for (;;) {
      if (pos < n && s[pos] == '"') {
        const std::uint32_t quote_line = line;
        const size_t start = ++pos;
        bool escaped = false;
        for (;;) {
          if (pos >= n)
            return common::bad_input(table.file_, std::to_string(quote_line) + ":" + std::to_string((out.size() - base) + 1),
                                     "unterminated quoted field");
          if (s[pos] == '"') {
            if (pos + 1 < n && s[pos + 1] == '"') {
              escaped = true;
              pos += 2;
              continue;
            }
            break;
          }
          if (s[pos] == '\n') ++line;
          ++pos;
        }
        const std::string_view raw(s.data() + start, pos - start);
        ++pos;  // closing quote
        if (escaped) {
          const size_t at = table.unescaped_.size();
          for (size_t i = 0; i < raw.size(); ++i) {
            table.unescaped_.push_back(raw[i]);
            if (raw[i] == '"') ++i;
          }
          out.push_back(Span{static_cast<std::uint32_t>(at) | CsvTable::kInArena,
                             static_cast<std::uint32_t>(table.unescaped_.size() - at)});
        } else {
          out.push_back(Span{static_cast<std::uint32_t>(start), static_cast<std::uint32_t>(raw.size())});
        }
        if (pos < n && s[pos] != ',' && s[pos] != '\n' && s[pos] != '\r')
          return common::bad_input(table.file_, std::to_string(line) + ":" + std::to_string(out.size() - base),
                                   "text after a closing quote");
      } else {
        const size_t start = pos;
        while (pos < n && !special[static_cast<unsigned char>(s[pos])]) ++pos;
        out.push_back(Span{static_cast<std::uint32_t>(start), static_cast<std::uint32_t>(pos - start)});
      }
      if (pos < n && s[pos] == ',') {
        ++pos;
        continue;
      }
      if (pos < n && s[pos] == '\r') ++pos;
      if (pos < n && s[pos] == '\n') ++pos;
      ++line;
      break;
    }
    if (!have_header) {
      for (const auto& v : row) table.header_.emplace_back(trim_cell(view(v)));
      expected = row.size();
      // Every cell but the file's last ends at a byte of its own (a comma or a
      // line end), so no file holds more than size + 1 cells: a wide header
      // over many blank lines must not reserve rows x columns.
      reserve_bulk(table.cells_, std::min(table.lines_.capacity() * expected, n + 1));
      have_header = true;
      continue;
    }
    if (out.size() - base != expected)
      return common::bad_input(table.file_, std::to_string(row_line),
                               "row has " + std::to_string(out.size() - base) + " fields but the header has " +
                                   std::to_string(expected));
    table.lines_.push_back(row_line);
  }
  if (!have_header) return common::bad_input(table.file_, "1", "the file is empty (no header row)");
  return table;
}

common::Result<CsvTable> read_csv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return common::bad_input(path.string(), "", "cannot open the file");
  std::string text;
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size > 0) {
    reserve_bulk(text, static_cast<size_t>(size));
    text.resize(static_cast<size_t>(size));
    in.seekg(0);
    in.read(text.data(), size);
  }
  if (!in && !in.eof()) return common::failure(path.string(), "", "read error");
  return parse_csv(std::move(text), path.string());
}

}  // namespace heritage::analysis
