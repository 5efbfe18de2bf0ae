#include "study/store/allocation_slots.hpp"

#include "study/store/audit.hpp"
#include "study/store/row_chain.hpp"

namespace heritage::study::store {

AllocationSlot read_allocation_slot(Statement& q, int c) {
  AllocationSlot s;
  s.slot = static_cast<int>(q.column_int(c));
  s.stratum = q.column_text(c + 1);
  s.stratum_position = static_cast<int>(q.column_int(c + 2));
  s.block_index = static_cast<int>(q.column_int(c + 3));
  s.block_size = static_cast<int>(q.column_int(c + 4));
  s.arm_json = q.column_text(c + 5);
  if (!q.is_null(c + 6)) s.sub_arm = q.column_text(c + 6);
  s.within_order_json = q.column_text(c + 7);
  return s;
}

Status insert_allocation_slot(Database& db, const AllocationSlot& s) {
  auto ins = db.prepare_cached(
      "INSERT INTO allocation (slot, stratum, stratum_position, block_index, block_size, arm, sub_arm, within_order) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  HERITAGE_TRY(ins);
  ins->get()
      .bind(1, s.slot)
      .bind(2, s.stratum)
      .bind(3, s.stratum_position)
      .bind(4, s.block_index)
      .bind(5, s.block_size)
      .bind(6, s.arm_json)
      .bind(7, s.sub_arm)
      .bind(8, s.within_order_json);
  HERITAGE_TRY(ins->get().run());
  return chain_row(db, "allocation", {std::int64_t{s.slot}});
}

Result<std::optional<AllocationSlot>> first_free_slot(Database& db, const std::string& stratum) {
  auto q = db.prepare(
      "SELECT slot, stratum, stratum_position, block_index, block_size, arm, sub_arm, within_order FROM allocation "
      "WHERE stratum = ?1 AND participant_id IS NULL ORDER BY stratum_position LIMIT 1");
  HERITAGE_TRY(q);
  q->bind(1, stratum);
  std::optional<AllocationSlot> out;
  HERITAGE_TRY(read_one_row(*q, [&](Statement& r) { out = read_allocation_slot(r, 0); }));
  return out;
}

Status reveal_slot(Database& db, int slot, std::int64_t participant_id, const std::string& at_utc) {
  auto up = db.prepare("UPDATE allocation SET participant_id = ?1, revealed_utc = ?2 WHERE slot = ?3 AND participant_id IS NULL");
  HERITAGE_TRY(up);
  up->bind(1, participant_id).bind(2, at_utc).bind(3, slot);
  HERITAGE_TRY(up->run());
  CHECK_EQ(db.changes(), 1);  // the caller holds the write lock and just read the slot as free
  return chain_row(db, "allocation", {std::int64_t{slot}});
}

Result<std::map<std::string, int>> slots_per_stratum(Database& db) {
  auto q = db.prepare("SELECT stratum, count(*) FROM allocation GROUP BY stratum ORDER BY stratum");
  HERITAGE_TRY(q);
  std::map<std::string, int> out;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) { out[r.column_text(0)] = static_cast<int>(r.column_int(1)); }));
  return out;
}

Result<std::string> sealed_sequence_sha256(Database& db) {
  auto q = db.prepare("SELECT slot, stratum, stratum_position, block_index, block_size, arm, sub_arm, within_order FROM allocation "
                      "ORDER BY slot");
  HERITAGE_TRY(q);
  std::string lines;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) {
    const AllocationSlot s = read_allocation_slot(r, 0);
    lines += std::to_string(s.slot) + "|" + s.stratum + "|" + std::to_string(s.stratum_position) + "|" +
             std::to_string(s.block_index) + "|" + std::to_string(s.block_size) + "|" + s.arm_json + "|" +
             s.sub_arm.value_or("") + "|" + s.within_order_json + "\n";
  }));
  return sha256_hex(lines);
}

}  // namespace heritage::study::store
