#include "study/enrollment/allocation.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "study/enrollment/random_stream.hpp"

namespace heritage::study {

namespace {

using common::bad_input;

struct Cell {
  ArmLevels arm;
  int weight = 1;  // product of the ratio entries
};

std::vector<Cell> cells(const Protocol& p) {
  std::vector<Cell> out{Cell{}};
  for (const auto& f : p.between) {
    std::vector<Cell> next;
    for (const auto& c : out)
      for (size_t k = 0; k < f.levels.size(); ++k) {
        Cell n = c;
        n.arm.emplace_back(f.name, f.levels[k]);
        n.weight *= f.ratio[k];
        next.push_back(std::move(n));
      }
    out = std::move(next);
  }
  return out;
}

// One allocation cycle: each cell repeated by its weight.
std::vector<int> cycle_cells(const std::vector<Cell>& cs) {
  std::vector<int> out;
  for (size_t i = 0; i < cs.size(); ++i) out.insert(out.end(), static_cast<size_t>(cs[i].weight), static_cast<int>(i));
  return out;
}

bool matches(const ConditionOverride& ov, const ArmLevels& arm) {
  for (const auto& [factor, level] : ov.where) {
    // (an init-capture: clang 14, the fuzz build's compiler, cannot capture a structured binding)
    const auto it = std::find_if(arm.begin(), arm.end(), [&name = factor](const auto& a) { return a.first == name; });
    if (it == arm.end() || it->second != level) return false;
  }
  return true;
}

// The planned size of the group an override selects from (as the loader computes it).
int planned_group_size(const Protocol& p, const ConditionOverride& ov) {
  double share = 1.0;
  for (const auto& [factor, level] : ov.where) {
    const auto& f = *std::find_if(p.between.begin(), p.between.end(), [&name = factor](const BetweenFactor& b) { return b.name == name; });
    const auto k = static_cast<size_t>(std::find(f.levels.begin(), f.levels.end(), level) - f.levels.begin());
    share *= static_cast<double>(f.ratio[k]) / std::accumulate(f.ratio.begin(), f.ratio.end(), 0);
  }
  return static_cast<int>(share * p.target_n);
}

// Cycles through shuffled copies of `items` (each item once per cycle).
class CycleDrawer {
 public:
  CycleDrawer(std::vector<int> composition, RandomStream rng) : composition_(std::move(composition)), rng_(std::move(rng)) {}
  int next() {
    if (pos_ == current_.size()) {
      current_ = composition_;
      rng_.shuffle(current_);
      pos_ = 0;
    }
    return current_[pos_++];
  }

 private:
  std::vector<int> composition_;
  RandomStream rng_;
  std::vector<int> current_;
  size_t pos_ = 0;
};

std::vector<std::string> gender_strata(const Protocol& p) {
  return p.stratification.by_gender ? std::vector<std::string>{"F", "M", "X"} : std::vector<std::string>{""};
}

}  // namespace

std::vector<std::string> strata(const Protocol& p) {
  std::vector<std::string> out;
  for (const auto& g : gender_strata(p)) {
    if (p.stratification.age_bands.empty()) {
      out.push_back(g.empty() ? "all" : g);
      continue;
    }
    for (const auto& band : p.stratification.age_bands) out.push_back(g.empty() ? band.name : g + "/" + band.name);
  }
  return out;
}

common::Result<std::string> stratum_for(const Protocol& p, char gender, std::optional<int> age_years) {
  if (gender != 'F' && gender != 'M' && gender != 'X') return bad_input("--gender", "", "must be F, M or X");
  if (age_years && (*age_years < 0 || *age_years > 130)) return bad_input("--age", "", "must be between 0 and 130 years");
  std::string g = p.stratification.by_gender ? std::string(1, gender) : std::string();
  if (p.stratification.age_bands.empty()) return g.empty() ? std::string("all") : g;
  if (!age_years) return bad_input("--age", "", "is required: the protocol stratifies by age band");
  for (const auto& band : p.stratification.age_bands)
    if (*age_years >= band.min_years && *age_years <= band.max_years) return g.empty() ? band.name : g + "/" + band.name;
  return bad_input("--age", "", std::to_string(*age_years) + " years is in none of the protocol's age bands");
}

int minimum_rows_per_stratum(const Protocol& p) {
  return static_cast<int>(std::ceil(p.stratification.table_factor * p.target_n - 1e-9));
}

std::vector<std::vector<std::string>> within_orders(const Protocol& p) {
  if (p.within.empty()) {
    std::vector<std::string> tasks;
    for (const auto& t : p.tasks) tasks.push_back(t.within_level);
    return {tasks};
  }
  const auto& f = p.within[0];
  const int k = static_cast<int>(f.levels.size());
  std::vector<std::vector<std::string>> out;
  switch (f.order) {
    case OrderScheme::fixed:
      out.push_back(f.levels);
      break;
    case OrderScheme::counterbalanced: {
      std::vector<int> idx(static_cast<size_t>(k));
      std::iota(idx.begin(), idx.end(), 0);
      do {
        std::vector<std::string> order;
        for (int i : idx) order.push_back(f.levels[static_cast<size_t>(i)]);
        out.push_back(std::move(order));
      } while (std::next_permutation(idx.begin(), idx.end()));
      break;
    }
    case OrderScheme::latin_square: {
      // Williams (1949): first row 0, 1, k-1, 2, k-2, ...; row r adds r mod k.
      std::vector<int> first;
      for (int j = 0, lo = 1, hi = k - 1; j < k; ++j) first.push_back(j == 0 ? 0 : (j % 2 == 1 ? lo++ : hi--));
      for (int r = 0; r < k; ++r) {
        std::vector<std::string> order;
        for (int j = 0; j < k; ++j) order.push_back(f.levels[static_cast<size_t>((first[static_cast<size_t>(j)] + r) % k)]);
        out.push_back(order);
      }
      if (k % 2 == 1)
        for (int r = 0; r < k; ++r) {
          auto order = out[static_cast<size_t>(r)];
          std::reverse(order.begin(), order.end());
          out.push_back(std::move(order));
        }
      break;
    }
  }
  return out;
}

common::Result<std::vector<AllocationRow>> generate_allocation(const Protocol& p) {
  CHECK(!p.stratification.block_sizes.empty());
  const std::vector<Cell> cs = cells(p);
  const std::vector<int> cycle = cycle_cells(cs);
  const auto orders = within_orders(p);
  const int min_rows = minimum_rows_per_stratum(p);

  // Sub-arm composition per cell: override i gets n_i / planned_i of the cell,
  // the rest none; expressed as integer counts of one shuffled mini-block.
  std::vector<std::vector<int>> sub_composition(cs.size());  // entries: override index, or -1 for none
  for (size_t c = 0; c < cs.size(); ++c) {
    std::vector<size_t> applicable;
    for (size_t i = 0; i < p.overrides.size(); ++i)
      if (matches(p.overrides[i], cs[c].arm)) applicable.push_back(i);
    if (applicable.empty()) continue;
    long long den = 1;
    for (size_t i : applicable) den = std::lcm(den, static_cast<long long>(std::max(1, planned_group_size(p, p.overrides[i]))));
    std::vector<long long> counts;
    long long used = 0;
    for (size_t i : applicable) {
      const long long ci = static_cast<long long>(p.overrides[i].n) * den / std::max(1, planned_group_size(p, p.overrides[i]));
      counts.push_back(ci);
      used += ci;
    }
    if (used > den)
      return bad_input(p.source_path.string(), "/design/overrides",
                       "the overrides together select more than the whole arm " + arm_label(cs[c].arm));
    counts.push_back(den - used);
    long long g = 0;
    for (long long ci : counts) g = std::gcd(g, ci);
    for (size_t j = 0; j < counts.size(); ++j) {
      const int who = j < applicable.size() ? static_cast<int>(applicable[j]) : -1;
      sub_composition[c].insert(sub_composition[c].end(), static_cast<size_t>(counts[j] / g), who);
    }
  }

  std::vector<int> order_indices(orders.size());
  std::iota(order_indices.begin(), order_indices.end(), 0);

  std::vector<AllocationRow> rows;
  int slot = 0;
  for (const auto& stratum : strata(p)) {
    RandomStream blocks(p.seed, "allocation/blocks/" + stratum);
    std::vector<CycleDrawer> order_drawers, sub_drawers;
    for (size_t c = 0; c < cs.size(); ++c) {
      const std::string cell = stratum + "/" + arm_label(cs[c].arm);
      order_drawers.emplace_back(order_indices, RandomStream(p.seed, "allocation/within_order/" + cell));
      sub_drawers.emplace_back(sub_composition[c], RandomStream(p.seed, "allocation/sub_arm/" + cell));
    }
    int position = 0;
    for (int block = 0; position < min_rows; ++block) {
      const int size = p.stratification.block_sizes[blocks.below(p.stratification.block_sizes.size())];
      std::vector<int> content;
      for (int r = 0; r < size / static_cast<int>(cycle.size()); ++r) content.insert(content.end(), cycle.begin(), cycle.end());
      blocks.shuffle(content);
      for (const int c : content) {
        AllocationRow row;
        row.slot = ++slot;
        row.stratum = stratum;
        row.stratum_position = ++position;
        row.block_index = block;
        row.block_size = size;
        row.arm = cs[static_cast<size_t>(c)].arm;
        row.within_order = orders[static_cast<size_t>(order_drawers[static_cast<size_t>(c)].next())];
        if (!sub_composition[static_cast<size_t>(c)].empty()) {
          const int who = sub_drawers[static_cast<size_t>(c)].next();
          if (who >= 0) row.sub_arm = p.overrides[static_cast<size_t>(who)].name;
        }
        rows.push_back(std::move(row));
      }
    }
  }
  return rows;
}

common::Status write_allocation(store::Database& db, const std::vector<AllocationRow>& rows) {
  for (const auto& r : rows)
    HERITAGE_TRY(store::insert_allocation_slot(
        db, {r.slot, r.stratum, r.stratum_position, r.block_index, r.block_size, arm_json(r.arm), r.sub_arm, order_json(r.within_order)}));
  return {};
}

common::Result<AllocationRow> allocation_row(const store::AllocationSlot& s) {
  AllocationRow row;
  row.slot = s.slot;
  row.stratum = s.stratum;
  row.stratum_position = s.stratum_position;
  row.block_index = s.block_index;
  row.block_size = s.block_size;
  auto arm = parse_arm_json(s.arm_json);
  HERITAGE_TRY(arm);
  row.arm = std::move(*arm);
  row.sub_arm = s.sub_arm;
  auto order = parse_order_json(s.within_order_json);
  HERITAGE_TRY(order);
  row.within_order = std::move(*order);
  return row;
}

std::string arm_json(const ArmLevels& arm) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [factor, level] : arm) j[factor] = level;
  return j.dump();
}

common::Result<ArmLevels> parse_arm_json(const std::string& text) {
  const auto j = nlohmann::ordered_json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return common::failure("", "allocation.arm", "is not a JSON object");
  ArmLevels out;
  for (const auto& [k, v] : j.items()) {
    if (!v.is_string()) return common::failure("", "allocation.arm", "level of '" + k + "' is not a string");
    out.emplace_back(k, v.get<std::string>());
  }
  return out;
}

std::string order_json(const std::vector<std::string>& order) { return nlohmann::json(order).dump(); }

common::Result<std::vector<std::string>> parse_order_json(const std::string& text) {
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_array()) return common::failure("", "allocation.within_order", "is not a JSON array");
  std::vector<std::string> out;
  for (const auto& v : j) {
    if (!v.is_string()) return common::failure("", "allocation.within_order", "has a non-string level");
    out.push_back(v.get<std::string>());
  }
  return out;
}

std::string arm_label(const ArmLevels& arm) {
  std::string out;
  for (const auto& [factor, level] : arm) out += (out.empty() ? "" : ", ") + factor + "=" + level;
  return out;
}

}  // namespace heritage::study
