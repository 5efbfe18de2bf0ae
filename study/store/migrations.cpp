#include "study/store/migrations.hpp"

#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "common/clock.hpp"
#include "study/store/audit.hpp"
#include "study/store/protocol_snapshot.hpp"
#include "study/store/row_chain.hpp"

namespace heritage::study::store {

std::vector<Migration> known_migrations() {
  std::vector<Migration> out;
  for (const auto& m : embedded_migrations()) {
    const std::string file = m.file_name;
    CHECK(file.size() > 8 && file[3] == '_');
    Migration mig{std::atoi(file.substr(0, 3).c_str()), file.substr(4, file.size() - 8), m.sql};
    CHECK_EQ(mig.version, static_cast<int>(out.size()) + 1);  // contiguous from 001
    out.push_back(std::move(mig));
  }
  return out;
}

namespace {

// Migrations row_chain and analysis_plan_seal need SHA-256, which SQL lacks:
// after their tables exist, the first chains the rows the database already
// has and the second seals the plan its protocol snapshot declares. An
// upgraded study says so in its audit log (a new, empty database has
// nothing to chain or seal).
Status after_migration(Database& db, const Migration& m) {
  const std::string now = common::system_utc_now();
  std::int64_t done = 0;
  const char* count_key = nullptr;
  const char* note = nullptr;
  if (m.name == "row_chain") {
    auto chained = chain_existing_rows(db);
    HERITAGE_TRY(chained);
    done = *chained;
    count_key = "rows_chained";
    note = "rows written before this migration were chained as the file held them; they are only as trustworthy as "
           "the file was before it";
  } else if (m.name == "analysis_plan_seal") {
    auto sealed = seal_existing_plans(db, now);
    HERITAGE_TRY(sealed);
    done = *sealed;
    count_key = "plans_sealed";
    note = "the analysis plan was sealed by this migration, after the study was created: it is the plan the protocol "
           "snapshot held then, and only as trustworthy as the file was before it";
  }
  if (done == 0) return {};
  const nlohmann::json details = {{"schema_version", m.version}, {count_key, done}, {"note", note}};
  HERITAGE_TRY(append_audit(db, {now, "migration", m.name, "", details.dump()}));
  return {};
}

}  // namespace

int latest_schema_version() { return static_cast<int>(known_migrations().size()); }

Result<bool> has_table(Database& db, const std::string& name) {
  auto q = db.prepare("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = ?1");
  HERITAGE_TRY(q);
  q->bind(1, name);
  std::int64_t n = 0;
  HERITAGE_TRY(read_one_row(*q, [&](Statement& r) { n = r.column_int(0); }));
  return n > 0;
}

Result<int> schema_version(Database& db) {
  auto has = has_table(db, "schema_version");
  HERITAGE_TRY(has);
  if (!*has) return 0;
  auto q = db.prepare("SELECT coalesce(max(version), 0) FROM schema_version");
  HERITAGE_TRY(q);
  int version = 0;
  HERITAGE_TRY(read_one_row(*q, [&](Statement& r) { version = static_cast<int>(r.column_int(0)); }));
  return version;
}

Status migrate(Database& db, int target, std::vector<Migration> migrations) {
  const int latest = static_cast<int>(migrations.size());
  if (target < 0) target = latest;
  CHECK_LE(target, latest);
  auto current = schema_version(db);
  HERITAGE_TRY(current);
  if (*current > latest)
    return common::bad_input(db.path(), "schema_version",
                             "database schema version " + std::to_string(*current) +
                                 " is newer than this build of heritage knows (" + std::to_string(latest) +
                                 "); use a newer heritage");
  HERITAGE_TRY(db.exec(
      "CREATE TABLE IF NOT EXISTS schema_version (version INTEGER PRIMARY KEY, name TEXT NOT NULL, "
      "applied_utc TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ','now')))"));
  for (int v = *current + 1; v <= target; ++v) {
    const Migration& m = migrations[static_cast<size_t>(v - 1)];
    auto tx = Transaction::begin(db);
    HERITAGE_TRY(tx);
    if (auto s = db.exec(m.sql); !s.ok())
      return common::failure(db.path(), "migration " + std::to_string(v) + " (" + m.name + ")", s.error().reason);
    HERITAGE_TRY(after_migration(db, m));
    auto ins = db.prepare("INSERT INTO schema_version (version, name) VALUES (?1, ?2)");
    HERITAGE_TRY(ins);
    ins->bind(1, v).bind(2, m.name);
    HERITAGE_TRY(ins->run());
    HERITAGE_TRY(tx->commit());
  }
  return {};
}

}  // namespace heritage::study::store
