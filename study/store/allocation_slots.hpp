// The sealed allocation table as stored: one slot per row, written whole at
// study creation, a slot revealed (participant_id set) only at enrollment.
// Arms and orders are kept as their JSON text; study/enrollment/allocation.hpp
// gives them their typed form.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "study/store/database.hpp"

namespace heritage::study::store {

struct AllocationSlot {
  int slot = 0;
  std::string stratum;
  int stratum_position = 0;
  int block_index = 0;
  int block_size = 0;
  std::string arm_json;           // JSON object: between factor -> level
  std::optional<std::string> sub_arm;
  std::string within_order_json;  // JSON array of within levels
};

// The one INSERT of an allocation row (sealed: no participant).
Status insert_allocation_slot(Database& db, const AllocationSlot& slot);
// The lowest free slot of a stratum; empty when the stratum is exhausted.
Result<std::optional<AllocationSlot>> first_free_slot(Database& db, const std::string& stratum);
// Reveals a free slot to a participant (a CHECK that it was free).
Status reveal_slot(Database& db, int slot, std::int64_t participant_id, const std::string& at_utc);
// Slots per stratum, sealed and revealed together.
Result<std::map<std::string, int>> slots_per_stratum(Database& db);

// The SHA-256 of the sealed sequence: every slot's sealed columns (slot ..
// within_order, not who it was revealed to), one line per slot in slot
// order, fields joined by '|' (sub_arm '' when none). It commits to the
// sequence without disclosing it (the preregistration prints it); it does
// not change as slots are revealed.
Result<std::string> sealed_sequence_sha256(Database& db);

// Reads the 8 allocation columns (slot .. within_order) starting at first_col.
AllocationSlot read_allocation_slot(Statement& row, int first_col);

}  // namespace heritage::study::store
