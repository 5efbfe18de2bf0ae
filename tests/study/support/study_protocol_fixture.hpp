// Test helpers for the study-management suites: a copy of the replication
// protocol, changed by the test, written into the scratch folder with
// placeholder scene files (the study module only checks that a scene exists;
// it never reads one), and a study database created from it.
#pragma once

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "common/clock.hpp"
#include "study/enrollment/enrollment.hpp"
#include "study/protocol/loader.hpp"
#include "study/session/session.hpp"
#include "study/store/study_store.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::testing {

// Runs `sql` on the database file behind the store's back (to tamper with it,
// or to inject what the API would refuse); a test failure if SQLite refuses.
inline void raw_sql(const std::filesystem::path& db, const std::string& sql) {
  sqlite3* handle = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &handle), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(handle, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(handle);
}

inline nlohmann::json replication_json() {
  std::ifstream in(source_dir() / "protocols/paper-replication.json");
  return nlohmann::json::parse(in);
}

// Writes `j` as dir/protocol.json with placeholder scenes under dir/scenes.
inline std::filesystem::path write_protocol(const std::filesystem::path& dir, nlohmann::json j) {
  std::filesystem::create_directories(dir / "scenes");
  for (auto& t : j["tasks"]) {
    const std::string name = std::filesystem::path(t["scene"].get<std::string>()).filename().string();
    std::ofstream(dir / "scenes" / name) << "{}\n";
    t["scene"] = "scenes/" + name;
  }
  const auto path = dir / "protocol.json";
  std::ofstream(path) << j.dump(2);
  return path;
}

inline study::Protocol load_or_die(const std::filesystem::path& path) {
  auto p = study::load_protocol(path);
  if (!p.ok()) ADD_FAILURE() << p.error().message();
  return std::move(p).value();
}

// A small study: N = 8, 1:1, blocks 2 and 4, n = 2 Blinn-Phong subset, two trials per task.
inline nlohmann::json small_protocol_json() {
  auto j = replication_json();
  j["design"]["target_n"] = 8;
  j["design"]["stratification"]["block_sizes"] = {2, 4};
  j["design"]["overrides"][0]["n"] = 2;
  for (auto& t : j["tasks"]) t["trials"] = 2;
  return j;
}

inline common::Status create_test_study(const std::filesystem::path& db, const study::Protocol& p) {
  study::store::CreateOptions o;
  o.at_utc = common::virtual_utc(0);
  o.actor = "test";
  o.populate = study::populate_allocation;
  return study::store::create_study(db, p, o);
}

// A test with one study database made from a changed small protocol, and
// the session-API helpers the study suites share.
class StudyDbTest : public HeritageTest {
 protected:
  void make_study(const nlohmann::json& j) {
    protocol_ = load_or_die(write_protocol(scratch() / "p", j));
    db_path_ = scratch() / "s.db";
    ASSERT_TRUE(create_test_study(db_path_, protocol_).ok());
    auto db = study::store::open_study(db_path_);
    ASSERT_TRUE(db.ok()) << db.error().message();
    db_.emplace(std::move(*db));
  }
  study::Session enroll_one(int seed = 5, char gender = 'F', int age_years = 25) {
    study::EnrollRequest r;
    r.gender = gender;
    r.age_years = age_years;
    return enroll_request(r, seed);
  }
  // Enrolls r (a code of its own, say) with codes drawn from `seed`.
  study::Session enroll_request(const study::EnrollRequest& r, int seed = 5) {
    auto s = study::Session::enroll(*db_, protocol_, r,
                                    {common::virtual_utc(1), "test", study::seeded_code_source(static_cast<std::uint64_t>(seed))});
    EXPECT_TRUE(s.ok()) << s.error().message();
    return std::move(s).value();
  }
  std::int64_t count(const std::string& sql) {
    auto q = db_->prepare(sql);
    EXPECT_TRUE(q.ok()) << sql;
    EXPECT_TRUE(*q->step());
    return q->column_int(0);
  }
  study::Protocol protocol_;
  std::filesystem::path db_path_;
  std::optional<study::store::Database> db_;
};

}  // namespace heritage::testing
