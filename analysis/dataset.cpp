#include "analysis/dataset.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <string_view>
#include <unordered_map>

#include "analysis/decimal.hpp"

namespace heritage::analysis {

namespace {

// Codes by first appearance, then renumbered so that levels are sorted.
struct FactorBuilder {
  std::unordered_map<std::string_view, std::uint32_t> index;
  std::vector<std::string_view> levels;
  std::vector<std::uint32_t> codes;

  explicit FactorBuilder(size_t rows) {
    codes.reserve(rows);
    index.reserve(64);
  }
  void add(std::string_view v) {
    auto [it, inserted] = index.try_emplace(v, static_cast<std::uint32_t>(levels.size()));
    if (inserted) levels.push_back(v);
    codes.push_back(it->second);
  }
  Factor finish(std::string name) {
    std::vector<std::uint32_t> order(levels.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return levels[a] < levels[b]; });
    std::vector<std::uint32_t> remap(levels.size());
    Factor f;
    f.name = std::move(name);
    for (std::uint32_t i = 0; i < order.size(); ++i) {
      remap[order[i]] = i;
      f.levels.emplace_back(levels[order[i]]);
    }
    f.codes.resize(codes.size());
    for (size_t i = 0; i < codes.size(); ++i) f.codes[i] = remap[codes[i]];
    return f;
  }
};

}  // namespace

Factor make_factor(std::string name, const std::vector<std::string>& values) {
  FactorBuilder b(values.size());
  for (const auto& v : values) b.add(v);
  return b.finish(std::move(name));
}

common::Result<Dataset> dataset_from_csv(const CsvTable& table, const DatasetSpec& spec) {
  auto find = [&](const std::string& name, const char* role) -> common::Result<size_t> {
    if (auto c = table.column(name)) return *c;
    return common::bad_input(table.file(), name, std::string("no column named '") + name + "' in the header (" +
                                                     role + ")");
  };
  auto dv_col = find(spec.dv, "--dv");
  if (!dv_col) return dv_col.error();
  std::vector<size_t> factor_cols;  // between..., within, subject
  for (const auto& b : spec.between) {
    auto c = find(b, "--between");
    if (!c) return c.error();
    factor_cols.push_back(*c);
  }
  if (spec.within) {
    auto c = find(*spec.within, "--within");
    if (!c) return c.error();
    factor_cols.push_back(*c);
  }
  if (spec.subject) {
    auto c = find(*spec.subject, "--subject");
    if (!c) return c.error();
    factor_cols.push_back(*c);
  }

  const size_t n = table.rows();
  // Rows kept: dv present and every factor present.
  std::vector<std::uint32_t> keep;
  keep.reserve(n);
  for (size_t r = 0; r < n; ++r) {
    bool ok = !is_missing_cell(table.cell(r, *dv_col));
    for (size_t c : factor_cols) ok = ok && !is_missing_cell(table.cell(r, c));
    if (ok) keep.push_back(static_cast<std::uint32_t>(r));
  }
  Dataset ds;
  ds.source = table.file();
  ds.dv_name = spec.dv;
  ds.input = spec.input;
  ds.dropped_missing = n - keep.size();
  if (keep.empty()) return common::bad_input(table.file(), spec.dv, "no rows with a value in every named column");

  auto not_number = [&](std::uint32_t r, std::string_view cell) {
    return common::bad_input(table.file(), std::to_string(table.line(r)) + ":" + std::to_string(*dv_col + 1),
                             "column '" + spec.dv + "' value '" + std::string(cell) + "' is not a number");
  };
  ds.lines.resize(keep.size());
  for (size_t i = 0; i < keep.size(); ++i) ds.lines[i] = table.line(keep[i]);
  if (spec.input == NumericInput::exact_decimal) {
    std::vector<std::optional<Decimal>> parsed(keep.size());
    for (size_t i = 0; i < keep.size(); ++i) {
      const std::string_view cell = trim_cell(table.cell(keep[i], *dv_col));
      parsed[i] = parse_decimal(cell);
      if (!parsed[i]) return not_number(keep[i], cell);
    }
    CentredColumn centred = centre_exactly(parsed);
    ds.dv = std::move(centred.values);
    ds.dv_offset = centred.offset_value;
    ds.dv_offset_text = centred.offset.to_string();
    ds.dv_exact = centred.exact;
  } else {
    ds.dv.resize(keep.size());
    for (size_t i = 0; i < keep.size(); ++i) {
      std::string_view cell = trim_cell(table.cell(keep[i], *dv_col));
      if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
      double v = 0.0;
      const auto res = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      if (res.ec != std::errc() || res.ptr != cell.data() + cell.size() || !std::isfinite(v))
        return not_number(keep[i], table.cell(keep[i], *dv_col));
      ds.dv[i] = v;
    }
    ds.dv_offset_text = "0";
  }

  auto build = [&](size_t col, const std::string& name) {
    FactorBuilder b(keep.size());
    for (std::uint32_t r : keep) b.add(trim_cell(table.cell(r, col)));
    return b.finish(name);
  };
  size_t k = 0;
  for (const auto& b : spec.between) ds.between.push_back(build(factor_cols[k++], b));
  if (spec.within) ds.within = build(factor_cols[k++], *spec.within);
  if (spec.subject) ds.subject = build(factor_cols[k++], *spec.subject);
  return ds;
}

}  // namespace heritage::analysis
