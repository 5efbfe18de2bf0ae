// The concealed allocation sequence (CONSORT 8a/8b/9): generated whole from
// the protocol's seed at `study init`, stored sealed in the `allocation`
// table, and revealed one row at a time by enrollment. Stratified permuted
// blocks: per stratum, blocks whose sizes are drawn from the protocol's set,
// each block holding every between-subjects cell in proportion to the
// allocation ratios, shuffled. Within-subjects orders and override sub-arms
// are balanced per stratum and arm by their own shuffled cycles. This header
// generates and stores; it never reveals (that is enrollment.hpp).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/result.hpp"
#include "study/protocol/protocol.hpp"
#include "study/store/allocation_slots.hpp"
#include "study/store/database.hpp"

namespace heritage::study {

using ArmLevels = std::vector<std::pair<std::string, std::string>>;  // between factor -> level, protocol order

struct AllocationRow {
  int slot = 0;              // 1-based, across all strata
  std::string stratum;       // e.g. "F", "M/18-24", "all"
  int stratum_position = 0;  // 1-based within the stratum; enrollment takes the lowest free one
  int block_index = 0;       // 0-based within the stratum
  int block_size = 0;
  ArmLevels arm;
  std::optional<std::string> sub_arm;     // override name, if this slot is in an override subset
  std::vector<std::string> within_order;  // within levels in the order this participant does them

  bool operator==(const AllocationRow&) const = default;
};

// Every stratum name the protocol defines, in a fixed order.
std::vector<std::string> strata(const Protocol& protocol);

// The stratum of a participant; a bad-input error (field "--age") when
// age bands are used and the age is missing or in no band.
common::Result<std::string> stratum_for(const Protocol& protocol, char gender, std::optional<int> age_years);

// Rows per stratum: ceil(table_factor * target_n), rounded up to whole blocks.
int minimum_rows_per_stratum(const Protocol& protocol);

// All orders of the within levels the scheme allows: one (fixed), every
// permutation (counterbalanced) or the rows of a balanced Latin square
// (Williams design: k rows for even k, 2k for odd k).
std::vector<std::vector<std::string>> within_orders(const Protocol& protocol);

// The whole sequence for protocol.seed. Deterministic: the same protocol and
// seed give the same rows. Fails (bad input) only when the overrides ask for
// more of an arm than it has.
common::Result<std::vector<AllocationRow>> generate_allocation(const Protocol& protocol);

// Inserts the rows into `allocation` (inside the caller's transaction).
common::Status write_allocation(store::Database& db, const std::vector<AllocationRow>& rows);
// The typed form of a stored allocation slot; a failure when its arm or order JSON is malformed.
common::Result<AllocationRow> allocation_row(const store::AllocationSlot& slot);

// JSON forms stored in the allocation table.
std::string arm_json(const ArmLevels& arm);
common::Result<ArmLevels> parse_arm_json(const std::string& text);
std::string order_json(const std::vector<std::string>& order);
common::Result<std::vector<std::string>> parse_order_json(const std::string& text);

// "mode=multimodal" (factors joined with ", ").
std::string arm_label(const ArmLevels& arm);

}  // namespace heritage::study
