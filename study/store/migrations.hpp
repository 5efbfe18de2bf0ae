// Schema migrations: data_schema/sqlite/NNN_name.sql, compiled into the
// binary, applied in order, each inside its own transaction, and recorded in
// schema_version. A database whose schema is newer than this build knows is
// refused rather than touched.
#pragma once

#include <string>
#include <vector>

#include "study/store/database.hpp"

namespace heritage::study::store {

struct EmbeddedMigration {
  const char* file_name;  // NNN_name.sql
  const char* sql;
};

// All migrations this build carries, sorted by file name (CMake-generated).
const std::vector<EmbeddedMigration>& embedded_migrations();

struct Migration {
  int version;       // NNN
  std::string name;  // name part of the file
  std::string sql;
};

// Parses and validates the embedded list: versions 1..n, contiguous.
std::vector<Migration> known_migrations();
int latest_schema_version();

// The database's current version (0 for a fresh file).
Result<int> schema_version(Database& db);

// Whether the schema has a table of that name (an older study opened
// read-only lacks the later migrations' tables).
Result<bool> has_table(Database& db, const std::string& name);

// Brings db up to `target` (default: the latest known). Refuses a newer
// database with a bad-input error naming its version.
Status migrate(Database& db, int target = -1, std::vector<Migration> migrations = known_migrations());

}  // namespace heritage::study::store
