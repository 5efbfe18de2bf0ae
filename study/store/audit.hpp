// The append-only audit trail. Each row's hash is
//   SHA-256(prev_hash \x1f seq \x1f at_utc \x1f actor \x1f action \x1f subject \x1f details_json)
// in lowercase hex, and the first row's prev_hash is 64 zeros. Triggers in the
// schema refuse UPDATE and DELETE; verify() recomputes the chain and names
// the first row that does not match. Callers append inside their own
// transaction, so the audited change and its audit row commit together.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "study/store/database.hpp"

namespace heritage::study::store {

struct AuditEntry {
  std::string at_utc;
  std::string actor;         // "cli", "simulate", "session", ...
  std::string action;        // "enroll", "reveal", "transition", "correction", "export", ...
  std::string subject;       // participant code, file name, ... ("" if none)
  std::string details_json;  // a JSON object
};

// Appends one row chained to the last. Returns the new row's seq.
Result<std::int64_t> append_audit(Database& db, const AuditEntry& entry);

struct AuditVerification {
  std::int64_t rows = 0;
  std::optional<std::int64_t> first_broken_seq;  // empty when the chain holds
  std::string problem;                           // why that row fails
  bool ok() const { return !first_broken_seq.has_value(); }
};

Result<AuditVerification> verify_audit(Database& db);

// The stored rows of one action, in chain order (for the checks that match
// a table's rows against their audit rows).
struct AuditRow {
  std::int64_t seq = 0;
  AuditEntry entry;
};
Result<std::vector<AuditRow>> audit_rows(Database& db, const std::string& action);

// Lowercase hex SHA-256 of bytes (OpenSSL).
std::string sha256_hex(std::string_view bytes);

}  // namespace heritage::study::store
