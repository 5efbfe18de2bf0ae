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
  return for_each_row(*this, [](Statement&) {});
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
  const auto view = column_blob_view(col);
  return std::vector<std::byte>(view.begin(), view.end());
}

int Statement::column_type(int col) const { return sqlite3_column_type(stmt_.get(), col); }
std::span<const std::byte> Statement::column_blob_view(int col) const {
  const auto* p = static_cast<const std::byte*>(sqlite3_column_blob(stmt_.get(), col));
  const int n = sqlite3_column_bytes(stmt_.get(), col);
  return p ? std::span<const std::byte>(p, static_cast<size_t>(n)) : std::span<const std::byte>();
}

struct Database::Shared {
  OpenOptions options;
  std::unordered_map<std::string, std::unique_ptr<Statement>> cache;
  WalStats wal;
};

// Replaces SQLite's autocheckpoint: it records the WAL's size after each
// commit and checkpoints only past the fallback (see database.hpp).
int Database::on_wal_commit(void* context, sqlite3* db, const char* schema, int frames) {
  auto& shared = *static_cast<Shared*>(context);
  shared.wal.frames = frames;
  if (frames >= shared.options.checkpoint_fallback_pages) {
    int log = 0, done = 0;
    if (sqlite3_wal_checkpoint_v2(db, schema, SQLITE_CHECKPOINT_PASSIVE, &log, &done) == SQLITE_OK) {
      ++shared.wal.commit_checkpoints;
      shared.wal.frames = log - done;
    }
  }
  return SQLITE_OK;  // as SQLite's own hook: a checkpoint that cannot run now is retried later
}

Database::Database(std::unique_ptr<sqlite3, SqliteCloser> db, std::string path, const OpenOptions& options)
    : db_(std::move(db)), path_(std::move(path)), shared_(std::make_unique<Shared>()) {
  shared_->options = options;
}
Database::Database(Database&&) noexcept = default;
Database& Database::operator=(Database&&) noexcept = default;
Database::~Database() = default;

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
  Database db(std::move(owner), file, options);

  // Reading the schema first turns "not a database" into a clear bad-input error.
  if (auto s = db.exec("SELECT count(*) FROM sqlite_master"); !s.ok())
    return common::bad_input(file, "", "is not an SQLite database (" + s.error().reason + ")");
  HERITAGE_TRY(db.exec("PRAGMA foreign_keys = ON"));
  if (!options.read_only) {
    HERITAGE_TRY(db.exec("PRAGMA journal_mode = WAL"));
    HERITAGE_TRY(db.exec(options.scratch ? "PRAGMA synchronous = OFF" : "PRAGMA synchronous = FULL"));
    HERITAGE_TRY(db.exec("PRAGMA journal_size_limit = " + std::to_string(4LL * options.checkpoint_pages * 4096)));
    sqlite3_wal_hook(db.handle(), &Database::on_wal_commit, db.shared_.get());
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

Result<CachedStatement> Database::prepare_cached(std::string_view sql) {
  auto& cache = shared_->cache;
  auto it = cache.find(std::string(sql));
  if (it == cache.end()) {
    auto stmt = prepare(sql);
    HERITAGE_TRY(stmt);
    it = cache.emplace(std::string(sql), std::make_unique<Statement>(std::move(*stmt))).first;
  }
  CHECK(!it->second->leased_);  // the same SQL leased twice at once: use prepare() for the inner one
  return CachedStatement(*it->second);
}

Result<bool> Database::checkpoint_if_due() {
  CHECK(sqlite3_get_autocommit(db_.get()) != 0);  // never inside a transaction
  WalStats& wal = shared_->wal;
  if (wal.frames < shared_->options.checkpoint_pages) return false;
  int log = 0, done = 0;
  const int rc = sqlite3_wal_checkpoint_v2(db_.get(), "main", SQLITE_CHECKPOINT_PASSIVE, &log, &done);
  if ((rc & 0xff) == SQLITE_BUSY) return false;  // another connection is checkpointing
  if (rc != SQLITE_OK) return sqlite_error(db_.get(), path_, "checkpointing the WAL");
  ++wal.quiet_checkpoints;
  wal.frames = log - done;  // 0 unless a reader still needs older frames
  return true;
}

WalStats Database::wal_stats() const { return shared_->wal; }

std::int64_t Database::last_insert_rowid() const { return sqlite3_last_insert_rowid(db_.get()); }
int Database::changes() const { return sqlite3_changes(db_.get()); }

Status Database::check_integrity() {
  auto stmt = prepare("PRAGMA integrity_check");
  HERITAGE_TRY(stmt);
  std::string problems;
  auto walked = for_each_row(*stmt, [&](Statement& r) {
    std::string line = r.column_text(0);
    for (char& c : line)
      if (c == '\n') c = ' ';  // SQLite's report spans lines; the refusal is one
    if (line != "ok") problems += (problems.empty() ? "" : "; ") + line;
  });
  if (!walked.ok()) return common::bad_input(path_, "", "integrity check could not run: " + walked.error().reason);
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
