#include "analysis/study_dataset.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "study/store/database.hpp"

namespace heritage::analysis {

namespace {

using study::store::SqliteCloser;
using study::store::StatementFinalizer;
using Stmt = std::unique_ptr<sqlite3_stmt, StatementFinalizer>;

std::string column_text(sqlite3_stmt* s, int col) {
  const unsigned char* t = sqlite3_column_text(s, col);
  return t ? reinterpret_cast<const char*>(t) : "";
}

common::Result<Stmt> prepare(sqlite3* db, const std::string& file, const char* sql) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &raw, nullptr) != SQLITE_OK)
    return common::failure(file, "", std::string("cannot read the study tables: ") + sqlite3_errmsg(db));
  return Stmt(raw);
}

std::vector<std::string> level_names(const nlohmann::json& levels) {
  std::vector<std::string> out;
  if (!levels.is_array()) return out;
  for (const auto& l : levels) {
    if (l.is_string()) out.push_back(l.get<std::string>());
    else if (l.is_object() && l.contains("id") && l["id"].is_string()) out.push_back(l["id"].get<std::string>());
    else if (l.is_object() && l.contains("name") && l["name"].is_string()) out.push_back(l["name"].get<std::string>());
  }
  return out;
}

}  // namespace

common::Result<StudyDesign> design_from_protocol(const std::string& protocol_json, const std::string& file) {
  nlohmann::json j = nlohmann::json::parse(protocol_json, nullptr, false);
  if (j.is_discarded()) return common::bad_input(file, "protocol_snapshot", "the protocol snapshot is not valid JSON");
  StudyDesign d;
  if (j.contains("id") && j["id"].is_string()) d.protocol_id = j["id"].get<std::string>();
  if (!j.contains("design") || !j["design"].is_object())
    return common::bad_input(file, "/design", "the protocol declares no design");
  const auto& design = j["design"];
  if (!design.contains("between") || !design["between"].is_array() || design["between"].empty() ||
      !design["between"][0].contains("name") || !design["between"][0]["name"].is_string())
    return common::bad_input(file, "/design/between/0/name", "the protocol declares no between-subjects factor");
  d.between = design["between"][0]["name"].get<std::string>();
  if (design["between"][0].contains("levels")) d.between_levels = level_names(design["between"][0]["levels"]);
  if (design.contains("within") && design["within"].is_array() && !design["within"].empty()) {
    if (!design["within"][0].contains("name") || !design["within"][0]["name"].is_string())
      return common::bad_input(file, "/design/within/0/name", "the within-subjects factor has no name");
    d.within = design["within"][0]["name"].get<std::string>();
    if (design["within"][0].contains("levels")) d.within_levels = level_names(design["within"][0]["levels"]);
  }
  return d;
}

common::Result<StudyData> load_study_data(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return common::failure(file, "", "no such database");
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(file.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
  std::unique_ptr<sqlite3, SqliteCloser> db(raw);
  if (rc != SQLITE_OK) return common::failure(file, "", std::string("cannot open the database: ") + sqlite3_errmsg(raw));
  sqlite3_busy_timeout(raw, 10000);

  StudyData out;
  out.db_file = file;
  {
    auto st = prepare(raw, file, "SELECT json FROM protocol_snapshot ORDER BY id DESC LIMIT 1");
    if (!st) return st.error();
    const int s = sqlite3_step(st->get());
    if (s != SQLITE_ROW) return common::failure(file, "protocol_snapshot", "the database holds no protocol snapshot");
    auto design = design_from_protocol(column_text(st->get(), 0), file);
    if (!design) return design.error();
    out.design = *design;
  }
  // One row per completed trial and metric, with the latest correction of
  // that cell (row key CODE/TASK/TRIAL_INDEX, as study/session/correction.hpp
  // defines it) when there is one. Replicates are averaged here rather than in
  // SQL so a corrected value is parsed exactly (from_chars), not by SQLite.
  auto st = prepare(raw, file,
                    "SELECT p.code, a.arm, t.within_level, m.name, m.value, m.unit, "
                    "  (SELECT c.new_value FROM correction c "
                    "   WHERE c.table_name = 'trial_metric' AND c.column_name = m.name "
                    "     AND c.row_key = p.code || '/' || t.task || '/' || t.trial_index "
                    "   ORDER BY c.id DESC LIMIT 1) "
                    "FROM trial t "
                    "JOIN session s ON s.id = t.session_id "
                    "JOIN participant p ON p.id = s.participant_id "
                    "JOIN allocation a ON a.participant_id = p.id "
                    "JOIN trial_metric m ON m.trial_id = t.id "
                    "WHERE t.status = 'completed' AND t.practice = 0 "
                    "ORDER BY p.code, t.within_level, m.name, t.trial_index");
  if (!st) return st.error();
  std::set<std::string> metrics;
  double sum = 0.0;
  int count = 0;
  auto close_group = [&] {
    if (count == 0) return;
    out.rows.back().value = sum / count;
    sum = 0.0;
    count = 0;
  };
  for (;;) {
    const int s = sqlite3_step(st->get());
    if (s == SQLITE_DONE) break;
    if (s != SQLITE_ROW) return common::failure(file, "trial", std::string("query failed: ") + sqlite3_errmsg(raw));
    const std::string code = column_text(st->get(), 0);
    const std::string within_level = column_text(st->get(), 2);
    const std::string metric = column_text(st->get(), 3);
    double value = sqlite3_column_double(st->get(), 4);
    bool corrected = false;
    if (sqlite3_column_type(st->get(), 6) != SQLITE_NULL) {
      const std::string text = column_text(st->get(), 6);
      const char* end = text.data() + text.size();
      const auto parsed = std::from_chars(text.data(), end, value);
      if (parsed.ec != std::errc() || parsed.ptr != end || !std::isfinite(value))
        return common::bad_input(file, "correction.new_value",
                                 "correction of " + code + " " + metric + " holds '" + text + "', not a finite number");
      corrected = true;
      ++out.corrected_values;
    }
    const bool same_group = !out.rows.empty() && out.rows.back().participant == code &&
                            out.rows.back().within_level == within_level && out.rows.back().metric == metric;
    if (!same_group) {
      close_group();
      StudyRow r;
      r.participant = code;
      const std::string arm_text = column_text(st->get(), 1);
      const nlohmann::json arm = nlohmann::json::parse(arm_text, nullptr, false);
      if (arm.is_discarded() || !arm.is_object() || !arm.contains(out.design.between) ||
          !arm[out.design.between].is_string())
        return common::bad_input(file, "allocation.arm",
                                 "participant " + r.participant + ": arm " + arm_text + " has no string '" +
                                     out.design.between + "'");
      r.between_level = arm[out.design.between].get<std::string>();
      r.within_level = within_level;
      r.metric = metric;
      r.unit = column_text(st->get(), 5);
      metrics.insert(r.metric);
      out.rows.push_back(std::move(r));
    }
    sum += value;
    ++count;
    if (corrected) ++out.rows.back().corrected_trials;
  }
  close_group();
  out.metrics.assign(metrics.begin(), metrics.end());
  return out;
}

namespace {

// Puts a factor's levels in the order the protocol declares them (levels it
// does not declare keep their sorted place after those), so tables read as
// the study was designed: the seed's arm A (visual_only) before arm B.
void order_levels(Factor& f, const std::vector<std::string>& declared) {
  std::vector<std::string> levels;
  for (const auto& d : declared)
    if (std::find(f.levels.begin(), f.levels.end(), d) != f.levels.end()) levels.push_back(d);
  for (const auto& l : f.levels)
    if (std::find(levels.begin(), levels.end(), l) == levels.end()) levels.push_back(l);
  std::vector<std::uint32_t> remap(f.levels.size());
  for (size_t i = 0; i < f.levels.size(); ++i)
    remap[i] = static_cast<std::uint32_t>(std::find(levels.begin(), levels.end(), f.levels[i]) - levels.begin());
  for (auto& c : f.codes) c = remap[c];
  f.levels = std::move(levels);
}

}  // namespace

common::Result<Dataset> study_dataset(const StudyData& data, const std::string& metric) {
  if (std::find(data.metrics.begin(), data.metrics.end(), metric) == data.metrics.end()) {
    std::string known;
    for (const auto& m : data.metrics) known += (known.empty() ? "" : ", ") + m;
    return common::bad_input(data.db_file, "--dv", "no metric named '" + metric + "' (the database has: " + known + ")");
  }
  std::vector<std::string> subj, between, within;
  Dataset ds;
  ds.source = data.db_file;
  ds.dv_name = metric;
  ds.input = NumericInput::plain_double;
  for (const auto& r : data.rows) {
    if (r.metric != metric) continue;
    subj.push_back(r.participant);
    between.push_back(r.between_level);
    within.push_back(r.within_level);
    ds.dv.push_back(r.value);
    ds.lines.push_back(0);
  }
  ds.subject = make_subject_ids("participant", subj);
  ds.between.push_back(make_factor(data.design.between, between));
  order_levels(ds.between.back(), data.design.between_levels);
  if (data.design.within) {
    ds.within.push_back(make_factor(*data.design.within, within));
    order_levels(ds.within.back(), data.design.within_levels);
  }
  return ds;
}

}  // namespace heritage::analysis
