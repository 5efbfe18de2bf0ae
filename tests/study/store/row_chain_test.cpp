// The row chain (study/store/row_chain.hpp): every primary row bound into one
// hash chain when committed. A study with rows in every chained table, then
// for each table an UPDATE, a DELETE and an INSERT made behind Heritage's back
// with the guard triggers dropped: `study verify` names the table, the key
// and (for an UPDATE) the column, and exits 1. Also truncation against
// --expect-head, an export edited by one byte, the migration of a database
// from before the chain, and the one-line refusal of a corrupted file by
// every command that opens a study database.
#include <fstream>
#include <random>

#include "study/session/correction.hpp"
#include "study/session/session.hpp"
#include "study/store/audit.hpp"
#include "study/store/migrations.hpp"
#include "study/store/provenance.hpp"
#include "study/store/recordings.hpp"
#include "study/store/row_chain.hpp"
#include "tests/study/support/study_protocol_fixture.hpp"
#include "tests/study/support/tlx_test_data.hpp"

namespace heritage::study {
namespace {

// One way to change a table outside Heritage.
struct Tamper {
  const char* table;
  const char* update;  // SQL; the column it changes is named in `column`
  const char* column;
  const char* remove;
  const char* insert;
};

// Every chained table, each with an UPDATE of one column, a DELETE of one row
// and an INSERT of a new row (a copy of one with another key).
const std::vector<Tamper>& tampers() {
  static const std::vector<Tamper> all = {
      {"study", "UPDATE study SET seed = seed + 1", "seed", "DELETE FROM study",
       // CHECK (id = 1) allows one study row: the table is rebuilt without it.
       "DROP TABLE study; CREATE TABLE study (id INTEGER PRIMARY KEY, protocol_id, title, seed, created_utc, tool_version); "
       "INSERT INTO study VALUES (2, 'x', 'x', 1, 'x', 'x')"},
      {"protocol_snapshot", "UPDATE protocol_snapshot SET source_path = '/elsewhere.json'", "source_path", "DELETE FROM protocol_snapshot",
       "INSERT INTO protocol_snapshot (sha256, source_path, json, loaded_utc) SELECT 'f' || sha256, source_path, json, loaded_utc "
       "FROM protocol_snapshot"},
      {"analysis_plan_seal", "UPDATE analysis_plan_seal SET sealed_utc = 'x'", "sealed_utc", "DELETE FROM analysis_plan_seal",
       "INSERT INTO analysis_plan_seal (snapshot_id, sha256, sealed_utc) SELECT snapshot_id + 1, sha256, sealed_utc "
       "FROM analysis_plan_seal"},
      {"allocation", "UPDATE allocation SET arm = '{}' WHERE slot = (SELECT max(slot) FROM allocation)", "arm",
       "DELETE FROM allocation WHERE slot = (SELECT max(slot) FROM allocation)",
       "INSERT INTO allocation (slot, stratum, stratum_position, block_index, block_size, arm, within_order) "
       "SELECT slot + 1000, stratum, stratum_position + 1000, block_index, block_size, arm, within_order FROM allocation LIMIT 1"},
      {"participant", "UPDATE participant SET age_years = 99 WHERE id = 1", "age_years", "DELETE FROM participant WHERE id = 1",
       "INSERT INTO participant (code, gender, age_years, simulated, enrolled_utc) VALUES ('P-FAKE-0001', 'F', 30, 0, 'x')"},
      {"session", "UPDATE session SET state = 'complete' WHERE id = 2", "state", "DELETE FROM session WHERE id = 2",
       "INSERT INTO session (participant_id, state, step_index, created_utc, updated_utc) VALUES (77, 'created', 0, 'x', 'x')"},
      {"session_environment", "UPDATE session_environment SET gl_renderer = 'other'", "gl_renderer", "DELETE FROM session_environment",
       "INSERT INTO session_environment (session_id, recorded_utc, heritage_version, git_commit, haptic_device, openhaptics_version, "
       "xr_runtime, gl_renderer, gl_version) SELECT session_id, recorded_utc, heritage_version, git_commit, haptic_device, "
       "openhaptics_version, xr_runtime, gl_renderer, gl_version FROM session_environment"},
      {"session_transition", "UPDATE session_transition SET note = 'edited' WHERE id = 1", "note", "DELETE FROM session_transition WHERE id = 1",
       "INSERT INTO session_transition (session_id, from_state, to_state, step_index, at_utc, note) VALUES (1, 'task', 'task', 0, 'x', '')"},
      {"withdrawal", "UPDATE withdrawal SET reason = 'edited'", "reason", "DELETE FROM withdrawal",
       "INSERT INTO withdrawal (participant_id, reason, at_utc) VALUES (1, 'fake', 'x')"},
      {"trial", "UPDATE trial SET status = 'interrupted' WHERE id = 1", "status", "DELETE FROM trial WHERE id = 1",
       "INSERT INTO trial (session_id, task, within_level, trial_index, attempt, practice, status, condition_json, started_utc) "
       "SELECT session_id, task, within_level, trial_index, attempt + 10, practice, status, condition_json, started_utc FROM trial LIMIT 1"},
      {"trial_metric", "UPDATE trial_metric SET value = value + 1 WHERE name = 'tct_s' AND trial_id = 1", "value",
       "DELETE FROM trial_metric WHERE name = 'tct_s' AND trial_id = 1",
       "INSERT INTO trial_metric (trial_id, name, value, unit) VALUES (1, 'extra_s', 1.0, 's')"},
      {"event", "UPDATE event SET t_s = t_s + 0.5 WHERE id = 1", "t_s", "DELETE FROM event WHERE id = 1",
       "INSERT INTO event (trial_id, t_s, kind, data_json) VALUES (1, 0.25, 'puncture', '{}')"},
      {"telemetry_chunk", "UPDATE telemetry_chunk SET data = X'00112233'", "data", "DELETE FROM telemetry_chunk",
       "INSERT INTO telemetry_chunk (trial_id, chunk_index, t0_s, rate_Hz, sample_count, dropped_count, format, data) "
       "SELECT trial_id, chunk_index + 1, t0_s, rate_Hz, sample_count, dropped_count, format, data FROM telemetry_chunk"},
      {"questionnaire_response", "UPDATE questionnaire_response SET value = 7 WHERE id = 1", "value",
       "DELETE FROM questionnaire_response WHERE id = 1",
       "INSERT INTO questionnaire_response (session_id, instrument, task, item, value, recorded_utc) "
       "VALUES (1, 'realism_likert7', 'zzz', 'realism', 1, 'x')"},
      {"tlx_presentation", "UPDATE tlx_presentation SET order_seed = '1' WHERE position = 3", "order_seed",
       "DELETE FROM tlx_presentation WHERE position = 15",
       "INSERT INTO tlx_presentation (session_id, task, position, pair_index, left_item, right_item, chosen, order_seed) "
       "SELECT session_id, task || '-copy', position, pair_index, left_item, right_item, chosen, order_seed FROM tlx_presentation "
       "WHERE position = 1"},
      {"practice_skip", "UPDATE practice_skip SET at_utc = 'x'", "at_utc", "DELETE FROM practice_skip",
       "INSERT INTO practice_skip (session_id, task, at_utc) VALUES (99, 'x', 'x')"},
      {"task_abort", "UPDATE task_abort SET reason = 'edited'", "reason", "DELETE FROM task_abort",
       "INSERT INTO task_abort (session_id, task, reason, at_utc) VALUES (99, 'x', 'fake', 'x')"},
      {"correction", "UPDATE correction SET new_value = '1'", "new_value", "DELETE FROM correction",
       "INSERT INTO correction (table_name, row_key, column_name, old_value, new_value, reason, at_utc) "
       "SELECT table_name, row_key, column_name, old_value, new_value, reason, at_utc FROM correction"},
      {"audit_log", "UPDATE audit_log SET actor = 'someone' WHERE seq = 1", "actor", "DELETE FROM audit_log WHERE seq = (SELECT max(seq) FROM audit_log)",
       "INSERT INTO audit_log (seq, at_utc, actor, action, subject, details_json, prev_hash, hash) "
       "SELECT seq + 1, at_utc, actor, action, subject, details_json, hash, 'f' || hash FROM audit_log ORDER BY seq DESC LIMIT 1"},
  };
  return all;
}

// Drops every guard trigger, as someone editing the file would.
std::string drop_triggers(store::Database& db) {
  auto q = db.prepare("SELECT name FROM sqlite_master WHERE type = 'trigger'");
  std::string sql;
  EXPECT_TRUE(q.ok());
  while (*q->step()) sql += "DROP TRIGGER " + q->column_text(0) + "; ";
  return sql;
}

// Whether `text` has `before` followed by a chain head (64 hex digits and " (").
bool has_head_after(const std::string& text, const std::string& before) {
  const size_t at = text.find(before);
  if (at == std::string::npos || text.size() < at + before.size() + 66) return false;
  const std::string head = text.substr(at + before.size(), 64);
  return head.find_first_not_of("0123456789abcdef") == std::string::npos && text.substr(at + before.size() + 64, 2) == " (";
}

class RowChainTest : public testing::StudyDbTest {
 protected:
  testing::CommandResult run(const std::string& args) { return testing::run_command(testing::heritage_bin().string() + " " + args); }

  // A study with rows in every chained table.
  void build() {
    auto j = testing::small_protocol_json();
    for (auto& t : j["tasks"]) {
      t["trials"] = 1;
      t["practice_trial"] = true;
    }
    make_study(j);
    Session a = enroll_one(5, 'F', 25);
    ASSERT_TRUE(a.record_environment({"mouse", "", "", "llvmpipe (test)", "4.5 (test)"}, common::virtual_utc(2)).ok());
    const std::string task_a = a.condition().tasks[0].task_id, task_b = a.condition().tasks[1].task_id;
    for (int k = 0; k < 2; ++k) {  // practice, then the counted trial of task a
      auto t = a.begin_trial(common::virtual_utc(10 + k));
      ASSERT_TRUE(t.ok()) << t.error().message();
      if (k == 0) {
        auto tx = store::Transaction::begin(*db_);
        ASSERT_TRUE(tx.ok());
        ASSERT_TRUE(store::insert_event(*db_, {t->trial_id, 0.5, "contact_begin", "{}"}).ok());
        const std::vector<std::byte> blob(64, std::byte{7});
        ASSERT_TRUE(store::insert_telemetry_chunk(*db_, {t->trial_id, 0, 0.0, 1000.0, 1, 0, "test.v1", blob}).ok());
        ASSERT_TRUE(tx->commit().ok());
      }
      ASSERT_TRUE(a.end_trial(*t, {{"tct_s", 40.0 + k, "s"}, {"error_rate_percent", 5, "percent"}}, common::virtual_utc(10.5 + k)).ok());
    }
    ASSERT_TRUE(a.skip_practice(task_b, common::virtual_utc(20)).ok());
    ASSERT_TRUE(a.abort_task(task_b, "participant felt dizzy", common::virtual_utc(21)).ok());
    ASSERT_EQ(a.state(), SessionState::questionnaires);
    const auto shown = presentation_for_test();
    ASSERT_TRUE(a.record_tlx(task_a, response_for(shown), common::virtual_utc(22), shown).ok());
    ASSERT_TRUE(a.record_realism(task_a, 5, common::virtual_utc(22)).ok());
    code_ = a.code();
    ASSERT_TRUE(append_correction(*db_, {"participant", code_, {{"age_years", "26"}}, "typo at enrollment"}, common::virtual_utc(23), "test")
                    .ok());
    Session b = enroll_one(6, 'M', 30);
    ASSERT_TRUE(b.withdraw("moved away", common::virtual_utc(30)).ok());
    for (const auto& t : tampers()) ASSERT_GT(count(std::string("SELECT count(*) FROM ") + t.table), 0) << t.table;
    db_.reset();
  }
  std::filesystem::path copy(const std::string& name) {
    const auto to = scratch() / name;
    std::filesystem::copy_file(db_path_, to, std::filesystem::copy_options::overwrite_existing);
    return to;
  }
  std::string verify(const std::filesystem::path& db, const std::string& more = "") {
    auto r = run("study verify --db " + db.string() + more);
    last_exit_ = r.exit_code;
    return r.output;
  }
  std::string code_;
  int last_exit_ = 0;
};

TEST_F(RowChainTest, AnUntouchedStudyVerifies) {
  build();
  const std::string out = verify(db_path_);
  EXPECT_EQ(last_exit_, 0) << out;
  EXPECT_NE(out.find("row chain: ok ("), std::string::npos) << out;
  EXPECT_TRUE(has_head_after(out, " chain entries; head ")) << out;
}

TEST_F(RowChainTest, EveryTableUpdatedDeletedOrInsertedOutsideHeritageIsNamed) {
  build();
  std::string triggers;
  {
    auto db = store::open_study(db_path_, true);
    ASSERT_TRUE(db.ok());
    triggers = drop_triggers(*db);
  }
  int n = 0;
  for (const auto& t : tampers()) {
    const struct {
      const char* what;
      const char* sql;
      std::vector<std::string> expect;  // in this order on the BROKEN line
    } cases[] = {
        {"update", t.update, {std::string(", column ") + t.column + ": stored ", "changed outside Heritage"}},
        {"delete", t.remove, {"deleted outside Heritage"}},
        {"insert", t.insert, {"inserted outside Heritage"}},
    };
    for (const auto& c : cases) {
      const auto db = copy("tampered-" + std::to_string(n++) + ".db");
      testing::raw_sql(db, triggers + c.sql);
      const std::string out = verify(db);
      EXPECT_EQ(last_exit_, 1) << t.table << " " << c.what << "\n" << out;
      size_t at = out.find(std::string("row chain: BROKEN: table ") + t.table + ", key ");
      EXPECT_NE(at, std::string::npos) << t.table << " " << c.what << "\n" << out;
      const size_t line_end = out.find('\n', at);
      for (const auto& part : c.expect) {
        at = at == std::string::npos ? at : out.find(part, at);
        EXPECT_LT(at, line_end) << t.table << " " << c.what << ": " << part << "\n" << out;
      }
    }
  }
}

TEST_F(RowChainTest, TheUpdateOfTheIssueIsCaughtWithTheMetricNamed) {
  build();
  const auto db = copy("metric.db");
  testing::raw_sql(db, "UPDATE trial_metric SET value = value + 1 WHERE name = 'tct_s' AND trial_id = 1;");
  const std::string out = verify(db);
  EXPECT_EQ(last_exit_, 1) << out;
  EXPECT_NE(out.find("row chain: BROKEN: table trial_metric, key trial_id=1, name=tct_s, column value: stored 41, chained 40"),
            std::string::npos)
      << out;
}

TEST_F(RowChainTest, TruncationIsCaughtWithTheNotedHead) {
  build();
  std::string noted;
  std::int64_t rows = 0;
  {
    // The day's last writes: three events of the last trial.
    auto db = store::open_study(db_path_);
    ASSERT_TRUE(db.ok());
    auto tx = store::Transaction::begin(*db);
    ASSERT_TRUE(tx.ok());
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(store::insert_event(*db, {2, 1.0 + k, "contact_begin", "{}"}).ok());
    ASSERT_TRUE(tx->commit().ok());
    auto head = store::chain_head(*db);
    ASSERT_TRUE(head.ok() && head->has_value());
    noted = (*head)->hash;
    rows = (*head)->rows;
  }
  auto status = run("study status --db " + db_path_.string());
  EXPECT_NE(status.output.find("chain head: " + noted + " (" + std::to_string(rows) + " rows)"), std::string::npos) << status.output;
  EXPECT_NE(verify(db_path_, " --expect-head " + noted).find("expected head: found in the chain"), std::string::npos);
  EXPECT_EQ(last_exit_, 0);

  // Those rows and their chain entries deleted together: the shorter chain is valid on its own.
  const auto db = copy("truncated.db");
  testing::raw_sql(db, "DROP TRIGGER row_chain_no_delete; DELETE FROM event WHERE id > (SELECT max(id) - 3 FROM event); "
                       "DELETE FROM row_chain WHERE seq > (SELECT max(seq) - 3 FROM row_chain);");
  const std::string plain = verify(db);
  EXPECT_EQ(last_exit_, 0) << plain;
  const std::string anchored = verify(db, " --expect-head " + noted);
  EXPECT_EQ(last_exit_, 1) << anchored;
  EXPECT_NE(anchored.find("expected head: NOT in the chain (rows were removed since it was noted"), std::string::npos) << anchored;
  auto bad = run("study verify --db " + db.string() + " --expect-head nothex");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
}

TEST_F(RowChainTest, AnExportEditedByOneByteIsCaught) {
  build();
  const auto out = scratch() / "out.csv";
  const auto sidecar = scratch() / "out.csv.provenance.json";
  auto e = run("study export --db " + db_path_.string() + " --format csv --out " + out.string() + " --provenance " +
               sidecar.string());
  ASSERT_EQ(e.exit_code, 0) << e.output;
  EXPECT_TRUE(has_head_after(e.output, "chain head ")) << e.output;
  EXPECT_NE(e.output.find("seed "), std::string::npos) << e.output;
  ASSERT_TRUE(std::filesystem::exists(sidecar));
  {
    std::ifstream in(sidecar);
    const auto j = nlohmann::json::parse(in);
    for (const char* field : {"heritage_version", "git_commit", "protocol_sha256", "analysis_plan_sha256", "seed", "chain_head", "sessions"})
      EXPECT_TRUE(j["provenance"].contains(field)) << field;
    EXPECT_EQ(j["provenance"]["analysis_plan_sha256"].get<std::string>().size(), 64u);  // the small protocol's plan
    ASSERT_EQ(j["provenance"]["sessions"].size(), 1u);
    EXPECT_EQ(j["provenance"]["sessions"][0]["gl_renderer"], "llvmpipe (test)");
  }
  std::string ok = verify(db_path_, " --export " + out.string());
  EXPECT_EQ(last_exit_, 0) << ok;
  EXPECT_NE(ok.find("export " + out.string() + ": ok"), std::string::npos) << ok;
  ok = verify(db_path_, " --export " + sidecar.string());
  EXPECT_EQ(last_exit_, 0) << ok;

  std::string bytes;
  {
    std::ifstream in(out, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(bytes.size(), 100u);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 1);
  std::ofstream(out, std::ios::binary | std::ios::trunc) << bytes;
  const std::string edited = verify(db_path_, " --export " + out.string());
  EXPECT_EQ(last_exit_, 1) << edited;
  EXPECT_NE(edited.find("does NOT match any export this database wrote"), std::string::npos) << edited;
}

TEST_F(RowChainTest, ADatabaseFromBeforeTheChainIsChainedByItsMigrationAndSaysSo) {
  build();
  {
    // Take the study back to schema v3 (as written by the previous release).
    auto raw = store::Database::open(db_path_, store::OpenOptions{});
    ASSERT_TRUE(raw.ok()) << raw.error().message();
    ASSERT_TRUE(raw->exec("DROP TABLE IF EXISTS analysis_plan_seal; DROP TABLE row_chain; DROP TABLE session_environment; "
                          "DELETE FROM schema_version WHERE version >= 4").ok());
  }
  const std::string before = verify(db_path_);
  EXPECT_NE(before.find("row chain: none (schema version 3"), std::string::npos) << before;
  {
    auto db = store::open_study(db_path_);  // read-write: migrates
    ASSERT_TRUE(db.ok()) << db.error().message();
    EXPECT_EQ(*store::schema_version(*db), store::latest_schema_version());
    auto rows = store::audit_rows(*db, "row_chain");  // actor "migration", action "row_chain"
    ASSERT_TRUE(rows.ok());
    ASSERT_EQ(rows->size(), 1u);
    EXPECT_EQ(rows->front().entry.actor, "migration");
    EXPECT_NE(rows->front().entry.details_json.find("only as trustworthy as the file was"), std::string::npos);
    EXPECT_NE(rows->front().entry.details_json.find("\"rows_chained\""), std::string::npos);
  }
  const std::string after = verify(db_path_);
  EXPECT_EQ(last_exit_, 0) << after;
  EXPECT_NE(after.find("row chain: ok"), std::string::npos) << after;
  const auto db = copy("migrated-tampered.db");
  testing::raw_sql(db, "DROP TRIGGER practice_skip_no_update; UPDATE practice_skip SET at_utc = 'x'");
  const std::string tampered = verify(db);
  EXPECT_EQ(last_exit_, 1) << tampered;
  EXPECT_NE(tampered.find("table practice_skip"), std::string::npos) << tampered;
}

TEST_F(RowChainTest, EveryCommandThatOpensAStudyRefusesACorruptedFileInOneLine) {
  build();
  const auto db = copy("corrupt.db");
  {
    std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(0, std::ios::end);
    const auto size = static_cast<std::int64_t>(f.tellg());
    const std::int64_t pages = size / 4096;
    ASSERT_GE(pages, 20);
    std::mt19937 rng(17);
    std::vector<std::int64_t> all;
    for (std::int64_t p = 1; p < pages; ++p) all.push_back(p);  // page 1 holds the header: keep it, so SQLite opens the file
    std::shuffle(all.begin(), all.end(), rng);
    for (int k = 0; k < 20 && k < static_cast<int>(all.size()); ++k) {
      std::string junk(4096, '\0');
      for (auto& c : junk) c = static_cast<char>(rng());
      f.seekp(all[static_cast<size_t>(k)] * 4096);
      f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
    }
  }
  const std::string d = " --db " + db.string();
  const std::vector<std::string> commands = {
      "study status" + d,
      "study enroll" + d + " --gender F --age 30",
      "study withdraw" + d + " --participant " + code_ + " --reason x",
      "study correct" + d + " --table participant --row " + code_ + " --column age_years --value 40 --reason x",
      "study export" + d + " --format csv --out " + (scratch() / "c.csv").string() + " --provenance " + (scratch() / "c.json").string(),
      "analyze" + d,
      "session run" + d + " --participant " + code_,
  };
  for (const auto& c : commands) {
    auto r = run(c);
    EXPECT_EQ(r.exit_code, 2) << c << "\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c << "\n" << r.output;
    EXPECT_NE(r.output.find(db.string()), std::string::npos) << c << "\n" << r.output;
  }
  // verify reports a failed integrity check among its findings (exit 1) when
  // it can read the schema at all, and refuses the file in one line otherwise.
  auto v = run("study verify" + d);
  if (v.exit_code == 2) {
    EXPECT_EQ(std::count(v.output.begin(), v.output.end(), '\n'), 1) << v.output;
  } else {
    EXPECT_EQ(v.exit_code, 1) << v.output;
    EXPECT_NE(v.output.find("integrity: FAILED"), std::string::npos) << v.output;
  }
}

}  // namespace
}  // namespace heritage::study
