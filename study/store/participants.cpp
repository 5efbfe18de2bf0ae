#include "study/store/participants.hpp"

#include "study/store/row_chain.hpp"

namespace heritage::study::store {

namespace {

// The columns of enrolled_select(), in order.
constexpr const char* kEnrolledSelect =
    "SELECT p.id, p.code, p.gender, p.age_years, p.simulated, p.enrolled_utc, a.slot, a.stratum, a.stratum_position, "
    "a.block_index, a.block_size, a.arm, a.sub_arm, a.within_order, s.id, s.state "
    "FROM participant p JOIN allocation a ON a.participant_id = p.id JOIN session s ON s.participant_id = p.id ";

EnrolledRecord read_enrolled(Statement& q) {
  EnrolledRecord e;
  ParticipantRecord& p = e.participant;
  p.id = q.column_int(0);
  p.code = q.column_text(1);
  const std::string gender = q.column_text(2);
  p.gender = gender.empty() ? 'X' : gender[0];
  if (!q.is_null(3)) p.age_years = static_cast<int>(q.column_int(3));
  p.simulated = q.column_int(4) != 0;
  p.enrolled_utc = q.column_text(5);
  e.allocation = read_allocation_slot(q, 6);
  e.session_id = q.column_int(14);
  e.session_state = q.column_text(15);
  return e;
}

}  // namespace

Result<std::int64_t> insert_participant(Database& db, const ParticipantRecord& p) {
  auto ins = db.prepare(
      "INSERT INTO participant (code, gender, age_years, simulated, enrolled_utc) VALUES (?1, ?2, ?3, ?4, ?5)");
  HERITAGE_TRY(ins);
  ins->bind(1, p.code).bind(2, std::string(1, p.gender)).bind(3, p.age_years).bind(4, p.simulated ? 1 : 0).bind(5, p.enrolled_utc);
  HERITAGE_TRY(ins->run());
  const std::int64_t id = db.last_insert_rowid();
  HERITAGE_TRY(chain_row(db, "participant", {p.code}));
  return id;
}

Result<std::int64_t> count_participants(Database& db) {
  auto q = db.prepare("SELECT count(*) FROM participant");
  HERITAGE_TRY(q);
  std::int64_t n = 0;
  HERITAGE_TRY(read_one_row(*q, [&](Statement& r) { n = r.column_int(0); }));
  return n;
}

Result<bool> participant_code_taken(Database& db, const std::string& code) {
  auto q = db.prepare("SELECT 1 FROM participant WHERE code = ?1");
  HERITAGE_TRY(q);
  q->bind(1, code);
  return read_one_row(*q, [](Statement&) {});
}

Result<std::optional<ParticipantRecord>> find_participant(Database& db, const std::string& code) {
  auto q = db.prepare("SELECT id, gender, age_years, simulated, enrolled_utc FROM participant WHERE code = ?1");
  HERITAGE_TRY(q);
  q->bind(1, code);
  std::optional<ParticipantRecord> out;
  HERITAGE_TRY(read_one_row(*q, [&](Statement& r) {
    ParticipantRecord p;
    p.id = r.column_int(0);
    p.code = code;
    const std::string gender = r.column_text(1);
    p.gender = gender.empty() ? 'X' : gender[0];
    if (!r.is_null(2)) p.age_years = static_cast<int>(r.column_int(2));
    p.simulated = r.column_int(3) != 0;
    p.enrolled_utc = r.column_text(4);
    out = std::move(p);
  }));
  return out;
}

Result<std::vector<std::string>> participant_codes(Database& db) {
  auto q = db.prepare("SELECT code FROM participant ORDER BY id");
  HERITAGE_TRY(q);
  std::vector<std::string> out;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) { out.push_back(r.column_text(0)); }));
  return out;
}

Result<std::optional<EnrolledRecord>> find_enrolled(Database& db, const std::string& code) {
  auto q = db.prepare(std::string(kEnrolledSelect) + "WHERE p.code = ?1");
  HERITAGE_TRY(q);
  q->bind(1, code);
  std::optional<EnrolledRecord> out;
  HERITAGE_TRY(read_one_row(*q, [&](Statement& r) { out = read_enrolled(r); }));
  return out;
}

Result<std::vector<EnrolledRecord>> enrolled_participants(Database& db) {
  auto q = db.prepare(std::string(kEnrolledSelect) + "ORDER BY p.id");
  HERITAGE_TRY(q);
  std::vector<EnrolledRecord> out;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) { out.push_back(read_enrolled(r)); }));
  return out;
}

}  // namespace heritage::study::store
