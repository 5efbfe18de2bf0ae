#include "study/store/study_store.hpp"

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "study/store/audit.hpp"
#include "study/store/migrations.hpp"
#include "study/store/protocol_snapshot.hpp"
#include "study/store/study_record.hpp"

namespace heritage::study::store {

namespace {

common::Status write_rows(Database& db, const Protocol& protocol, const CreateOptions& options) {
  auto tx = Transaction::begin(db);
  HERITAGE_TRY(tx);
  HERITAGE_TRY(insert_study(db, {protocol.id, protocol.title, protocol.seed, options.at_utc, kToolVersion}));
  const std::string digest = sha256_hex(protocol.source_text);
  HERITAGE_TRY(insert_protocol_snapshot(db, {digest, protocol.source_path.string(), protocol.source_text, options.at_utc}));
  if (options.populate) HERITAGE_TRY(options.populate(db, protocol));
  nlohmann::json details = {{"protocol_id", protocol.id}, {"protocol_sha256", digest}, {"seed", protocol.seed},
                            {"target_n", protocol.target_n}, {"tool_version", kToolVersion}};
  HERITAGE_TRY(append_audit(db, {options.at_utc, options.actor, "study_init", protocol.id, details.dump()}));
  return tx->commit();
}

}  // namespace

common::Status create_study(const std::filesystem::path& path, const Protocol& protocol, const CreateOptions& options) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec))
    return common::bad_input(path.string(), "", "already exists; refusing to overwrite a study database");
  const auto parent = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(parent, ec))
    return common::bad_input(path.string(), "", "folder '" + parent.string() + "' does not exist");
  std::string tmp_name = ".";  // built by appends: GCC 12 flags "." + std::string as -Wrestrict (a false positive)
  tmp_name.append(path.filename().string()).append(".creating-").append(std::to_string(::getpid()));
  const auto tmp = parent / tmp_name;
  auto cleanup = [&] {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(tmp.string() + suffix, ec);
  };
  cleanup();
  {
    auto db = Database::open(tmp, OpenOptions{.create = true, .must_not_exist = true, .scratch = options.scratch});
    if (!db.ok()) {
      cleanup();
      return db.error();
    }
    common::Status s = migrate(*db);
    if (s.ok()) s = write_rows(*db, protocol, options);
    if (s.ok()) s = db->exec("PRAGMA wal_checkpoint(TRUNCATE)");
    if (!s.ok()) {
      cleanup();
      common::Error e = s.error();
      e.file = e.file == tmp.string() ? path.string() : e.file;
      return e;
    }
  }  // closed: the WAL is checkpointed and removed
  // link() + unlink() refuses to replace a file that appeared meanwhile.
  if (::link(tmp.c_str(), path.c_str()) != 0) {
    cleanup();
    return common::failure(path.string(), "", "cannot move the new database into place");
  }
  cleanup();
  return {};
}

common::Result<Database> open_study(const std::filesystem::path& path, bool read_only, bool scratch) {
  auto db = Database::open(path, OpenOptions{.read_only = read_only, .integrity_check = !scratch, .scratch = scratch});
  HERITAGE_TRY(db);
  auto version = schema_version(*db);
  HERITAGE_TRY(version);
  if (*version == 0) return common::bad_input(path.string(), "", "is not a Heritage study database (no schema_version)");
  if (*version > latest_schema_version() || !read_only) HERITAGE_TRY(migrate(*db));
  return db;
}

}  // namespace heritage::study::store
