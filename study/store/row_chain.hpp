// The row chain: every primary row of a study database is bound into one
// SHA-256 hash chain (table row_chain) in the transaction that writes it.
//
// The chained record of a row is a canonical encoding of its content, read
// back from the database as stored (never its rowid alone):
//   lp(table) lp(row key) then, for each column in the table's fixed order,
//   lp(column name) tag value
// where lp(x) is x's byte length as 4 bytes little-endian followed by x, and
// tag is 'N' (NULL, no value), 'I' (8-byte little-endian int64), 'R'
// (8-byte little-endian IEEE 754 double), 'T' (lp(text)) or 'D' (a BLOB,
// recorded as the 32 raw bytes of its SHA-256: telemetry chunks are chained
// by their digest). The row key is the table's primary (or natural) key as
// text, "col=value" joined by ", ".
//
// Entry n's head is SHA-256(head of entry n-1 in lowercase hex || record), in
// lowercase hex; entry 1 follows 64 zeros. A row that changes (a trial that
// ends, a session that moves on, an allocation slot revealed) is chained
// again: its latest entry must match the row as stored. verify_row_chain()
// recomputes everything from the rows and names the first difference
// (table, key, column) for an UPDATE, DELETE or INSERT made outside
// Heritage, even when the guard triggers were dropped first.
//
// Truncation (the last rows and the last chain entries deleted together)
// leaves a shorter valid chain; the anchor is the head noted outside the
// file (`study status` prints it; `study verify --expect-head`).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <variant>

#include "study/store/database.hpp"

namespace heritage::study::store {

// One column of a row's key, as bound to the WHERE clause.
using KeyPart = std::variant<std::int64_t, std::string>;

// Chains the current content of one row of `table` (a chained table, named as
// in the schema), found by its key parts in the table's key order. Call it in
// the transaction that wrote the row, after the write.
Status chain_row(Database& db, const char* table, std::initializer_list<KeyPart> key);

struct ChainHead {
  std::string hash;       // lowercase hex SHA-256 (64 zeros for an empty chain)
  std::int64_t rows = 0;  // entries in the chain
};
// The chain's head; empty when the database predates the row chain (an older
// schema opened read-only).
Result<std::optional<ChainHead>> chain_head(Database& db);

struct RowChainVerification {
  std::int64_t entries = 0;  // chain entries read
  std::int64_t rows = 0;     // table rows checked against them
  std::optional<std::string> problem;  // the first difference, naming table, key and column
  bool expected_head_found = false;    // with an expected head: whether the chain passes through it
  bool ok() const { return !problem.has_value(); }
};
// Recomputes the chain and every chained table's rows against it. With
// `expect_head`, also records whether that head (hex) is one of the chain's.
Result<RowChainVerification> verify_row_chain(Database& db, const std::optional<std::string>& expect_head = std::nullopt);

// Chains every row the database holds, table by table in key order (the
// migration that introduces the chain). Returns how many rows it chained.
Result<std::int64_t> chain_existing_rows(Database& db);

}  // namespace heritage::study::store
