#include "study/store/row_chain.hpp"

#include <array>
#include <cstdio>
#include <cstring>
#include <unordered_map>
#include <vector>

#include "common/check.hpp"
#include "study/store/audit.hpp"
#include "study/store/migrations.hpp"
#include "study/store/sha256_stream.hpp"

namespace heritage::study::store {

namespace {

const std::string kGenesisHead(64, '0');

// A chained table: its key columns (which name a row in a finding) and every
// column in the record's fixed order. Order of the list = order of the
// migration's chaining and of verify's scan.
struct ChainedTable {
  const char* name;
  std::vector<const char*> key;
  std::vector<const char*> columns;
};

const std::vector<ChainedTable>& chained_tables() {
  static const std::vector<ChainedTable> all = {
      {"study", {"id"}, {"id", "protocol_id", "title", "seed", "created_utc", "tool_version"}},
      {"protocol_snapshot", {"id"}, {"id", "sha256", "source_path", "json", "loaded_utc"}},
      {"analysis_plan_seal", {"snapshot_id"}, {"snapshot_id", "sha256", "sealed_utc"}},
      {"allocation", {"slot"},
       {"slot", "stratum", "stratum_position", "block_index", "block_size", "arm", "sub_arm", "within_order", "participant_id",
        "revealed_utc"}},
      {"participant", {"code"}, {"id", "code", "gender", "age_years", "simulated", "enrolled_utc"}},
      {"session", {"id"}, {"id", "participant_id", "state", "step_index", "created_utc", "updated_utc"}},
      {"session_environment", {"id"},
       {"id", "session_id", "recorded_utc", "heritage_version", "git_commit", "haptic_device", "openhaptics_version", "xr_runtime",
        "gl_renderer", "gl_version"}},
      {"session_transition", {"id"}, {"id", "session_id", "from_state", "to_state", "step_index", "at_utc", "note"}},
      {"withdrawal", {"id"}, {"id", "participant_id", "reason", "at_utc"}},
      {"trial", {"id"},
       {"id", "session_id", "task", "within_level", "trial_index", "attempt", "practice", "status", "condition_json", "started_utc",
        "ended_utc"}},
      {"trial_metric", {"trial_id", "name"}, {"trial_id", "name", "value", "unit"}},
      {"event", {"id"}, {"id", "trial_id", "t_s", "kind", "data_json"}},
      {"telemetry_chunk", {"id"},
       {"id", "trial_id", "chunk_index", "t0_s", "rate_Hz", "sample_count", "dropped_count", "format", "data"}},
      {"questionnaire_response", {"id"}, {"id", "session_id", "instrument", "task", "item", "value", "recorded_utc"}},
      {"tlx_presentation", {"session_id", "task", "position"},
       {"session_id", "task", "position", "pair_index", "left_item", "right_item", "chosen", "order_seed"}},
      {"practice_skip", {"session_id", "task"}, {"session_id", "task", "at_utc"}},
      {"task_abort", {"session_id", "task"}, {"session_id", "task", "reason", "aborted_trial_id", "at_utc"}},
      {"correction", {"id"}, {"id", "table_name", "row_key", "column_name", "old_value", "new_value", "reason", "at_utc"}},
      {"audit_log", {"seq"}, {"seq", "at_utc", "actor", "action", "subject", "details_json", "prev_hash", "hash"}},
  };
  return all;
}

const ChainedTable& table_spec(std::string_view name) {
  for (const auto& t : chained_tables())
    if (name == t.name) return t;
  common::check_failed(__FILE__, __LINE__, "a chained table", std::string(name));
}

std::string join(const std::vector<const char*>& names, const char* sep, const char* suffix = "") {
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) out.append(i ? sep : "").append(names[i]).append(suffix);
  return out;
}

std::string select_sql(const ChainedTable& t) { return "SELECT " + join(t.columns, ", ") + " FROM " + t.name; }

std::string select_one_sql(const ChainedTable& t) {
  std::string where;
  for (size_t i = 0; i < t.key.size(); ++i) where.append(i ? " AND " : " WHERE ").append(t.key[i]).append(" = ?" + std::to_string(i + 1));
  return select_sql(t) + where;
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_lp(std::string& out, std::string_view bytes) {
  put_u32(out, static_cast<std::uint32_t>(bytes.size()));
  out.append(bytes);
}

std::array<unsigned char, 32> sha256_raw(std::span<const std::byte> bytes) {
  Sha256Stream sha;
  sha.update(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  return sha.digest_final();
}

// A column's value as its record bytes: tag then value.
void put_value(std::string& out, Statement& r, int col) {
  switch (r.column_type(col)) {
    case SQLITE_NULL: out.push_back('N'); break;
    case SQLITE_INTEGER:
      out.push_back('I');
      put_u64(out, static_cast<std::uint64_t>(r.column_int(col)));
      break;
    case SQLITE_FLOAT: {
      out.push_back('R');
      const double v = r.column_double(col);
      std::uint64_t bits = 0;
      std::memcpy(&bits, &v, sizeof bits);
      put_u64(out, bits);
      break;
    }
    case SQLITE_BLOB: {
      out.push_back('D');
      const auto digest = sha256_raw(r.column_blob_view(col));
      out.append(reinterpret_cast<const char*>(digest.data()), digest.size());
      break;
    }
    default:
      out.push_back('T');
      put_lp(out, r.column_text(col));
      break;
  }
}

struct EncodedRow {
  std::string key;
  std::string record;
};

EncodedRow encode_row(const ChainedTable& t, Statement& r) {
  EncodedRow e;
  for (size_t k = 0; k < t.key.size(); ++k) {
    int col = 0;
    while (std::strcmp(t.columns[static_cast<size_t>(col)], t.key[k]) != 0) ++col;
    e.key.append(k ? ", " : "").append(t.key[k]).append("=").append(r.column_text(col));
  }
  put_lp(e.record, t.name);
  put_lp(e.record, e.key);
  for (size_t c = 0; c < t.columns.size(); ++c) {
    put_lp(e.record, t.columns[c]);
    put_value(e.record, r, static_cast<int>(c));
  }
  return e;
}

// One decoded column of a record: name, tag and value bytes.
struct RecordField {
  std::string name;
  char tag = 'N';
  std::string value;
};

std::uint32_t get_u32(std::string_view s, size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + static_cast<size_t>(i)])) << (8 * i);
  return v;
}

// The columns of a record (stops at the first malformed byte: the caller
// then compares what it has).
std::vector<RecordField> decode_fields(std::string_view rec) {
  std::vector<RecordField> out;
  size_t at = 0;
  auto lp = [&](std::string& into) {
    if (at + 4 > rec.size()) return false;
    const size_t n = get_u32(rec, at);
    at += 4;
    if (at + n > rec.size()) return false;
    into.assign(rec.substr(at, n));
    at += n;
    return true;
  };
  std::string skip;
  if (!lp(skip) || !lp(skip)) return out;  // table, key
  while (at < rec.size()) {
    RecordField f;
    if (!lp(f.name) || at >= rec.size()) break;
    f.tag = rec[at++];
    const size_t width = f.tag == 'I' || f.tag == 'R' ? 8 : f.tag == 'D' ? 32 : 0;
    if (f.tag == 'T') {
      if (!lp(f.value)) break;
    } else {
      if (at + width > rec.size()) break;
      f.value.assign(rec.substr(at, width));
      at += width;
    }
    out.push_back(std::move(f));
  }
  return out;
}

std::string show(const RecordField& f) {
  std::uint64_t bits = 0;
  for (size_t i = 0; i < f.value.size() && i < 8; ++i) bits |= static_cast<std::uint64_t>(static_cast<unsigned char>(f.value[i])) << (8 * i);
  switch (f.tag) {
    case 'N': return "NULL";
    case 'I': return std::to_string(static_cast<std::int64_t>(bits));
    case 'R': {
      double v = 0;
      std::memcpy(&v, &bits, sizeof v);
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      return buf;
    }
    case 'D': {
      static const char* hex = "0123456789abcdef";
      std::string h;
      for (size_t i = 0; i < 6 && i < f.value.size(); ++i) {
        h.push_back(hex[static_cast<unsigned char>(f.value[i]) >> 4]);
        h.push_back(hex[static_cast<unsigned char>(f.value[i]) & 0xf]);
      }
      return "a blob with SHA-256 " + h + "...";
    }
    default: return "'" + (f.value.size() > 60 ? f.value.substr(0, 60) + "..." : f.value) + "'";
  }
}

// The first column whose value differs between the stored and the chained record.
std::string first_difference(std::string_view stored, std::string_view chained) {
  const auto a = decode_fields(stored), b = decode_fields(chained);
  for (size_t i = 0; i < a.size() || i < b.size(); ++i) {
    if (i >= a.size() || i >= b.size()) return "column count differs";
    if (a[i].name != b[i].name) return "column " + a[i].name + " is not the chained " + b[i].name;
    if (a[i].tag != b[i].tag || a[i].value != b[i].value)
      return "column " + a[i].name + ": stored " + show(a[i]) + ", chained " + show(b[i]);
  }
  return "record differs";
}

Status append_entry(Database& db, const ChainedTable& t, const EncodedRow& row) {
  std::int64_t seq = 1;
  std::string prev = kGenesisHead;
  {
    auto last = db.prepare_cached("SELECT seq, head FROM row_chain ORDER BY seq DESC LIMIT 1");
    HERITAGE_TRY(last);
    HERITAGE_TRY(read_one_row(last->get(), [&](Statement& r) {
      seq = r.column_int(0) + 1;
      prev = r.column_text(1);
    }));
  }
  auto ins = db.prepare_cached("INSERT INTO row_chain (seq, table_name, row_key, record, head) VALUES (?1, ?2, ?3, ?4, ?5)");
  HERITAGE_TRY(ins);
  ins->get()
      .bind(1, seq)
      .bind(2, t.name)
      .bind(3, row.key)
      .bind_blob(4, std::as_bytes(std::span(row.record)))
      .bind(5, sha256_hex(prev + row.record));
  return ins->get().run();
}

// Calls fn(table, row) on every row of every chained table the schema has,
// table by table in key order (fn as for_each_row's).
template <typename Fn>
Status for_each_stored_row(Database& db, Fn&& fn) {
  for (const auto& t : chained_tables()) {
    auto has = has_table(db, t.name);
    HERITAGE_TRY(has);
    if (!*has) continue;
    auto q = db.prepare(select_sql(t) + " ORDER BY " + join(t.key, ", "));
    HERITAGE_TRY(q);
    HERITAGE_TRY(for_each_row(*q, [&](Statement& r) { return fn(t, r); }));
  }
  return {};
}

}  // namespace

Status chain_row(Database& db, const char* table, std::initializer_list<KeyPart> key) {
  const ChainedTable& t = table_spec(table);
  CHECK_EQ(key.size(), t.key.size());
  auto q = db.prepare_cached(select_one_sql(t));
  HERITAGE_TRY(q);
  int i = 1;
  for (const auto& part : key) {
    if (const auto* n = std::get_if<std::int64_t>(&part)) q->get().bind(i, *n);
    else q->get().bind(i, std::get<std::string>(part));
    ++i;
  }
  std::optional<EncodedRow> row;
  auto found = read_one_row(q->get(), [&](Statement& r) { row = encode_row(t, r); });
  HERITAGE_TRY(found);
  CHECK(*found);  // chain_row runs after the write, in its transaction
  return append_entry(db, t, *row);
}

Result<std::optional<ChainHead>> chain_head(Database& db) {
  auto has = has_table(db, "row_chain");
  HERITAGE_TRY(has);
  if (!*has) return std::optional<ChainHead>();
  auto q = db.prepare("SELECT seq, head FROM row_chain ORDER BY seq DESC LIMIT 1");
  HERITAGE_TRY(q);
  ChainHead head{kGenesisHead, 0};
  HERITAGE_TRY(read_one_row(*q, [&](Statement& r) { head = {r.column_text(1), r.column_int(0)}; }));
  return std::optional<ChainHead>(head);
}

Result<RowChainVerification> verify_row_chain(Database& db, const std::optional<std::string>& expect_head) {
  RowChainVerification v;
  struct Entry {
    std::int64_t seq;
    std::string table, key, record;
    bool seen = false;
  };
  std::vector<Entry> latest;                         // the latest entry of each row
  std::unordered_map<std::string, size_t> by_row;   // table \x1f key -> index into latest
  {
    auto q = db.prepare("SELECT seq, table_name, row_key, record, head FROM row_chain ORDER BY seq");
    HERITAGE_TRY(q);
    std::string prev = kGenesisHead;
    HERITAGE_TRY(for_each_row(*q, [&](Statement& r) {
      if (v.problem) return;
      ++v.entries;
      const std::int64_t seq = r.column_int(0);
      std::string table = r.column_text(1), key = r.column_text(2);
      const auto blob = r.column_blob_view(3);
      std::string record(reinterpret_cast<const char*>(blob.data()), blob.size());
      const std::string head = r.column_text(4);
      const std::string where = "row_chain entry " + std::to_string(seq) + " (table " + table + ", key " + key + ")";
      if (seq != v.entries) {
        v.problem = where + ": sequence gap, expected entry " + std::to_string(v.entries) + " (the chain was edited)";
        return;
      }
      if (sha256_hex(prev + record) != head) {
        v.problem = where + ": head does not match its record and the previous head (the chain was edited)";
        return;
      }
      if (expect_head && head == *expect_head) v.expected_head_found = true;
      prev = head;
      const std::string id = table + '\x1f' + key;
      auto [it, inserted] = by_row.try_emplace(id, latest.size());
      if (inserted) {
        latest.push_back({seq, std::move(table), std::move(key), std::move(record)});
      } else {
        latest[it->second].seq = seq;
        latest[it->second].record = std::move(record);
      }
    }));
    if (expect_head && *expect_head == kGenesisHead) v.expected_head_found = true;
  }
  if (v.problem) return v;
  HERITAGE_TRY(for_each_stored_row(db, [&](const ChainedTable& t, Statement& r) {
    if (v.problem) return;
    ++v.rows;
    const EncodedRow row = encode_row(t, r);
    const std::string where = std::string("table ") + t.name + ", key " + row.key;
    auto it = by_row.find(std::string(t.name) + '\x1f' + row.key);
    if (it == by_row.end()) {
      v.problem = where + ": the row is not in the chain (inserted outside Heritage)";
      return;
    }
    Entry& e = latest[it->second];
    e.seen = true;
    if (e.record != row.record)
      v.problem = where + ", " + first_difference(row.record, e.record) + " (changed outside Heritage; chain entry " +
                  std::to_string(e.seq) + ")";
  }));
  if (v.problem) return v;
  for (const auto& e : latest)
    if (!e.seen) {
      v.problem = "table " + e.table + ", key " + e.key + ": the chained row is missing (deleted outside Heritage; chain entry " +
                  std::to_string(e.seq) + ")";
      return v;
    }
  return v;
}

Result<std::int64_t> chain_existing_rows(Database& db) {
  std::int64_t n = 0;
  HERITAGE_TRY(for_each_stored_row(db, [&](const ChainedTable& t, Statement& r) -> Status {
    ++n;
    return append_entry(db, t, encode_row(t, r));
  }));
  return n;
}

}  // namespace heritage::study::store
