#include "study/store/corrections.hpp"

#include "study/store/row_chain.hpp"

namespace heritage::study::store {

Result<std::int64_t> insert_correction(Database& db, const CorrectionRecord& c) {
  auto ins = db.prepare(
      "INSERT INTO correction (table_name, row_key, column_name, old_value, new_value, reason, at_utc) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
  HERITAGE_TRY(ins);
  ins->bind(1, c.table).bind(2, c.row_key).bind(3, c.column).bind(4, c.old_value).bind(5, c.new_value).bind(6, c.reason).bind(7, c.at_utc);
  HERITAGE_TRY(ins->run());
  const std::int64_t id = db.last_insert_rowid();
  HERITAGE_TRY(chain_row(db, "correction", {id}));
  return id;
}

Result<std::vector<CorrectionRecord>> load_corrections(Database& db) {
  auto q = db.prepare("SELECT id, table_name, row_key, column_name, old_value, new_value, reason, at_utc FROM correction ORDER BY id");
  HERITAGE_TRY(q);
  std::vector<CorrectionRecord> out;
  HERITAGE_TRY(for_each_row(*q, [&](Statement& r) {
    auto opt = [&](int col) { return r.is_null(col) ? std::nullopt : std::optional<std::string>(r.column_text(col)); };
    out.push_back({r.column_int(0), r.column_text(1), r.column_text(2), r.column_text(3), opt(4), opt(5), r.column_text(6),
                   r.column_text(7)});
  }));
  return out;
}

std::map<CellKey, CorrectionRecord> latest_corrections(const std::vector<CorrectionRecord>& all) {
  std::map<CellKey, CorrectionRecord> out;
  for (const auto& c : all) {
    auto& slot = out[{c.table, c.row_key, c.column}];
    if (c.id >= slot.id) slot = c;
  }
  return out;
}

std::string participant_row_key(const std::string& code) { return code; }

std::string trial_row_key(const std::string& code, const std::string& task, int trial_index) {
  return code + "/" + task + "/" + std::to_string(trial_index);
}

std::string questionnaire_row_key(const std::string& code, const std::string& task, const std::string& instrument) {
  return code + "/" + task + "/" + instrument;
}

std::optional<std::vector<std::string>> split_row_key(const std::string& key, size_t n) {
  std::vector<std::string> parts(n);
  std::string rest = key;
  for (size_t i = n - 1; i > 0; --i) {
    const auto slash = rest.rfind('/');
    if (slash == std::string::npos) return std::nullopt;
    parts[i] = rest.substr(slash + 1);
    rest.resize(slash);
  }
  parts[0] = rest;
  for (const auto& p : parts)
    if (p.empty()) return std::nullopt;
  return parts;
}

std::string correction_participant(const CorrectionRecord& c) {
  if (c.table == kParticipantTable) return c.row_key;
  const auto parts = split_row_key(c.row_key, 3);
  return parts ? (*parts)[0] : std::string();
}

}  // namespace heritage::study::store
