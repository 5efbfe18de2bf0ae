#include "analysis/dataset.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numeric>
#include <span>
#include <string_view>

#include "analysis/bulk_memory.hpp"
#include "analysis/decimal.hpp"
#include "common/check.hpp"

namespace heritage::analysis {

namespace {

constexpr std::uint32_t kNoCode = std::numeric_limits<std::uint32_t>::max();

// Codes by first appearance, then renumbered so that levels are sorted.
// Few levels (a design factor) are found by a linear scan; many (a subject
// column of a million rows) by an open-addressing hash table sized from the
// share of new levels seen so far, so that it rarely grows.
class FactorBuilder {
 public:
  explicit FactorBuilder(size_t rows) : rows_(rows) { reserve_bulk(codes_, rows); }

  void add(std::string_view v) {
    if (slots_.empty()) {
      for (std::uint32_t i = 0; i < levels_.size(); ++i)
        if (levels_[i] == v) {
          codes_.push_back(i);
          return;
        }
      levels_.push_back(v);
      codes_.push_back(static_cast<std::uint32_t>(levels_.size() - 1));
      if (levels_.size() > kLinearLimit) start_hashing();
      return;
    }
    const std::uint64_t h = hash(v);
    const auto tag = static_cast<std::uint32_t>(h >> 32);
    const std::uint64_t mask = slots_.size() - 1;
    for (std::uint64_t i = tag & mask;; i = (i + 1) & mask) {
      const std::uint64_t slot = slots_[i];
      if (slot == kEmpty) {
        const auto index = static_cast<std::uint32_t>(levels_.size());
        levels_.push_back(v);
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

  // Subject identifiers in order of first appearance.
  SubjectIds finish_ids(std::string name) {
    SubjectIds ids;
    ids.name = std::move(name);
    size_t bytes = 0;
    for (auto l : levels_) bytes += l.size();
    reserve_bulk(ids.ids_text, bytes);
    reserve_bulk(ids.ids_end, levels_.size());
    for (auto l : levels_) ids.add_id(l);
    ids.codes = std::move(codes_);
    return ids;
  }

  // Levels in lexicographic order, as R's factor().
  Factor finish(std::string name) {
    Factor f;
    f.name = std::move(name);
    f.levels.reserve(levels_.size());
    std::vector<std::uint32_t> order(levels_.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return levels_[a] < levels_[b]; });
    std::vector<std::uint32_t> remap(levels_.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) {
      remap[order[i]] = i;
      f.levels.emplace_back(levels_[order[i]]);
    }
    for (auto& c : codes_) c = remap[c];
    f.codes = std::move(codes_);
    return f;
  }

 private:
  static constexpr size_t kLinearLimit = 16;
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // (tag << 32 | index) never reaches it

  // Eight bytes at a time, then MurmurHash3's finaliser; the table's slot and
  // its tag both come from the upper half, so growing needs no stored hashes.
  static std::uint64_t hash(std::string_view v) {
    constexpr std::uint64_t k = 0x9e3779b97f4a7c15ull;
    std::uint64_t h = v.size() * k;
    const char* p = v.data();
    size_t n = v.size();
    for (; n >= 8; p += 8, n -= 8) {
      std::uint64_t w;
      std::memcpy(&w, p, 8);
      h = (h ^ w) * k;
      h ^= h >> 29;
    }
    if (n > 0) {
      std::uint64_t w = 0;
      std::memcpy(&w, p, n);
      h = (h ^ w) * k;
    }
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ull;
    h ^= h >> 33;
    return h;
  }

  void start_hashing() {
    // Expect the share of new levels among the rows seen so far to hold.
    const size_t seen = codes_.size();
    const size_t expected = rows_ / seen * levels_.size();
    size_t n = size_t{1} << 10;
    while (n < 2 * expected) n *= 2;
    reserve_bulk(levels_, std::min(expected, rows_));
    rehash(n);
  }

  void rehash(size_t n) {
    std::vector<std::uint64_t> slots;
    reserve_bulk(slots, n);
    slots.assign(n, kEmpty);
    const std::uint64_t mask = n - 1;
    for (std::uint32_t i = 0; i < levels_.size(); ++i) {
      const auto tag = static_cast<std::uint32_t>(hash(levels_[i]) >> 32);
      std::uint64_t k = tag & mask;
      while (slots[k] != kEmpty) k = (k + 1) & mask;
      slots[k] = (static_cast<std::uint64_t>(tag) << 32) | i;
    }
    slots_ = std::move(slots);
  }

  size_t rows_;
  std::vector<std::string_view> levels_;
  std::vector<std::uint32_t> codes_;
  std::vector<std::uint64_t> slots_;  // hash tag << 32 | level index
};

// Subject identifiers that are a common prefix and a number ("P0000123",
// "17", "S-042"), where the number alone tells the ids apart (every number
// has the same width, or none has a leading zero), and whose numbers are
// dense: coded by a direct table over the numbers, with no hashing and no
// string comparison. nullopt when the column is not like that.
std::optional<SubjectIds> numbered_ids(const CsvTable& table, std::span<const std::uint32_t> rows, size_t col,
                                       std::string name) {
  struct Id {
    std::string_view prefix;
    std::uint64_t number = 0;
    size_t width = 0;
  };
  auto split = [](std::string_view v) -> std::optional<Id> {
    size_t d = v.size();
    while (d > 0 && v[d - 1] >= '0' && v[d - 1] <= '9') --d;
    const size_t width = v.size() - d;
    if (width == 0 || width > 18) return std::nullopt;
    Id id{v.substr(0, d), 0, width};
    for (size_t i = d; i < v.size(); ++i) id.number = id.number * 10 + static_cast<unsigned>(v[i] - '0');
    return id;
  };
  if (rows.empty()) return std::nullopt;
  const auto first = split(trim_cell(table.cell(rows[0], col)));
  if (!first) return std::nullopt;
  bool same_width = true, canonical = true;
  std::uint64_t lo = first->number, hi = first->number;
  for (std::uint32_t r : rows) {
    const std::string_view cell = trim_cell(table.cell(r, col));
    const auto id = split(cell);
    if (!id || id->prefix != first->prefix) return std::nullopt;
    same_width = same_width && id->width == first->width;
    canonical = canonical && (id->width == 1 || cell[cell.size() - id->width] != '0');
    if (!same_width && !canonical) return std::nullopt;
    lo = std::min(lo, id->number);
    hi = std::max(hi, id->number);
  }
  if (hi - lo > 2 * rows.size() + 1024) return std::nullopt;  // sparse: the hash table is smaller

  std::vector<std::uint32_t> code_of;
  reserve_bulk(code_of, hi - lo + 1);
  code_of.assign(hi - lo + 1, kNoCode);
  SubjectIds ids;
  ids.name = std::move(name);
  reserve_bulk(ids.codes, rows.size());
  for (std::uint32_t r : rows) {
    const std::string_view cell = trim_cell(table.cell(r, col));
    std::uint64_t number = 0;
    for (size_t i = first->prefix.size(); i < cell.size(); ++i)
      number = number * 10 + static_cast<unsigned>(cell[i] - '0');
    std::uint32_t& code = code_of[number - lo];
    if (code == kNoCode) {
      if (ids.ids_end.empty()) {
        // At most one id per row, each no longer than the longest possible.
        reserve_bulk(ids.ids_end, std::min(rows.size(), static_cast<size_t>(hi - lo + 1)));
        reserve_bulk(ids.ids_text, ids.ids_end.capacity() * (first->prefix.size() + 19));
      }
      code = static_cast<std::uint32_t>(ids.size());
      ids.add_id(cell);
    }
    ids.codes.push_back(code);
  }
  return ids;
}

}  // namespace

void SubjectIds::add_id(std::string_view id) {
  CHECK_LE(ids_text.size() + id.size(), std::numeric_limits<std::uint32_t>::max());
  ids_text.append(id);
  ids_end.push_back(static_cast<std::uint32_t>(ids_text.size()));
}

Factor make_factor(std::string name, const std::vector<std::string>& values) {
  FactorBuilder b(values.size());
  for (const auto& v : values) b.add(v);
  return b.finish(std::move(name));
}

SubjectIds make_subject_ids(std::string name, const std::vector<std::string>& values) {
  Factor f = make_factor(std::move(name), values);
  SubjectIds ids;
  ids.name = std::move(f.name);
  for (const auto& l : f.levels) ids.add_id(l);
  ids.codes = std::move(f.codes);
  return ids;
}

common::Result<Dataset> dataset_from_csv(const CsvTable& table, const DatasetSpec& spec) {
  auto find = [&](const std::string& name, const char* role) -> common::Result<size_t> {
    if (auto c = table.column(name)) return *c;
    return common::bad_input(table.file(), name, std::string("no column named '") + name + "' in the header (" +
                                                     role + ")");
  };
  auto dv_col = find(spec.dv, "--dv");
  if (!dv_col) return dv_col.error();
  std::vector<size_t> factor_cols;  // between..., within..., subject
  std::vector<std::string> roles;
  auto add = [&](const std::string& name, const char* role) -> common::Status {
    auto c = find(name, role);
    if (!c) return c.error();
    for (size_t i = 0; i < factor_cols.size(); ++i)
      if (factor_cols[i] == *c)
        return common::bad_input(table.file(), name,
                                 "column '" + name + "' is named twice (" + roles[i] + " and " + role + ")");
    if (*c == *dv_col) return common::bad_input(table.file(), name, "column '" + name + "' is the --dv column");
    factor_cols.push_back(*c);
    roles.emplace_back(role);
    return {};
  };
  for (const auto& b : spec.between)
    if (auto st = add(b, "--between"); !st) return st.error();
  for (const auto& w : spec.within)
    if (auto st = add(w, "--within"); !st) return st.error();
  if (spec.subject)
    if (auto st = add(*spec.subject, "--subject"); !st) return st.error();

  const size_t n = table.rows();
  // Rows kept: dv present and every factor present.
  std::vector<std::uint32_t> keep;
  reserve_bulk(keep, n);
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
  auto out_of_range = [&](std::uint32_t r, std::string_view cell) {
    return common::bad_input(table.file(), std::to_string(table.line(r)) + ":" + std::to_string(*dv_col + 1),
                             "column '" + spec.dv + "' value '" + std::string(cell) +
                                 "' is outside the range of a double (about 1.8e308)");
  };
  reserve_bulk(ds.lines, keep.size());
  for (std::uint32_t r : keep) ds.lines.push_back(table.line(r));
  if (spec.input == NumericInput::exact_decimal) {
    std::vector<Decimal> parsed;
    reserve_bulk(parsed, keep.size());
    for (std::uint32_t r : keep) {
      const std::string_view cell = trim_cell(table.cell(r, *dv_col));
      auto d = parse_decimal(cell);
      if (!d) return not_number(r, cell);
      if (!std::isfinite(d->to_double()))
        return out_of_range(r, cell);
      parsed.push_back(*d);
    }
    CentredColumn centred = centre_exactly(std::span<const Decimal>(parsed));
    ds.dv = std::move(centred.values);
    ds.dv_offset = centred.offset_value;
    ds.dv_offset_text = centred.offset.to_string();
    ds.dv_exact = centred.exact;
  } else {
    reserve_bulk(ds.dv, keep.size());
    ds.dv.resize(keep.size());
    for (size_t i = 0; i < keep.size(); ++i) {
      std::string_view cell = trim_cell(table.cell(keep[i], *dv_col));
      if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
      double v = 0.0;
      const auto res = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      if (res.ec == std::errc::result_out_of_range && res.ptr == cell.data() + cell.size()) {
        // Overflow is bad input; an underflow (1e-400) is a tiny number, as strtod rounds it.
        v = std::strtod(std::string(cell).c_str(), nullptr);
        if (!std::isfinite(v)) return out_of_range(keep[i], cell);
        ds.dv[i] = v;
        continue;
      }
      if (res.ec == std::errc() && !std::isfinite(v)) return out_of_range(keep[i], cell);
      if (res.ec != std::errc() || res.ptr != cell.data() + cell.size())
        return not_number(keep[i], table.cell(keep[i], *dv_col));
      ds.dv[i] = v;
    }
  }

  auto builder = [&](size_t col) {
    FactorBuilder b(keep.size());
    for (std::uint32_t r : keep) b.add(trim_cell(table.cell(r, col)));
    return b;
  };
  size_t k = 0;
  for (const auto& b : spec.between) ds.between.push_back(builder(factor_cols[k++]).finish(b));
  for (const auto& w : spec.within) ds.within.push_back(builder(factor_cols[k++]).finish(w));
  if (spec.subject) {
    const size_t col = factor_cols[k++];
    auto numbered = numbered_ids(table, keep, col, *spec.subject);
    ds.subject = numbered ? std::move(*numbered) : builder(col).finish_ids(*spec.subject);
  }
  return ds;
}

}  // namespace heritage::analysis
