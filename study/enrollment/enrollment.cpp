#include "study/enrollment/enrollment.hpp"

#include <sys/random.h>

#include <nlohmann/json.hpp>

#include <cerrno>

#include "study/enrollment/random_stream.hpp"
#include "study/protocol/loader.hpp"
#include "study/store/audit.hpp"

namespace heritage::study {

namespace {

using common::bad_input;
using common::failure;
using store::Database;

std::uint64_t os_random_u64() {
  std::uint64_t v = 0;
  auto* p = reinterpret_cast<unsigned char*>(&v);
  size_t got = 0;
  while (got < sizeof v) {
    const ssize_t n = ::getrandom(p + got, sizeof v - got, 0);
    if (n < 0) {
      CHECK_EQ(errno, EINTR);  // getrandom(0) blocks only until the pool is seeded; other errors are bugs
      continue;
    }
    got += static_cast<size_t>(n);
  }
  return v;
}

common::Status validate_code(const std::string& code) {
  if (code.empty() || code.size() > 64) return bad_input("--participant", "", "a participant code has 1 to 64 characters");
  for (const unsigned char c : code)
    if (c < 0x20 || c == 0x7f) return bad_input("--participant", "", "a participant code has no control characters");
  return {};
}

common::Result<bool> code_taken(Database& db, const std::string& code) {
  auto q = db.prepare("SELECT 1 FROM participant WHERE code = ?1");
  HERITAGE_TRY(q);
  q->bind(1, code);
  return q->step();
}

AllocationRow read_allocation_row(store::Statement& q, int first_col) {
  AllocationRow row;
  row.slot = static_cast<int>(q.column_int(first_col));
  row.stratum = q.column_text(first_col + 1);
  row.stratum_position = static_cast<int>(q.column_int(first_col + 2));
  row.block_index = static_cast<int>(q.column_int(first_col + 3));
  row.block_size = static_cast<int>(q.column_int(first_col + 4));
  if (auto arm = parse_arm_json(q.column_text(first_col + 5)); arm.ok()) row.arm = *arm;
  if (!q.is_null(first_col + 6)) row.sub_arm = q.column_text(first_col + 6);
  if (auto order = parse_order_json(q.column_text(first_col + 7)); order.ok()) row.within_order = *order;
  return row;
}

}  // namespace

CodeSource system_code_source() {
  return [](std::int64_t, int) { return os_random_u64(); };
}

CodeSource seeded_code_source(std::uint64_t seed) {
  return [seed](std::int64_t ordinal, int attempt) {
    return RandomStream::mix(seed, "participant_code/" + std::to_string(ordinal) + "/" + std::to_string(attempt));
  };
}

std::string format_participant_code(std::uint64_t bits) {
  static const char* alphabet = "0123456789ABCDEFGHJKMNPQRSTVWXYZ";
  std::string out = "P-";
  for (int i = 0; i < 8; ++i) {
    if (i == 4) out.push_back('-');
    out.push_back(alphabet[(bits >> (5 * (7 - i))) & 31]);
  }
  return out;
}

common::Result<Enrollment> enroll(Database& db, const Protocol& protocol, const EnrollRequest& request,
                                  const EnrollContext& context) {
  auto stratum = stratum_for(protocol, request.gender, request.age_years);
  HERITAGE_TRY(stratum);
  if (request.code) HERITAGE_TRY(validate_code(*request.code));

  auto tx = store::Transaction::begin(db, /*immediate=*/true);
  HERITAGE_TRY(tx);

  auto count = db.prepare("SELECT count(*) FROM participant");
  HERITAGE_TRY(count);
  HERITAGE_TRY(count->step());
  const std::int64_t ordinal = count->column_int(0);

  auto free_slot = db.prepare(
      "SELECT slot, stratum, stratum_position, block_index, block_size, arm, sub_arm, within_order FROM allocation "
      "WHERE stratum = ?1 AND participant_id IS NULL ORDER BY stratum_position LIMIT 1");
  HERITAGE_TRY(free_slot);
  free_slot->bind(1, *stratum);
  auto has_slot = free_slot->step();
  HERITAGE_TRY(has_slot);
  if (!*has_slot)
    return failure(db.path(), "allocation", "the allocation table of stratum '" + *stratum +
                                                "' is exhausted; no participant can be enrolled in it");
  Enrollment e;
  e.allocation = read_allocation_row(*free_slot, 0);
  free_slot->reset();

  if (request.code) {
    auto taken = code_taken(db, *request.code);
    HERITAGE_TRY(taken);
    if (*taken) return bad_input("--participant", "", "code '" + *request.code + "' is already enrolled");
    e.code = *request.code;
  } else {
    const CodeSource codes = context.codes ? context.codes : system_code_source();
    for (int attempt = 0;; ++attempt) {
      CHECK_LT(attempt, 64);  // 40-bit codes: 64 collisions in a row means a broken source
      e.code = format_participant_code(codes(ordinal, attempt));
      auto taken = code_taken(db, e.code);
      HERITAGE_TRY(taken);
      if (!*taken) break;
    }
  }

  auto ins = db.prepare(
      "INSERT INTO participant (code, gender, age_years, simulated, enrolled_utc) VALUES (?1, ?2, ?3, ?4, ?5)");
  HERITAGE_TRY(ins);
  ins->bind(1, e.code)
      .bind(2, std::string(1, request.gender))
      .bind(3, request.age_years)
      .bind(4, request.simulated ? 1 : 0)
      .bind(5, context.at_utc);
  HERITAGE_TRY(ins->run());
  e.participant_id = db.last_insert_rowid();

  auto reveal = db.prepare(
      "UPDATE allocation SET participant_id = ?1, revealed_utc = ?2 WHERE slot = ?3 AND participant_id IS NULL");
  HERITAGE_TRY(reveal);
  reveal->bind(1, e.participant_id).bind(2, context.at_utc).bind(3, e.allocation.slot);
  HERITAGE_TRY(reveal->run());
  CHECK_EQ(db.changes(), 1);  // we hold the write lock and just read the slot as free

  auto session = db.prepare(
      "INSERT INTO session (participant_id, state, step_index, created_utc, updated_utc) VALUES (?1, 'created', 0, ?2, ?2)");
  HERITAGE_TRY(session);
  session->bind(1, e.participant_id).bind(2, context.at_utc);
  HERITAGE_TRY(session->run());
  e.session_id = db.last_insert_rowid();
  auto tr = db.prepare(
      "INSERT INTO session_transition (session_id, from_state, to_state, step_index, at_utc, note) "
      "VALUES (?1, '', 'created', 0, ?2, 'enrolled')");
  HERITAGE_TRY(tr);
  tr->bind(1, e.session_id).bind(2, context.at_utc);
  HERITAGE_TRY(tr->run());

  nlohmann::ordered_json enroll_details = {{"gender", std::string(1, request.gender)},
                                           {"age_years", request.age_years ? nlohmann::ordered_json(*request.age_years)
                                                                           : nlohmann::ordered_json(nullptr)},
                                           {"stratum", *stratum},
                                           {"simulated", request.simulated}};
  HERITAGE_TRY(store::append_audit(db, {context.at_utc, context.actor, "enroll", e.code, enroll_details.dump()}));
  nlohmann::ordered_json reveal_details = {
      {"slot", e.allocation.slot},
      {"stratum", e.allocation.stratum},
      {"stratum_position", e.allocation.stratum_position},
      {"arm", nlohmann::ordered_json::parse(arm_json(e.allocation.arm))},
      {"sub_arm", e.allocation.sub_arm ? nlohmann::ordered_json(*e.allocation.sub_arm) : nlohmann::ordered_json(nullptr)},
      {"within_order", e.allocation.within_order}};
  HERITAGE_TRY(store::append_audit(db, {context.at_utc, context.actor, "reveal", e.code, reveal_details.dump()}));
  nlohmann::ordered_json transition = {{"from", ""}, {"to", "created"}, {"step_index", 0}, {"note", "enrolled"}};
  HERITAGE_TRY(store::append_audit(db, {context.at_utc, context.actor, "transition", e.code, transition.dump()}));
  HERITAGE_TRY(tx->commit());
  return e;
}

common::Result<Enrollment> find_enrollment(Database& db, const std::string& code) {
  auto q = db.prepare(
      "SELECT p.id, s.id, a.slot, a.stratum, a.stratum_position, a.block_index, a.block_size, a.arm, a.sub_arm, "
      "a.within_order FROM participant p JOIN allocation a ON a.participant_id = p.id "
      "JOIN session s ON s.participant_id = p.id WHERE p.code = ?1");
  HERITAGE_TRY(q);
  q->bind(1, code);
  auto row = q->step();
  HERITAGE_TRY(row);
  if (!*row) return bad_input("--participant", "", "no enrolled participant has the code '" + code + "'");
  Enrollment e;
  e.participant_id = q->column_int(0);
  e.session_id = q->column_int(1);
  e.code = code;
  e.allocation = read_allocation_row(*q, 2);
  return e;
}

common::Result<std::vector<std::string>> enrolled_codes(Database& db) {
  auto q = db.prepare("SELECT code FROM participant ORDER BY id");
  HERITAGE_TRY(q);
  std::vector<std::string> out;
  for (;;) {
    auto row = q->step();
    HERITAGE_TRY(row);
    if (!*row) break;
    out.push_back(q->column_text(0));
  }
  return out;
}

common::Status populate_allocation(Database& db, const Protocol& protocol) {
  auto rows = generate_allocation(protocol);
  HERITAGE_TRY(rows);
  return write_allocation(db, *rows);
}

common::Result<Protocol> study_protocol(Database& db) {
  auto q = db.prepare("SELECT json, source_path FROM protocol_snapshot ORDER BY id LIMIT 1");
  HERITAGE_TRY(q);
  auto row = q->step();
  HERITAGE_TRY(row);
  if (!*row) return bad_input(db.path(), "protocol_snapshot", "has no protocol snapshot");
  const std::string text = q->column_text(0);
  const std::filesystem::path source = q->column_text(1);
  auto p = parse_protocol(text, db.path() + " (protocol snapshot of " + source.string() + ")", source.parent_path());
  if (p.ok()) p->source_path = source;
  return p;
}

}  // namespace heritage::study
