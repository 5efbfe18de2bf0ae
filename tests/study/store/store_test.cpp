// The SQLite store: opening policy, migrations, file mode, integrity check,
// the append-only audit chain, and atomic study creation.
#include <sys/stat.h>

#include <fstream>

#include "study/protocol/loader.hpp"
#include "study/store/audit.hpp"
#include "study/store/database.hpp"
#include "study/store/migrations.hpp"
#include "study/store/protocol_snapshot.hpp"
#include "study/store/study_store.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study::store {
namespace {

class StoreTest : public testing::HeritageTest {
 protected:
  Database fresh(const std::string& name = "s.db") {
    auto db = Database::open(scratch() / name, OpenOptions{.create = true});
    EXPECT_TRUE(db.ok()) << (db.ok() ? "" : db.error().message());
    return std::move(db).value();
  }
  // A table of `rows` 200-byte texts, checkpointed into the main file.
  static void fill(Database& db, int rows) {
    ASSERT_TRUE(db.exec("CREATE TABLE filler (x TEXT)").ok());
    auto ins = db.prepare("INSERT INTO filler VALUES (?1)");
    for (int i = 0; i < rows; ++i) {
      ins->bind(1, std::string(200, static_cast<char>('a' + i % 26)));
      ASSERT_TRUE(ins->run().ok());
    }
    ASSERT_TRUE(db.exec("PRAGMA wal_checkpoint(TRUNCATE)").ok());
  }
  static std::string pragma(Database& db, const char* sql) {
    auto q = db.prepare(sql);
    EXPECT_TRUE(q.ok());
    EXPECT_TRUE(*q->step());
    return q->column_text(0);
  }
  static std::int64_t count(Database& db, const std::string& table) {
    auto q = db.prepare("SELECT count(*) FROM " + table);
    EXPECT_TRUE(q.ok());
    EXPECT_TRUE(*q->step());
    return q->column_int(0);
  }
  Protocol replication() {
    auto p = load_protocol(testing::source_dir() / "protocols/paper-replication.json");
    EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().message());
    return std::move(p).value();
  }
};

TEST_F(StoreTest, OpenAppliesThePolicy) {
  Database db = fresh();
  EXPECT_EQ(pragma(db, "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(pragma(db, "PRAGMA synchronous"), "2");  // FULL
  EXPECT_EQ(pragma(db, "PRAGMA foreign_keys"), "1");
  EXPECT_EQ(pragma(db, "PRAGMA busy_timeout"), "10000");
}

TEST_F(StoreTest, NewFileIsMode0600) {
  Database db = fresh();
  ASSERT_TRUE(migrate(db).ok());
  struct stat st {};
  ASSERT_EQ(::stat((scratch() / "s.db").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  struct stat wal {};
  ASSERT_EQ(::stat((scratch() / "s.db-wal").c_str(), &wal), 0);
  EXPECT_EQ(wal.st_mode & 0777, 0600u);
}

TEST_F(StoreTest, MissingFileWithoutCreateIsBadInput) {
  auto db = Database::open(scratch() / "none.db", OpenOptions{});
  ASSERT_FALSE(db.ok());
  EXPECT_EQ(db.error().exit_code(), 2);
  EXPECT_FALSE(std::filesystem::exists(scratch() / "none.db"));
}

TEST_F(StoreTest, MigrationsApplyInOrderAndOnce) {
  Database db = fresh();
  EXPECT_EQ(*schema_version(db), 0);
  ASSERT_TRUE(migrate(db).ok());
  EXPECT_EQ(*schema_version(db), latest_schema_version());
  EXPECT_GE(latest_schema_version(), 1);
  ASSERT_TRUE(migrate(db).ok());  // idempotent
  EXPECT_EQ(count(db, "schema_version"), latest_schema_version());
  for (const char* table : {"study", "protocol_snapshot", "participant", "allocation", "session", "trial",
                            "trial_metric", "questionnaire_response", "event", "telemetry_chunk", "audit_log"})
    EXPECT_EQ(count(db, table), 0) << table;
}

TEST_F(StoreTest, FailingMigrationRollsBackItsTransaction) {
  Database db = fresh();
  std::vector<Migration> migrations = known_migrations();
  migrations.push_back({static_cast<int>(migrations.size()) + 1, "broken",
                        "CREATE TABLE half_done (x INTEGER); INSERT INTO no_such_table VALUES (1);"});
  Status s = migrate(db, -1, migrations);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().field.find("broken"), std::string::npos);
  EXPECT_EQ(*schema_version(db), latest_schema_version());
  auto q = db.prepare("SELECT count(*) FROM sqlite_master WHERE name = 'half_done'");
  ASSERT_TRUE(*q->step());
  EXPECT_EQ(q->column_int(0), 0);
}

TEST_F(StoreTest, NewerSchemaIsRefused) {
  {
    Database db = fresh();
    ASSERT_TRUE(migrate(db).ok());
    ASSERT_TRUE(db.exec("INSERT INTO schema_version (version, name) VALUES (99, 'from_the_future')").ok());
  }
  auto db = Database::open(scratch() / "s.db", OpenOptions{});
  ASSERT_TRUE(db.ok());
  Status s = migrate(*db);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().exit_code(), 2);
  EXPECT_NE(s.error().reason.find("newer"), std::string::npos);
  EXPECT_NE(s.error().reason.find("99"), std::string::npos);
}

TEST_F(StoreTest, CorruptFileFailsTheIntegrityCheck) {
  {
    Database db = fresh();
    ASSERT_TRUE(migrate(db).ok());
    ASSERT_NO_FATAL_FAILURE(fill(db, 2000));
  }
  {
    std::fstream f(scratch() / "s.db", std::ios::in | std::ios::out | std::ios::binary);
    const std::string junk(4096, '\x5a');
    for (std::streamoff page : {4, 9, 20}) {  // interior pages, not the header
      f.seekp(page * 4096);
      f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
    }
  }
  auto db = Database::open(scratch() / "s.db", OpenOptions{});
  ASSERT_FALSE(db.ok());
  EXPECT_EQ(db.error().exit_code(), 2);
  EXPECT_EQ(db.error().file, (scratch() / "s.db").string());
}

// Found by fuzz/study_db_fuzz.cpp: SQLite's integrity report of a damaged
// b-tree spans lines ("*** in database main ***\nOn tree page N cell K: ...");
// the refusal is one line all the same.
TEST_F(StoreTest, IntegrityReportIsOneLine) {
  {
    Database db = fresh();
    ASSERT_NO_FATAL_FAILURE(fill(db, 200));
  }
  const auto path = scratch() / "s.db";
  const auto last_page = static_cast<std::streamoff>(std::filesystem::file_size(path) / 4096) - 1;
  {
    // The last page is a leaf of filler: its first cell pointer (after the
    // 8-byte page header) now points into the page's header.
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(last_page * 4096 + 8);
    f.write("\x00\x27", 2);
  }
  auto db = Database::open(path, OpenOptions{});
  ASSERT_FALSE(db.ok());
  EXPECT_EQ(db.error().exit_code(), 2);
  EXPECT_NE(db.error().reason.find("integrity check failed: "), std::string::npos) << db.error().reason;
  EXPECT_EQ(db.error().reason.find('\n'), std::string::npos) << db.error().reason;
}

TEST_F(StoreTest, NotADatabaseIsBadInput) {
  std::ofstream(scratch() / "text.db") << "this is not sqlite, just text that is long enough to have a header....";
  auto db = Database::open(scratch() / "text.db", OpenOptions{});
  ASSERT_FALSE(db.ok());
  EXPECT_EQ(db.error().exit_code(), 2);
}

TEST_F(StoreTest, AuditChainVerifiesAndDetectsTampering) {
  Database db = fresh();
  ASSERT_TRUE(migrate(db).ok());
  for (int i = 0; i < 5; ++i) {
    auto seq = append_audit(db, {"2026-01-01T00:00:0" + std::to_string(i) + "Z", "test", "enroll",
                                 // appends: GCC 12 -O3 flags "x" + std::string&& as -Wrestrict (a false positive)
                                 std::string("P").append(std::to_string(i)), "{\"i\":" + std::to_string(i) + "}"});
    ASSERT_TRUE(seq.ok());
    EXPECT_EQ(*seq, i + 1);
  }
  auto v = verify_audit(db);
  ASSERT_TRUE(v.ok());
  EXPECT_TRUE(v->ok());
  EXPECT_EQ(v->rows, 5);

  // The log is append-only: the schema refuses UPDATE and DELETE.
  EXPECT_FALSE(db.exec("UPDATE audit_log SET subject = 'X' WHERE seq = 3").ok());
  EXPECT_FALSE(db.exec("DELETE FROM audit_log WHERE seq = 5").ok());

  // Someone who drops the trigger and edits a row is caught at that row.
  ASSERT_TRUE(db.exec("DROP TRIGGER audit_log_no_update").ok());
  ASSERT_TRUE(db.exec("UPDATE audit_log SET subject = 'X' WHERE seq = 3").ok());
  v = verify_audit(db);
  ASSERT_TRUE(v.ok());
  ASSERT_FALSE(v->ok());
  EXPECT_EQ(*v->first_broken_seq, 3);
  EXPECT_NE(v->problem.find("content"), std::string::npos);
}

TEST_F(StoreTest, AuditChainDetectsADeletedRow) {
  Database db = fresh();
  ASSERT_TRUE(migrate(db).ok());
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(append_audit(db, {"t", "test", "a", "", "{}"}).ok());
  ASSERT_TRUE(db.exec("DROP TRIGGER audit_log_no_delete").ok());
  ASSERT_TRUE(db.exec("DELETE FROM audit_log WHERE seq = 2").ok());
  auto v = verify_audit(db);
  ASSERT_TRUE(v.ok());
  ASSERT_FALSE(v->ok());
  EXPECT_EQ(*v->first_broken_seq, 3);
}

TEST_F(StoreTest, Sha256MatchesTheStandardVector) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST_F(StoreTest, ForeignKeysAreEnforced) {
  Database db = fresh();
  ASSERT_TRUE(migrate(db).ok());
  EXPECT_FALSE(db.exec("INSERT INTO trial_metric (trial_id, name, value, unit) VALUES (42, 'tct_s', 1.0, 's')").ok());
}

TEST_F(StoreTest, TextIsStoredLiterally) {
  Database db = fresh();
  ASSERT_TRUE(migrate(db).ok());
  const std::string nasty = "x'); DROP TABLE audit_log; --";
  ASSERT_TRUE(append_audit(db, {"t", "test", "note", nasty, "{}"}).ok());
  auto q = db.prepare("SELECT subject FROM audit_log");
  ASSERT_TRUE(*q->step());
  EXPECT_EQ(q->column_text(0), nasty);
  EXPECT_EQ(count(db, "audit_log"), 1);
}

TEST_F(StoreTest, CreateStudyWritesSnapshotAndAudit) {
  const Protocol p = replication();
  const auto path = scratch() / "study.db";
  ASSERT_TRUE(create_study(path, p, CreateOptions{.at_utc = "2026-12-12T00:00:00.000Z"}).ok());
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  auto db = open_study(path);
  ASSERT_TRUE(db.ok()) << db.error().message();
  EXPECT_EQ(read_protocol_snapshot(*db)->json, p.source_text);
  EXPECT_EQ(count(*db, "study"), 1);
  auto v = verify_audit(*db);
  ASSERT_TRUE(v.ok());
  EXPECT_TRUE(v->ok());
  EXPECT_EQ(v->rows, 1);
  // No temporary file is left beside it.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(scratch())) files += e.path().filename().string()[0] == '.';
  EXPECT_EQ(files, 0);
}

TEST_F(StoreTest, CreateStudyRefusesAnExistingFileAndLeavesItAlone) {
  const auto path = scratch() / "study.db";
  std::ofstream(path) << "precious";
  Status s = create_study(path, replication(), CreateOptions{.at_utc = "t"});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().exit_code(), 2);
  std::ifstream in(path);
  std::string content;
  in >> content;
  EXPECT_EQ(content, "precious");
}

TEST_F(StoreTest, FailedPopulateLeavesNoFile) {
  const auto path = scratch() / "study.db";
  CreateOptions options{.at_utc = "t"};
  options.populate = [](Database&, const Protocol&) -> Status {
    return common::failure("", "", "allocation failed on purpose");
  };
  Status s = create_study(path, replication(), options);
  ASSERT_FALSE(s.ok());
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(std::filesystem::is_empty(scratch()));
}

}  // namespace
}  // namespace heritage::study::store
