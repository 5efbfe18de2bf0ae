#include "analysis/dataset.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <string_view>

#include "analysis/decimal.hpp"

namespace heritage::analysis {

namespace {

// Codes by first appearance, then renumbered so that levels are sorted.
// Few levels (a design factor) are found by a linear scan; many (a subject
// column of a million rows) by an open-addressing hash table.
class FactorBuilder {
 public:
  explicit FactorBuilder(size_t rows) { codes_.reserve(rows); }

  void add(std::string_view v) {
    if (slots_.empty()) {
      for (std::uint32_t i = 0; i < levels_.size(); ++i)
        if (levels_[i] == v) {
          codes_.push_back(i);
          return;
        }
      levels_.push_back(v);
      codes_.push_back(static_cast<std::uint32_t>(levels_.size() - 1));
      if (levels_.size() > kLinearLimit) {
        for (auto l : levels_) hashes_.push_back(hash(l));
        rehash(1u << 10);
      }
      return;
    }
    const std::uint64_t h = hash(v);
    const std::uint32_t tag = static_cast<std::uint32_t>(h >> 32);
    const std::uint64_t mask = slots_.size() - 1;
    for (std::uint64_t i = h & mask;; i = (i + 1) & mask) {
      const std::uint64_t slot = slots_[i];
      if (slot == kEmpty) {
        const auto index = static_cast<std::uint32_t>(levels_.size());
        levels_.push_back(v);
        hashes_.push_back(h);
        slots_[i] = (static_cast<std::uint64_t>(tag) << 32) | index;
        codes_.push_back(index);
        if (2 * levels_.size() > slots_.size()) rehash(slots_.size() * 2);
        return;
      }
      // Compare strings only when the stored hash tag matches.
      const auto index = static_cast<std::uint32_t>(slot);
      if (static_cast<std::uint32_t>(slot >> 32) == tag && levels_[index] == v) {
        codes_.push_back(index);
        return;
      }
    }
  }

  // sorted: levels in lexicographic order (as R's factor()); otherwise in
  // order of first appearance (cheaper, used for subject identifiers).
  Factor finish(std::string name, bool sorted = true) {
    Factor f;
    f.name = std::move(name);
    f.levels.reserve(levels_.size());
    if (!sorted) {
      for (auto l : levels_) f.levels.emplace_back(l);
      f.codes = std::move(codes_);
      return f;
    }
    std::vector<std::uint32_t> order(levels_.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return levels_[a] < levels_[b]; });
    std::vector<std::uint32_t> remap(levels_.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) {
      remap[order[i]] = i;
      f.levels.emplace_back(levels_[order[i]]);
    }
    f.codes.resize(codes_.size());
    for (size_t i = 0; i < codes_.size(); ++i) f.codes[i] = remap[codes_[i]];
    return f;
  }

 private:
  static constexpr size_t kLinearLimit = 16;
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // (tag << 32 | index) never reaches it

  static std::uint64_t hash(std::string_view v) {
    std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a, then a final mix
    for (char c : v) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
    return h;
  }

  void rehash(size_t n) {
    slots_.assign(n, kEmpty);
    const std::uint64_t mask = n - 1;
    for (std::uint32_t i = 0; i < levels_.size(); ++i) {
      std::uint64_t k = hashes_[i] & mask;
      while (slots_[k] != kEmpty) k = (k + 1) & mask;
      slots_[k] = ((hashes_[i] >> 32) << 32) | i;
    }
  }

  std::vector<std::string_view> levels_;
  std::vector<std::uint32_t> codes_;
  std::vector<std::uint64_t> hashes_;
  std::vector<std::uint64_t> slots_;  // hash tag << 32 | level index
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
    std::vector<Decimal> parsed(keep.size());
    for (size_t i = 0; i < keep.size(); ++i) {
      const std::string_view cell = trim_cell(table.cell(keep[i], *dv_col));
      auto d = parse_decimal(cell);
      if (!d) return not_number(keep[i], cell);
      parsed[i] = *d;
    }
    CentredColumn centred = centre_exactly(std::span<const Decimal>(parsed));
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
  }

  auto build = [&](size_t col, const std::string& name, bool sorted) {
    FactorBuilder b(keep.size());
    for (std::uint32_t r : keep) b.add(trim_cell(table.cell(r, col)));
    return b.finish(name, sorted);
  };
  size_t k = 0;
  for (const auto& b : spec.between) ds.between.push_back(build(factor_cols[k++], b, true));
  if (spec.within) ds.within = build(factor_cols[k++], *spec.within, true);
  if (spec.subject) ds.subject = build(factor_cols[k++], *spec.subject, false);
  return ds;
}

}  // namespace heritage::analysis
