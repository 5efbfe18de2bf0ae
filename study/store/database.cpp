#include "study/store/database.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace heritage::study::store {

common::Error sqlite_error(sqlite3* db, const std::string& file, std::string_view what) {
  const int code = db ? sqlite3_extended_errcode(db) : SQLITE_ERROR;
  std::string reason = std::string(what) + ": " + (db ? sqlite3_errmsg(db) : "no connection");
  const int primary = code & 0xff;
  if (primary == SQLITE_BUSY || primary == SQLITE_LOCKED) reason += " (another process holds the database; retry)";
  if (primary == SQLITE_NOTADB || primary == SQLITE_CORRUPT) return common::bad_input(file, "", reason);
  return common::failure(file, "", reason);
}

Statement& Statement::bind(int index, std::int64_t value) {
  CHECK_EQ(sqlite3_bind_int64(stmt_.get(), index, value), SQLITE_OK);
  return *this;
}
Statement& Statement::bind(int index, double value) {
  CHECK_EQ(sqlite3_bind_double(stmt_.get(), index, value), SQLITE_OK);
  return *this;
}
Statement& Statement::bind(int index, std::string_view text) {
  CHECK_EQ(sqlite3_bind_text(stmt_.get(), index, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT),
           SQLITE_OK);
  return *this;
}
Statement& Statement::bind_blob(int index, std::span<const std::byte> blob) {
  CHECK_EQ(sqlite3_bind_blob(stmt_.get(), index, blob.empty() ? "" : static_cast<const void*>(blob.data()),
                             static_cast<int>(blob.size()), SQLITE_TRANSIENT),
           SQLITE_OK);
  return *this;
}
Statement& Statement::bind_null(int index) {
  CHECK_EQ(sqlite3_bind_null(stmt_.get(), index), SQLITE_OK);
  return *this;
}

Result<bool> Statement::step() {
  const int rc = sqlite3_step(stmt_.get());
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return sqlite_error(sqlite3_db_handle(stmt_.get()), file_, std::string("executing ") + sqlite3_sql(stmt_.get()));
}

Status Statement::run() {
  for (;;) {
    auto r = step();
    if (!r.ok()) {
      reset();
      return r.error();
    }
    if (!*r) break;
  }
  reset();
  return {};
}

void Statement::reset() {
  sqlite3_reset(stmt_.get());
  sqlite3_clear_bindings(stmt_.get());
}

int Statement::column_count() const { return sqlite3_column_count(stmt_.get()); }
bool Statement::is_null(int col) const { return sqlite3_column_type(stmt_.get(), col) == SQLITE_NULL; }
std::int64_t Statement::column_int(int col) const { return sqlite3_column_int64(stmt_.get(), col); }
double Statement::column_double(int col) const { return sqlite3_column_double(stmt_.get(), col); }
std::string Statement::column_text(int col) const {
  const auto* p = sqlite3_column_text(stmt_.get(), col);
  return p ? std::string(reinterpret_cast<const char*>(p), static_cast<size_t>(sqlite3_column_bytes(stmt_.get(), col)))
           : std::string();
}
std::vector<std::byte> Statement::column_blob(int col) const {
  const auto* p = static_cast<const std::byte*>(sqlite3_column_blob(stmt_.get(), col));
  const int n = sqlite3_column_bytes(stmt_.get(), col);
  return p ? std::vector<std::byte>(p, p + n) : std::vector<std::byte>();
}

Result<Database> Database::open(const std::filesystem::path& path, const OpenOptions& options) {
  const std::string file = path.string();
  std::error_code ec;
  const bool exists = std::filesystem::exists(path, ec);
  if (options.must_not_exist && exists)
    return common::bad_input(file, "", "already exists; refusing to overwrite a study database");
  if (!exists) {
    if (!options.create) return common::bad_input(file, "", "no such database");
    // Create the file ourselves so it is 0600 from its first byte; SQLite
    // gives the -wal and -shm files the same mode.
    const int fd = ::open(file.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0600);
    if (fd < 0) return common::failure(file, "", std::string("cannot create: ") + std::strerror(errno));
    ::close(fd);
  }
  sqlite3* raw = nullptr;
  const int flags = (options.read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE) | SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(file.c_str(), &raw, flags, nullptr);
  std::unique_ptr<sqlite3, SqliteCloser> owner(raw);
  if (rc != SQLITE_OK) return sqlite_error(raw, file, "cannot open");
  sqlite3_extended_result_codes(raw, 1);
  sqlite3_busy_timeout(raw, options.busy_timeout_ms);
  Database db(std::move(owner), file);

  // Reading the schema first turns "not a database" into a clear bad-input error.
  if (auto s = db.exec("SELECT count(*) FROM sqlite_master"); !s.ok())
    return common::bad_input(file, "", "is not an SQLite database (" + s.error().reason + ")");
  HERITAGE_TRY(db.exec("PRAGMA foreign_keys = ON"));
  if (!options.read_only) {
    HERITAGE_TRY(db.exec("PRAGMA journal_mode = WAL"));
    HERITAGE_TRY(db.exec("PRAGMA synchronous = FULL"));
  }
  if (options.integrity_check) HERITAGE_TRY(db.check_integrity());
  return db;
}

Status Database::exec(std::string_view sql) {
  char* message = nullptr;
  const std::string text(sql);
  const int rc = sqlite3_exec(db_.get(), text.c_str(), nullptr, nullptr, &message);
  if (rc != SQLITE_OK) {
    std::string reason = message ? message : sqlite3_errstr(rc);
    sqlite3_free(message);
    const int primary = rc & 0xff;
    if (primary == SQLITE_NOTADB || primary == SQLITE_CORRUPT) return common::bad_input(path_, "", reason);
    return common::failure(path_, "", reason);
  }
  return {};
}

Result<Statement> Database::prepare(std::string_view sql) {
  sqlite3_stmt* raw = nullptr;
  const int rc = sqlite3_prepare_v3(db_.get(), sql.data(), static_cast<int>(sql.size()), 0, &raw, nullptr);
  if (rc != SQLITE_OK) return sqlite_error(db_.get(), path_, "preparing SQL");
  return Statement(std::unique_ptr<sqlite3_stmt, StatementFinalizer>(raw), path_);
}

std::int64_t Database::last_insert_rowid() const { return sqlite3_last_insert_rowid(db_.get()); }
int Database::changes() const { return sqlite3_changes(db_.get()); }

Status Database::check_integrity() {
  auto stmt = prepare("PRAGMA integrity_check");
  HERITAGE_TRY(stmt);
  std::string problems;
  for (;;) {
    auto row = stmt->step();
    if (!row.ok()) return common::bad_input(path_, "", "integrity check could not run: " + row.error().reason);
    if (!*row) break;
    const std::string line = stmt->column_text(0);
    if (line != "ok") problems += (problems.empty() ? "" : "; ") + line;
  }
  if (!problems.empty()) return common::bad_input(path_, "", "integrity check failed: " + problems);
  return {};
}

Result<Transaction> Transaction::begin(Database& db, bool immediate) {
  HERITAGE_TRY(db.exec(immediate ? "BEGIN IMMEDIATE" : "BEGIN"));
  return Transaction(db);
}

Transaction::~Transaction() {
  if (db_) (void)db_->exec("ROLLBACK");
}

Status Transaction::commit() {
  CHECK(db_ != nullptr);
  auto s = db_->exec("COMMIT");
  if (s.ok()) db_ = nullptr;
  return s;
}

}  // namespace heritage::study::store
