#include "study/store/audit.hpp"

#include "study/store/row_chain.hpp"
#include "study/store/sha256_stream.hpp"


namespace heritage::study::store {

namespace {

const std::string kGenesisHash(64, '0');

std::string row_hash(const std::string& prev_hash, std::int64_t seq, const AuditEntry& e) {
  std::string material;
  const char sep = '\x1f';
  material.append(prev_hash).push_back(sep);
  material.append(std::to_string(seq)).push_back(sep);
  material.append(e.at_utc).push_back(sep);
  material.append(e.actor).push_back(sep);
  material.append(e.action).push_back(sep);
  material.append(e.subject).push_back(sep);
  material.append(e.details_json);
  return sha256_hex(material);
}

}  // namespace

std::string sha256_hex(std::string_view bytes) {
  Sha256Stream sha;
  sha.update(bytes);
  return sha.hex_final();
}

Result<std::int64_t> append_audit(Database& db, const AuditEntry& entry) {
  std::int64_t seq = 1;
  std::string prev = kGenesisHash;
  {
    auto last = db.prepare_cached("SELECT seq, hash FROM audit_log ORDER BY seq DESC LIMIT 1");
    HERITAGE_TRY(last);
    HERITAGE_TRY(read_one_row(last->get(), [&](Statement& r) {
      seq = r.column_int(0) + 1;
      prev = r.column_text(1);
    }));
  }
  auto ins = db.prepare_cached(
      "INSERT INTO audit_log (seq, at_utc, actor, action, subject, details_json, prev_hash, hash) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  HERITAGE_TRY(ins);
  ins->get()
      .bind(1, seq)
      .bind(2, entry.at_utc)
      .bind(3, entry.actor)
      .bind(4, entry.action)
      .bind(5, entry.subject)
      .bind(6, entry.details_json)
      .bind(7, prev)
      .bind(8, row_hash(prev, seq, entry));
  HERITAGE_TRY(ins->get().run());
  HERITAGE_TRY(chain_row(db, "audit_log", {seq}));
  return seq;
}

Result<AuditVerification> verify_audit(Database& db) {
  auto q = db.prepare(
      "SELECT seq, at_utc, actor, action, subject, details_json, prev_hash, hash FROM audit_log ORDER BY seq");
  HERITAGE_TRY(q);
  AuditVerification v;
  std::string prev = kGenesisHash;
  std::int64_t expected_seq = 1;
  bool broken = false;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) {
    if (broken) return;
    ++v.rows;
    const std::int64_t seq = r.column_int(0);
    AuditEntry e{r.column_text(1), r.column_text(2), r.column_text(3), r.column_text(4), r.column_text(5)};
    const std::string stored_prev = r.column_text(6);
    const std::string stored_hash = r.column_text(7);
    auto fail = [&](std::string why) {
      v.first_broken_seq = seq;
      v.problem = std::move(why);
      broken = true;
    };
    if (seq != expected_seq) return fail("sequence gap: expected row " + std::to_string(expected_seq));
    if (stored_prev != prev) return fail("prev_hash does not match the previous row's hash");
    if (row_hash(prev, seq, e) != stored_hash) return fail("row content does not match its hash");
    prev = stored_hash;
    ++expected_seq;
  }));
  return v;
}

Result<std::vector<AuditRow>> audit_rows(Database& db, const std::string& action) {
  auto q = db.prepare("SELECT seq, at_utc, actor, action, subject, details_json FROM audit_log WHERE action = ?1 ORDER BY seq");
  HERITAGE_TRY(q);
  q->bind(1, action);
  std::vector<AuditRow> out;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) {
    out.push_back({r.column_int(0), {r.column_text(1), r.column_text(2), r.column_text(3), r.column_text(4), r.column_text(5)}});
  }));
  return out;
}

}  // namespace heritage::study::store
