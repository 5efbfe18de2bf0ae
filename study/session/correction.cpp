#include "study/session/correction.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <set>

#include "study/questionnaire/instrument.hpp"
#include "study/questionnaire/likert.hpp"
#include "study/questionnaire/nasa_tlx.hpp"
#include "study/store/audit.hpp"
#include "study/store/participants.hpp"
#include "study/store/questionnaires.hpp"
#include "study/store/sessions.hpp"
#include "study/store/trial_metrics.hpp"
#include "study/store/trials.hpp"

namespace heritage::study {

namespace {

using common::bad_input;
using common::Result;
using common::Status;
using store::Database;
using Json = nlohmann::ordered_json;

constexpr const char* kRawScore = "raw_0_100";
constexpr const char* kWeightedScore = "weighted_0_100";

// A resolved row: its correctable cells with the values stored in its table.
struct Row {
  std::map<std::string, std::optional<std::string>> original;  // column -> stored value as text
  std::string instrument;                                       // questionnaire rows only
  Json locator = Json::object();                                // database ids, for the audit row
};

std::optional<double> parse_number(const std::string& text) {
  double v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<int> parse_int(const std::string& text) {
  int v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

Result<std::int64_t> session_id_of(Database& db, const std::string& code) {
  auto session = store::session_of(db, code);
  HERITAGE_TRY(session);
  if (!*session) return bad_input(db.path(), "--row", "no enrolled participant has the code '" + code + "'");
  return **session;
}

Result<Row> resolve_row(Database& db, const std::string& table, const std::string& key) {
  const std::string& file = db.path();
  Row row;
  if (table == store::kParticipantTable) {
    auto p = store::find_participant(db, key);
    HERITAGE_TRY(p);
    if (!*p) return bad_input(file, "--row", "no enrolled participant has the code '" + key + "'");
    row.locator["participant_id"] = (*p)->id;
    row.original["gender"] = std::string(1, (*p)->gender);
    row.original["age_years"] = (*p)->age_years ? std::optional<std::string>(std::to_string(*(*p)->age_years)) : std::nullopt;
    return row;
  }
  if (table == "trial_metric") {
    const auto parts = store::split_row_key(key, 3);
    const auto index = parts ? parse_int((*parts)[2]) : std::nullopt;
    if (!parts || !index) return bad_input(file, "--row", "a trial_metric row is CODE/TASK/TRIAL_INDEX, not '" + key + "'");
    auto session = session_id_of(db, (*parts)[0]);
    HERITAGE_TRY(session);
    auto t = store::find_completed_trial(db, *session, (*parts)[1], *index);
    HERITAGE_TRY(t);
    if (!*t)
      return bad_input(file, "--row", "participant '" + (*parts)[0] + "' has no completed trial " + (*parts)[2] + " of task '" +
                                          (*parts)[1] + "'");
    if ((*t)->practice)
      return bad_input(file, "--row", "trial " + (*parts)[2] + " of task '" + (*parts)[1] + "' is the practice trial of '" +
                                          (*parts)[0] + "'; it is never analysed or exported, so there is nothing to correct");
    const std::int64_t trial_id = (*t)->id;
    row.locator["trial_id"] = trial_id;
    auto metrics = store::trial_metrics(db, trial_id);
    HERITAGE_TRY(metrics);
    for (const auto& m : *metrics) row.original[m.name] = correction_number_text(m.value);
    return row;
  }
  if (table == "questionnaire_response") {
    const auto parts = store::split_row_key(key, 3);
    if (!parts) return bad_input(file, "--row", "a questionnaire_response row is CODE/TASK/INSTRUMENT, not '" + key + "'");
    row.instrument = (*parts)[2];
    if (row.instrument != kTlxInstrument && row.instrument != kRealismInstrument)
      return bad_input(file, "--row", "instrument '" + row.instrument + "' is not nasa_tlx or realism_likert7");
    auto session = session_id_of(db, (*parts)[0]);
    HERITAGE_TRY(session);
    row.locator["session_id"] = *session;
    auto items = store::questionnaire_items(db, *session);
    HERITAGE_TRY(items);
    for (const auto& i : *items)
      if (i.instrument == row.instrument && i.task == (*parts)[1]) row.original[i.item] = correction_number_text(i.value);
    if (row.original.empty())
      return bad_input(file, "--row", "participant '" + (*parts)[0] + "' has no " + row.instrument + " answer for task '" +
                                          (*parts)[1] + "'");
    return row;
  }
  return bad_input(file, "--table", "'" + table + "' is not a correctable table (" + kCorrectableTables + ")");
}

bool is_derived(const Row& row, const std::string& column) {
  return row.instrument == kTlxInstrument && (column == kRawScore || column == kWeightedScore);
}

// The value a new cell text must have, normalised (e.g. "52.50" -> "52.5").
Result<std::string> check_value(const std::string& file, const std::string& table, const Row& row, const std::string& column,
                                const std::string& text) {
  const std::string what = "'" + text + "' for " + column;
  if (table == "participant") {
    if (column == "gender") {
      if (text != "F" && text != "M" && text != "X") return bad_input(file, "--value", what + " is not F, M or X");
      return text;
    }
    const auto age = parse_int(text);
    if (!age || *age < 0 || *age > 130) return bad_input(file, "--value", what + " is not an age in whole years 0..130");
    return std::to_string(*age);
  }
  const auto v = parse_number(text);
  if (!v) return bad_input(file, "--value", what + " is not a finite number");
  if (row.instrument == kRealismInstrument) {
    if (std::floor(*v) != *v || *v < -1e6 || *v > 1e6) return bad_input(file, "--value", what + " is not a whole rating");
    if (auto s = validate_realism(static_cast<int>(*v)); !s.ok()) return bad_input(file, "--value", s.error().reason);
  }
  if (row.instrument == kTlxInstrument && column.rfind("weight_", 0) == 0 && (std::floor(*v) != *v || *v < 0 || *v > 5))
    return bad_input(file, "--value", what + " is not a weight: a whole number of pairwise choices 0..5");
  return correction_number_text(*v);
}

std::optional<std::string> current_value(const Row& row, const std::map<CellKey, CorrectionRecord>& latest,
                                         const std::string& table, const std::string& key, const std::string& column) {
  if (const auto it = latest.find({table, key, column}); it != latest.end()) return it->second.new_value;
  return row.original.at(column);
}

// The TLX scores of a response after the edits; a response its rules refuse is bad input.
Result<std::vector<std::pair<std::string, std::string>>> rescore_tlx(const std::string& file,
                                                                     const std::map<std::string, std::optional<std::string>>& cells) {
  TlxResponse r;
  bool has_weights = true;
  std::array<int, kTlxDimensions> weights{};
  for (size_t i = 0; i < kTlxDimensions; ++i) {
    const std::string name(kTlxNames[i]);
    const auto rating = cells.count(name) ? cells.at(name) : std::nullopt;
    const auto value = rating ? parse_number(*rating) : std::nullopt;
    if (!value) return common::failure(file, "questionnaire_response", "the stored TLX response has no " + name + " rating");
    r.ratings[i] = *value;
    const auto weight = cells.count("weight_" + name) ? cells.at("weight_" + name) : std::nullopt;
    const auto w = weight ? parse_number(*weight) : std::nullopt;
    if (w) weights[i] = static_cast<int>(*w);
    else has_weights = false;
  }
  if (has_weights) r.weights = weights;
  if (auto s = validate_tlx(r, has_weights, kTlxInstrument); !s.ok()) return bad_input(file, "--value", "the corrected response is refused: " + s.error().field + ": " + s.error().reason);
  const TlxScores scores = score_tlx(r);
  std::vector<std::pair<std::string, std::string>> out = {{kRawScore, correction_number_text(scores.raw_0_100)}};
  if (scores.weighted_0_100) out.emplace_back(kWeightedScore, correction_number_text(*scores.weighted_0_100));
  return out;
}

Json opt_json(const std::optional<std::string>& v) { return v ? Json(*v) : Json(nullptr); }

Json audit_details(const CorrectionRecord& c) {
  return {{"correction_id", c.id},        {"table", c.table},          {"row_key", c.row_key}, {"column", c.column},
          {"old_value", opt_json(c.old_value)}, {"new_value", opt_json(c.new_value)}, {"reason", c.reason}};
}

Status insert(Database& db, CorrectionRecord& c, const Json& locator, const std::string& actor) {
  auto id = store::insert_correction(db, c);
  HERITAGE_TRY(id);
  c.id = *id;
  Json details = audit_details(c);
  for (const auto& [k, v] : locator.items()) details[k] = v;
  auto seq = store::append_audit(db, {c.at_utc, actor, "correction", c.table + "/" + c.row_key, details.dump()});
  if (!seq.ok()) return seq.error();
  return {};
}

}  // namespace

std::string correction_number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

Result<std::vector<CorrectionRecord>> append_correction(Database& db, const CorrectionEdit& edit, const std::string& at_utc,
                                                        const std::string& actor) {
  const std::string& file = db.path();
  if (edit.reason.empty()) return bad_input(file, "--reason", "a correction needs a reason");
  if (edit.reason.size() > 2000) return bad_input(file, "--reason", "is longer than 2000 characters");
  if (edit.values.empty()) return bad_input(file, "--column", "a correction names at least one column and its new --value");
  auto tx = store::Transaction::begin(db);
  HERITAGE_TRY(tx);
  auto row = resolve_row(db, edit.table, edit.row_key);
  HERITAGE_TRY(row);
  auto all = load_corrections(db);
  HERITAGE_TRY(all);
  const auto latest = latest_corrections(*all);

  std::map<std::string, std::optional<std::string>> cells;  // the row after the edit
  for (const auto& [column, value] : row->original) cells[column] = current_value(*row, latest, edit.table, edit.row_key, column);
  std::vector<CorrectionRecord> out;
  std::set<std::string> seen;
  std::string edited;
  for (const auto& [column, text] : edit.values) {
    if (!row->original.count(column)) {
      std::string known;
      for (const auto& [c, v] : row->original)
        if (!is_derived(*row, c)) known += (known.empty() ? "" : ", ") + c;
      return bad_input(file, "--column", "'" + column + "' is not a correctable column of that " + edit.table + " row (" + known + ")");
    }
    if (is_derived(*row, column))
      return bad_input(file, "--column", "'" + column + "' is derived from the ratings and weights; correct those and it is recomputed");
    if (!seen.insert(column).second) return bad_input(file, "--column", "'" + column + "' is given twice");
    auto value = check_value(file, edit.table, *row, column, text);
    HERITAGE_TRY(value);
    if (cells[column] == *value) return bad_input(file, "--value", "'" + text + "' is already the value of " + column + "; nothing to correct");
    out.push_back({0, edit.table, edit.row_key, column, cells[column], *value, edit.reason, at_utc});
    cells[column] = *value;
    edited += (edited.empty() ? "" : ", ") + column;
  }
  if (row->instrument == kTlxInstrument) {
    auto scores = rescore_tlx(file, cells);
    HERITAGE_TRY(scores);
    for (const auto& [column, value] : *scores)
      if (cells.count(column) && cells[column] != value)
        out.push_back({0, edit.table, edit.row_key, column, cells[column], value,
                       "recomputed from the corrected " + edited + ": " + edit.reason, at_utc});
  }
  for (auto& c : out) HERITAGE_TRY(insert(db, c, row->locator, actor));
  HERITAGE_TRY(tx->commit());
  return out;
}

Result<CorrectionVerification> verify_corrections(Database& db) {
  auto all = load_corrections(db);
  HERITAGE_TRY(all);
  CorrectionVerification v;
  v.corrections = static_cast<std::int64_t>(all->size());
  std::map<std::int64_t, std::string> problems;  // correction id -> why; the smallest is reported
  auto flag = [&](std::int64_t id, std::string why) { problems.emplace(id, std::move(why)); };

  struct Audited {
    int rows = 0;
    std::string at_utc;
    Json details;
  };
  std::map<std::int64_t, Audited> audited;
  auto audit = store::audit_rows(db, "correction");
  HERITAGE_TRY(audit);
  for (const auto& row : *audit) {
    const auto details = Json::parse(row.entry.details_json, nullptr, false);
    if (details.is_discarded() || !details.contains("correction_id") || !details["correction_id"].is_number_integer()) continue;
    Audited& a = audited[details["correction_id"].get<std::int64_t>()];
    ++a.rows;
    a.at_utc = row.entry.at_utc;
    a.details = details;
  }

  std::map<std::pair<std::string, std::string>, Result<Row>> rows;
  std::map<CellKey, std::optional<std::string>> chain;  // cell -> its value after the corrections seen so far
  for (const auto& c : *all) {
    const auto a = audited.find(c.id);
    if (a == audited.end()) {
      flag(c.id, "has no audit row (it was not appended by heritage)");
      continue;
    }
    if (a->second.rows > 1) flag(c.id, "has more than one audit row");
    const Json expected = audit_details(c);
    for (const auto& [key, value] : expected.items())
      if (!a->second.details.contains(key) || a->second.details[key] != value) {
        flag(c.id, "its " + key + " differs from the audited value (the correction row was edited)");
        break;
      }
    if (a->second.at_utc != c.at_utc) flag(c.id, "its time differs from the audited time (the correction row was edited)");
    const CellKey cell{c.table, c.row_key, c.column};
    if (!chain.count(cell)) {
      auto it = rows.find({c.table, c.row_key});
      if (it == rows.end()) it = rows.emplace(std::pair{c.table, c.row_key}, resolve_row(db, c.table, c.row_key)).first;
      if (!it->second.ok()) {
        flag(c.id, "its row is gone: " + it->second.error().reason);
        continue;
      }
      if (!it->second->original.count(c.column)) {
        flag(c.id, "its column '" + c.column + "' is gone from the row");
        continue;
      }
      chain[cell] = it->second->original.at(c.column);
    }
    if (chain[cell] != c.old_value)
      flag(c.id, "its old value '" + c.old_value.value_or("NULL") + "' is not the cell's value before it ('" +
                     chain[cell].value_or("NULL") + "'): the stored original or an earlier correction was changed");
    chain[cell] = c.new_value;
  }
  std::set<std::int64_t> ids;
  for (const auto& c : *all) ids.insert(c.id);
  for (const auto& [id, a] : audited)
    if (!ids.count(id)) flag(id, "is in the audit trail but missing from the correction table (it was deleted)");
  if (!problems.empty()) {
    v.first_bad_id = problems.begin()->first;
    v.problem = problems.begin()->second;
  }
  return v;
}

}  // namespace heritage::study
