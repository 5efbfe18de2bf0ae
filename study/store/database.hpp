// RAII owners for an SQLite connection and its prepared statements, and the
// opening policy every Heritage database gets: WAL, synchronous=FULL, a busy
// timeout, foreign keys on, an integrity check, and a 0600 file. This is the
// only code that calls sqlite3_* directly; everything above it goes through
// Database and Statement. Not thread-safe: one Database per thread.
//
// Checkpoint policy: a commit never checkpoints the WAL in the normal case,
// so a trial commit costs one WAL fsync. The connection counts the WAL's
// frames after each commit, and callers run checkpoint_if_due() (a PASSIVE
// checkpoint) at quiet moments: the logger thread between its batches and
// Session::begin_trial before a trial starts. Only if nobody does for
// `checkpoint_fallback_pages` frames does the committing connection checkpoint
// (as SQLite's autocheckpoint would). journal_size_limit keeps a WAL that a
// burst made large from staying large.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "common/result.hpp"

namespace heritage::study::store {

using common::Result;
using common::Status;

struct SqliteCloser {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
struct StatementFinalizer {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};

class Statement {
 public:
  explicit Statement(std::unique_ptr<sqlite3_stmt, StatementFinalizer> stmt, std::string file)
      : stmt_(std::move(stmt)), file_(std::move(file)) {}

  // Binders take 1-based parameter indices, as sqlite3_bind_* does.
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view text);
  Statement& bind(int index, const char* text) { return bind(index, std::string_view(text)); }
  Statement& bind(int index, const std::string& text) { return bind(index, std::string_view(text)); }
  Statement& bind_blob(int index, std::span<const std::byte> blob);
  Statement& bind_null(int index);
  template <typename T>
  Statement& bind(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bind_null(index);
  }

  // Steps once. Returns true when a row is available, false when done.
  Result<bool> step();
  // Steps to completion, expecting no rows (INSERT/UPDATE/DDL).
  Status run();
  void reset();

  int column_count() const;
  bool is_null(int col) const;
  std::int64_t column_int(int col) const;
  double column_double(int col) const;
  std::string column_text(int col) const;
  std::vector<std::byte> column_blob(int col) const;
  // SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_BLOB or SQLITE_NULL.
  int column_type(int col) const;
  // The BLOB without a copy, valid until the next step or reset.
  std::span<const std::byte> column_blob_view(int col) const;

 private:
  friend class Database;
  friend class CachedStatement;
  std::unique_ptr<sqlite3_stmt, StatementFinalizer> stmt_;
  std::string file_;
  bool leased_ = false;  // a cached statement in use (see CachedStatement)
};

// A statement lent from its connection's cache (Database::prepare_cached):
// the SQL is compiled once per connection, and the lease resets the statement
// and clears its bindings when it ends, so it never holds a read transaction
// open. Leasing a statement that is already leased is a bug (CHECK).
class CachedStatement {
 public:
  CachedStatement(CachedStatement&& other) noexcept : stmt_(other.stmt_) { other.stmt_ = nullptr; }
  CachedStatement& operator=(CachedStatement&&) = delete;
  ~CachedStatement() {
    if (stmt_) {
      stmt_->reset();
      stmt_->leased_ = false;
    }
  }
  Statement& get() { return *stmt_; }

 private:
  friend class Database;
  explicit CachedStatement(Statement& stmt) : stmt_(&stmt) { stmt_->leased_ = true; }
  Statement* stmt_;
};

struct OpenOptions {
  bool create = false;          // create the file (mode 0600) if it does not exist
  bool must_not_exist = false;  // refuse an existing file (study init)
  bool read_only = false;
  int busy_timeout_ms = 10000;
  bool integrity_check = true;  // PRAGMA integrity_check on open
  int checkpoint_pages = 1000;            // checkpoint_if_due() checkpoints from this many WAL frames
  int checkpoint_fallback_pages = 10000;  // the committing connection checkpoints from this many
  // A throwaway database (a power-sim replicate, deleted once analysed):
  // synchronous=OFF, so a commit never waits for the disk. A crash may lose
  // or corrupt it; never for a study's own file.
  bool scratch = false;
};

// What a connection knows of the WAL and the checkpoints it ran.
struct WalStats {
  int frames = 0;                   // frames in the WAL after this connection's last commit
  std::uint64_t quiet_checkpoints = 0;   // run by checkpoint_if_due()
  std::uint64_t commit_checkpoints = 0;  // run inside a commit (the fallback)
};

class Database {
 public:
  static Result<Database> open(const std::filesystem::path& path, const OpenOptions& options);
  Database(Database&&) noexcept;
  Database& operator=(Database&&) noexcept;
  ~Database();

  Status exec(std::string_view sql);  // statements without parameters (DDL, PRAGMA)
  Result<Statement> prepare(std::string_view sql);
  // For statements on a hot path (trial commits, logger batches): compiled
  // once per connection and kept; see CachedStatement.
  Result<CachedStatement> prepare_cached(std::string_view sql);
  std::int64_t last_insert_rowid() const;
  int changes() const;
  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_.get(); }

  // Runs PRAGMA integrity_check; the error lists what SQLite found.
  Status check_integrity();

  // A PASSIVE checkpoint (it never waits for, or blocks, other connections)
  // when the WAL holds at least OpenOptions::checkpoint_pages frames; call it
  // outside a transaction, at a moment when no trial is about to commit.
  // Returns whether it checkpointed.
  Result<bool> checkpoint_if_due();
  WalStats wal_stats() const;

 private:
  static int on_wal_commit(void* shared, sqlite3* db, const char* schema, int frames);
  struct Shared;  // the statement cache and the WAL bookkeeping, at a stable address for the WAL hook
  Database(std::unique_ptr<sqlite3, SqliteCloser> db, std::string path, const OpenOptions& options);
  std::unique_ptr<sqlite3, SqliteCloser> db_;
  std::string path_;
  std::unique_ptr<Shared> shared_;  // declared after db_: its statements are finalized before the close
};

// A transaction that rolls back unless commit() succeeds. `immediate` takes
// the write lock up front (BEGIN IMMEDIATE), so two writers never interleave
// a read-then-write.
class Transaction {
 public:
  static Result<Transaction> begin(Database& db, bool immediate = true);
  Transaction(Transaction&& other) noexcept : db_(other.db_) { other.db_ = nullptr; }
  Transaction& operator=(Transaction&&) = delete;
  ~Transaction();
  Status commit();

 private:
  explicit Transaction(Database& db) : db_(&db) {}
  Database* db_;
};

// The SQLite error of the last call on db, as an Error naming the file.
common::Error sqlite_error(sqlite3* db, const std::string& file, std::string_view what);

// The one row loop: steps `stmt` to its end, calling fn(stmt) on each row
// (fn returns void, or a Status whose error stops the walk and is returned),
// then resets the statement so it can be bound and run again.
template <typename Fn>
Status for_each_row(Statement& stmt, Fn&& fn) {
  for (;;) {
    auto row = stmt.step();
    if (!row.ok() || !*row) {
      stmt.reset();
      if (!row.ok()) return row.error();
      return {};
    }
    if constexpr (std::is_void_v<std::invoke_result_t<Fn&, Statement&>>) {
      fn(stmt);
    } else {
      Status s = fn(stmt);
      if (!s.ok()) {
        stmt.reset();
        return s;
      }
    }
  }
}

// A query of at most one row: steps once, calls fn(stmt) when there is a row,
// resets the statement, and returns whether there was one.
template <typename Fn>
Result<bool> read_one_row(Statement& stmt, Fn&& fn) {
  auto row = stmt.step();
  if (row.ok() && *row) fn(stmt);
  stmt.reset();
  return row;
}

}  // namespace heritage::study::store
