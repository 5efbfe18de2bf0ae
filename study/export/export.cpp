#include "study/export/export.hpp"

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <set>

#include "study/questionnaire/nasa_tlx.hpp"
#include "study/store/audit.hpp"

namespace heritage::study {

namespace {

using common::failure;
using common::Result;
using store::Database;
using Json = nlohmann::ordered_json;

std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

Json opt_json(const std::optional<std::string>& v) { return v ? Json(*v) : Json(nullptr); }

struct SnapshotTask {
  std::string id, within_level;
  int trials = 1;
};

struct SnapshotOverride {
  std::string name, shader;
  std::vector<std::string> tasks;
};

}  // namespace

Result<ExportFormat> parse_export_format(const std::string& text) {
  if (text == "csv") return ExportFormat::csv;
  if (text == "csv-wide") return ExportFormat::csv_wide;
  if (text == "json") return ExportFormat::json;
  if (text == "sav") return ExportFormat::sav;
  return common::bad_input("--format", "", "'" + text + "' is not one of csv, csv-wide, json, sav");
}

std::string_view to_string(ExportFormat f) {
  switch (f) {
    case ExportFormat::csv: return "csv";
    case ExportFormat::csv_wide: return "csv-wide";
    case ExportFormat::json: return "json";
    case ExportFormat::sav: return "sav";
  }
  return "?";
}

Result<ExportData> load_export_data(Database& db) {
  ExportData d;
  {
    auto q = db.prepare("SELECT protocol_id, title, seed, created_utc, tool_version FROM study WHERE id = 1");
    HERITAGE_TRY(q);
    auto row = q->step();
    HERITAGE_TRY(row);
    if (!*row) return failure(db.path(), "study", "has no study row");
    d.protocol_id = q->column_text(0);
    d.title = q->column_text(1);
    d.seed = static_cast<std::uint64_t>(q->column_int(2));
    d.created_utc = q->column_text(3);
    d.tool_version = q->column_text(4);
  }
  std::vector<SnapshotTask> tasks;
  std::vector<SnapshotOverride> overrides;
  {
    auto q = db.prepare("SELECT json, sha256 FROM protocol_snapshot ORDER BY id LIMIT 1");
    HERITAGE_TRY(q);
    auto row = q->step();
    HERITAGE_TRY(row);
    if (!*row) return failure(db.path(), "protocol_snapshot", "has no protocol snapshot");
    d.protocol_sha256 = q->column_text(1);
    const auto j = nlohmann::json::parse(q->column_text(0), nullptr, false);
    if (j.is_discarded() || !j.is_object()) return failure(db.path(), "protocol_snapshot", "is not valid JSON");
    // The snapshot passed the loader at init; read only the names the export needs.
    try {
      const auto& design = j.at("design");
      for (const auto& f : design.at("between")) d.between.emplace_back(f.at("name").get<std::string>(), f.at("levels").get<std::vector<std::string>>());
      if (design.contains("within") && !design.at("within").empty()) {
        d.within_factor = design.at("within")[0].at("name").get<std::string>();
        d.within_levels = design.at("within")[0].at("levels").get<std::vector<std::string>>();
      }
      for (const auto& t : j.at("tasks")) {
        SnapshotTask st{t.at("id").get<std::string>(), t.at("within_level").get<std::string>(), t.value("trials", 1)};
        tasks.push_back(st);
        d.task_ids.push_back(st.id);
        d.task_trials[st.id] = st.trials;
        if (d.within_levels.empty() || std::find(d.within_levels.begin(), d.within_levels.end(), st.within_level) == d.within_levels.end())
          if (std::find(d.within_levels.begin(), d.within_levels.end(), st.within_level) == d.within_levels.end())
            d.within_levels.push_back(st.within_level);
      }
      if (design.contains("overrides"))
        for (const auto& o : design.at("overrides")) {
          SnapshotOverride so{o.at("name").get<std::string>(), o.at("set").value("shader", std::string()),
                              o.at("tasks").get<std::vector<std::string>>()};
          d.sub_arms.push_back(so.name);
          overrides.push_back(std::move(so));
        }
    } catch (const nlohmann::json::exception& e) {
      return failure(db.path(), "protocol_snapshot", std::string("is not a protocol this build can export: ") + e.what());
    }
  }

  auto all_corrections = load_corrections(db);
  HERITAGE_TRY(all_corrections);
  const auto latest = latest_corrections(*all_corrections);
  // The exported value of a cell: its latest correction, else the stored value.
  auto corrected = [&](const std::string& table, const std::string& key, const std::string& column) -> const CorrectionRecord* {
    const auto it = latest.find({table, key, column});
    if (it == latest.end()) return nullptr;
    ++d.corrected_cells;
    return &it->second;
  };
  auto corrected_number = [](const CorrectionRecord& c, double stored) {
    // A correction's new value passed the same checks as the stored value; a NULL keeps the stored one.
    double v = stored;
    if (c.new_value) (void)std::from_chars(c.new_value->data(), c.new_value->data() + c.new_value->size(), v);
    return v;
  };

  auto pq = db.prepare(
      "SELECT p.id, p.code, p.gender, p.age_years, p.simulated, p.enrolled_utc, a.slot, a.stratum, a.stratum_position, "
      "a.block_index, a.block_size, a.arm, a.sub_arm, a.within_order, s.id, s.state "
      "FROM participant p JOIN allocation a ON a.participant_id = p.id JOIN session s ON s.participant_id = p.id "
      "ORDER BY p.id");
  HERITAGE_TRY(pq);
  auto wq = db.prepare("SELECT reason FROM withdrawal WHERE participant_id = ?1 ORDER BY id LIMIT 1");
  HERITAGE_TRY(wq);
  auto tq = db.prepare(
      "SELECT id, task, trial_index, started_utc, ended_utc FROM trial WHERE session_id = ?1 AND status = 'completed' "
      "AND practice = 0 ORDER BY task, trial_index");
  HERITAGE_TRY(tq);
  auto mq = db.prepare("SELECT name, value, unit FROM trial_metric WHERE trial_id = ?1 ORDER BY name");
  HERITAGE_TRY(mq);
  auto qq = db.prepare("SELECT instrument, task, item, value FROM questionnaire_response WHERE session_id = ?1 ORDER BY id");
  HERITAGE_TRY(qq);
  // The NASA-TLX comparisons as shown (schema v2; a v1 study opened read-only has none).
  std::optional<store::Statement> xq;
  {
    auto has = db.prepare("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'tlx_presentation'");
    HERITAGE_TRY(has);
    auto r = has->step();
    HERITAGE_TRY(r);
    if (has->column_int(0) > 0) {
      auto x = db.prepare(
          "SELECT task, position, pair_index, left_item, right_item, chosen, order_seed FROM tlx_presentation "
          "WHERE session_id = ?1 ORDER BY task, position");
      HERITAGE_TRY(x);
      xq.emplace(std::move(x).value());
    }
  }
  for (;;) {
    auto row = pq->step();
    HERITAGE_TRY(row);
    if (!*row) break;
    ExportParticipant p;
    const std::int64_t pid = pq->column_int(0);
    p.code = pq->column_text(1);
    p.gender = pq->column_text(2).empty() ? 'X' : pq->column_text(2)[0];
    if (!pq->is_null(3)) p.age_years = static_cast<int>(pq->column_int(3));
    p.simulated = pq->column_int(4) != 0;
    p.enrolled_utc = pq->column_text(5);
    p.allocation.slot = static_cast<int>(pq->column_int(6));
    p.allocation.stratum = pq->column_text(7);
    p.allocation.stratum_position = static_cast<int>(pq->column_int(8));
    p.allocation.block_index = static_cast<int>(pq->column_int(9));
    p.allocation.block_size = static_cast<int>(pq->column_int(10));
    auto arm = parse_arm_json(pq->column_text(11));
    HERITAGE_TRY(arm);
    p.allocation.arm = *arm;
    if (!pq->is_null(12)) p.allocation.sub_arm = pq->column_text(12);
    auto order = parse_order_json(pq->column_text(13));
    HERITAGE_TRY(order);
    p.allocation.within_order = *order;
    const std::int64_t sid = pq->column_int(14);
    p.session_state = pq->column_text(15);

    wq->bind(1, pid);
    auto w = wq->step();
    HERITAGE_TRY(w);
    if (*w) p.withdrawal_reason = wq->column_text(0);
    wq->reset();
    p.analysable = p.session_state == "complete" && !p.withdrawal_reason;
    if (const auto* c = corrected("participant", p.code, "gender"); c && c->new_value && c->new_value->size() == 1) {
      p.gender = (*c->new_value)[0];
      p.corrected.insert("gender");
    }
    if (const auto* c = corrected("participant", p.code, "age_years")) {
      p.age_years.reset();
      int age = 0;
      if (c->new_value && std::from_chars(c->new_value->data(), c->new_value->data() + c->new_value->size(), age).ec == std::errc())
        p.age_years = age;
      p.corrected.insert("age_years");
    }
    for (const auto& c : *all_corrections)
      if (correction_participant(c) == p.code) p.corrections.push_back(c);

    for (const auto& level : p.allocation.within_order) {
      const auto it = std::find_if(tasks.begin(), tasks.end(), [&](const SnapshotTask& t) { return t.within_level == level; });
      if (it == tasks.end()) continue;
      ExportTask t;
      t.task_id = it->id;
      t.within_level = it->within_level;
      t.position = static_cast<int>(p.tasks.size());
      for (const auto& o : overrides)
        if (p.allocation.sub_arm && o.name == *p.allocation.sub_arm && !o.shader.empty() &&
            std::find(o.tasks.begin(), o.tasks.end(), t.task_id) != o.tasks.end())
          t.shader_override = o.shader;
      p.tasks.push_back(std::move(t));
    }
    auto task_of = [&](const std::string& id) -> ExportTask* {
      for (auto& t : p.tasks)
        if (t.task_id == id) return &t;
      return nullptr;
    };

    tq->bind(1, sid);
    for (;;) {
      auto tr = tq->step();
      HERITAGE_TRY(tr);
      if (!*tr) break;
      ExportTask* t = task_of(tq->column_text(1));
      if (!t) continue;
      ExportTrial trial;
      trial.trial_index = static_cast<int>(tq->column_int(2));
      trial.started_utc = tq->column_text(3);
      trial.ended_utc = tq->column_text(4);
      mq->bind(1, tq->column_int(0));
      for (;;) {
        auto m = mq->step();
        HERITAGE_TRY(m);
        if (!*m) break;
        const std::string name = mq->column_text(0);
        double value = mq->column_double(1);
        if (const auto* c = corrected("trial_metric", trial_row_key(p.code, t->task_id, trial.trial_index), name)) {
          value = corrected_number(*c, value);
          trial.corrected.insert(name);
        }
        trial.metrics[name] = {value, mq->column_text(2)};
        d.metric_units[mq->column_text(0)] = mq->column_text(2);
      }
      mq->reset();
      t->trials.push_back(std::move(trial));
    }
    tq->reset();

    qq->bind(1, sid);
    for (;;) {
      auto r = qq->step();
      HERITAGE_TRY(r);
      if (!*r) break;
      ExportTask* t = task_of(qq->column_text(1));
      if (!t) continue;
      const std::string instrument = qq->column_text(0), item = qq->column_text(2);
      double value = qq->column_double(3);
      if (const auto* c = corrected("questionnaire_response", questionnaire_row_key(p.code, t->task_id, instrument), item)) {
        value = corrected_number(*c, value);
        t->corrected.insert(item);
      }
      if (instrument == "nasa_tlx") t->nasa_tlx[item] = value;
      else if (instrument == "realism_likert7") t->realism = value;
    }
    qq->reset();
    if (xq) {
      xq->bind(1, sid);
      for (;;) {
        auto r = xq->step();
        HERITAGE_TRY(r);
        if (!*r) break;
        ExportTask* t = task_of(xq->column_text(0));
        if (!t) continue;
        t->tlx_order_seed = xq->column_text(6);
        t->tlx_presentation.push_back({static_cast<int>(xq->column_int(1)), static_cast<int>(xq->column_int(2)),
                                       xq->column_text(3), xq->column_text(4), xq->column_text(5)});
      }
      xq->reset();
    }
    d.participants.push_back(std::move(p));
  }
  return d;
}

namespace {

using Col = ExportColumn;
using Type = ExportColumn::Type;

std::vector<Col> participant_columns(const ExportData& d) {
  std::vector<Col> cols = {
      {"participant", "Participant code", Type::text, {}},
      {"gender", "Gender", Type::category, {"F", "M", "X"}},
      {"age_years", "Age [years]", Type::number, {}},
      {"stratum", "Allocation stratum", Type::text, {}},
  };
  for (const auto& [factor, levels] : d.between)
    cols.push_back({factor, "Between-subjects factor " + factor, Type::category, levels});
  cols.push_back({"sub_arm", "Override subset (sub-arm)", Type::category, d.sub_arms});
  cols.push_back({"session_state", "Session state", Type::category,
                  {"created", "task", "questionnaires", "complete", "withdrawn", "aborted"}});
  cols.push_back({"withdrawal_reason", "Reason given for withdrawal", Type::text, {}});
  cols.push_back({"analysable", "Completed and not withdrawn (1 = yes)", Type::number, {}});
  return cols;
}

std::vector<ExportCell> participant_cells(const ExportData& d, const ExportParticipant& p) {
  std::vector<ExportCell> cells = {p.code, std::string(1, p.gender),
                                   p.age_years ? ExportCell(static_cast<double>(*p.age_years)) : ExportCell(),
                                   p.allocation.stratum};
  for (const auto& [factor, levels] : d.between) {
    std::string level;
    for (const auto& [f, l] : p.allocation.arm)
      if (f == factor) level = l;
    cells.push_back(level.empty() ? ExportCell() : ExportCell(level));
  }
  cells.push_back(p.allocation.sub_arm ? ExportCell(*p.allocation.sub_arm) : ExportCell());
  cells.push_back(p.session_state);
  cells.push_back(p.withdrawal_reason ? ExportCell(*p.withdrawal_reason) : ExportCell());
  cells.push_back(p.analysable ? 1.0 : 0.0);
  return cells;
}

struct ScoreColumn {
  std::string suffix, label;
};

std::vector<ScoreColumn> score_columns() {
  std::vector<ScoreColumn> out;
  for (const auto name : kTlxNames) out.push_back({"tlx_" + std::string(name), "NASA-TLX " + std::string(name) + " rating (0-100)"});
  for (const auto name : kTlxNames) out.push_back({"tlx_weight_" + std::string(name), "NASA-TLX " + std::string(name) + " weight (0-5)"});
  out.push_back({"tlx_raw", "NASA-TLX raw score (0-100)"});
  out.push_back({"tlx_weighted", "NASA-TLX weighted score (0-100)"});
  out.push_back({"tlx_raw_0_10", "NASA-TLX raw score (0-10)"});
  out.push_back({"tlx_weighted_0_10", "NASA-TLX weighted score (0-10)"});
  out.push_back({"realism", "Realism (7-point Likert, 1-7)"});
  return out;
}

std::vector<ExportCell> score_cells(const ExportTask* t) {
  std::vector<ExportCell> out;
  auto item = [&](const std::string& key, double scale = 1.0) -> ExportCell {
    if (!t) return {};
    const auto it = t->nasa_tlx.find(key);
    return it == t->nasa_tlx.end() ? ExportCell() : ExportCell(it->second * scale);
  };
  for (const auto name : kTlxNames) out.push_back(item(std::string(name)));
  for (const auto name : kTlxNames) out.push_back(item("weight_" + std::string(name)));
  out.push_back(item("raw_0_100"));
  out.push_back(item("weighted_0_100"));
  out.push_back(item("raw_0_100", 0.1));
  out.push_back(item("weighted_0_100", 0.1));
  out.push_back(t && t->realism ? ExportCell(*t->realism) : ExportCell());
  return out;
}

std::string metric_label(const std::string& name, const std::string& unit) { return name + " [" + unit + "]"; }

// The score_columns() names that show a questionnaire item.
std::vector<std::string> score_columns_of(const std::string& item) {
  if (item == "raw_0_100") return {"tlx_raw", "tlx_raw_0_10"};
  if (item == "weighted_0_100") return {"tlx_weighted", "tlx_weighted_0_10"};
  if (item == "realism") return {"realism"};
  return {"tlx_" + item};
}

ExportColumn corrected_column() {
  return {"corrected", "Columns of this row whose values are corrections (';'-separated)", ExportColumn::Type::text, {}};
}

// The names, in the order their columns stand in the table, joined by ';'.
std::string joined(std::vector<std::string> names, const std::map<std::string, size_t>& order) {
  auto at = [&](const std::string& n) {
    const auto it = order.find(n);
    return it == order.end() ? order.size() : it->second;
  };
  std::stable_sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) { return at(a) < at(b); });
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ";") + n;
  return out;
}

std::map<std::string, size_t> column_index(const std::vector<ExportColumn>& columns) {
  std::map<std::string, size_t> out;
  for (size_t i = 0; i < columns.size(); ++i) out.emplace(columns[i].name, i);
  return out;
}

}  // namespace

ExportTable long_table(const ExportData& d) {
  ExportTable t;
  t.columns = participant_columns(d);
  t.columns.push_back({"task", "Task", Type::category, d.task_ids});
  t.columns.push_back({d.within_factor, "Within-subjects factor " + d.within_factor, Type::category, d.within_levels});
  t.columns.push_back({"task_position", "Place of the task in the participant's order (1-based)", Type::number, {}});
  t.columns.push_back({"trial_index", "Trial within the task (0-based, practice excluded)", Type::number, {}});
  t.columns.push_back({"shader_override", "Shader set by the override", Type::category, {"cook_torrance", "kajiya_kay", "blinn_phong"}});
  for (const auto& [name, unit] : d.metric_units) t.columns.push_back({name, metric_label(name, unit), Type::number, {}});
  for (const auto& s : score_columns()) t.columns.push_back({s.suffix, s.label, Type::number, {}});
  t.columns.push_back(corrected_column());
  const auto index = column_index(t.columns);
  for (const auto& p : d.participants) {
    const auto base = participant_cells(d, p);
    for (const auto& task : p.tasks) {
      auto emit = [&](const ExportTrial* trial) {
        auto row = base;
        row.push_back(task.task_id);
        row.push_back(task.within_level);
        row.push_back(static_cast<double>(task.position + 1));
        row.push_back(trial ? ExportCell(static_cast<double>(trial->trial_index)) : ExportCell());
        row.push_back(task.shader_override ? ExportCell(*task.shader_override) : ExportCell());
        for (const auto& [name, unit] : d.metric_units) {
          (void)unit;
          const auto it = trial ? trial->metrics.find(name) : decltype(trial->metrics)::const_iterator();
          row.push_back(trial && it != trial->metrics.end() ? ExportCell(it->second.first) : ExportCell());
        }
        for (auto& c : score_cells(&task)) row.push_back(std::move(c));
        std::vector<std::string> names(p.corrected.begin(), p.corrected.end());
        if (trial) names.insert(names.end(), trial->corrected.begin(), trial->corrected.end());
        for (const auto& item : task.corrected)
          for (auto& n : score_columns_of(item)) names.push_back(std::move(n));
        row.push_back(joined(std::move(names), index));
        t.rows.push_back(std::move(row));
      };
      if (task.trials.empty()) emit(nullptr);
      for (const auto& trial : task.trials) emit(&trial);
    }
  }
  return t;
}

ExportTable wide_table(const ExportData& d) {
  ExportTable t;
  t.columns = participant_columns(d);
  t.columns.push_back({"within_order", "Order of the within levels", Type::text, {}});
  const auto scores = score_columns();
  for (const auto& task : d.task_ids) {
    const int n = d.task_trials.count(task) ? d.task_trials.at(task) : 1;
    t.columns.push_back({task + "_position", "Place of " + task + " in the order (1-based)", Type::number, {}});
    for (int k = 0; k < n; ++k)
      for (const auto& [name, unit] : d.metric_units) {
        const std::string prefix = n == 1 ? task + "_" : task + "_t" + std::to_string(k + 1) + "_";
        t.columns.push_back({prefix + name, task + (n == 1 ? "" : " trial " + std::to_string(k + 1)) + ": " + metric_label(name, unit), Type::number, {}});
      }
    for (const auto& s : scores) t.columns.push_back({task + "_" + s.suffix, task + ": " + s.label, Type::number, {}});
  }
  t.columns.push_back(corrected_column());
  const auto index = column_index(t.columns);
  for (const auto& p : d.participants) {
    auto row = participant_cells(d, p);
    std::string order;
    for (const auto& l : p.allocation.within_order) order += (order.empty() ? "" : ";") + l;
    row.push_back(order);
    std::vector<std::string> names(p.corrected.begin(), p.corrected.end());
    for (const auto& task_id : d.task_ids) {
      const int n = d.task_trials.count(task_id) ? d.task_trials.at(task_id) : 1;
      const ExportTask* task = nullptr;
      for (const auto& tk : p.tasks)
        if (tk.task_id == task_id) task = &tk;
      row.push_back(task ? ExportCell(static_cast<double>(task->position + 1)) : ExportCell());
      // Practice excluded, counted trials are 0..n-1 or 1..n; take them in order.
      for (int k = 0; k < n; ++k) {
        const ExportTrial* trial = task && k < static_cast<int>(task->trials.size()) ? &task->trials[static_cast<size_t>(k)] : nullptr;
        const std::string prefix = n == 1 ? task_id + "_" : task_id + "_t" + std::to_string(k + 1) + "_";
        if (trial)
          for (const auto& m : trial->corrected) names.push_back(prefix + m);
        for (const auto& [name, unit] : d.metric_units) {
          (void)unit;
          ExportCell c;
          if (trial)
            if (const auto it = trial->metrics.find(name); it != trial->metrics.end()) c = it->second.first;
          row.push_back(c);
        }
      }
      for (auto& c : score_cells(task)) row.push_back(std::move(c));
      if (task)
        for (const auto& item : task->corrected)
          for (const auto& n : score_columns_of(item)) names.push_back(task_id + "_" + n);
    }
    row.push_back(joined(std::move(names), index));
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string to_csv(const ExportTable& t) {
  std::string out;
  for (size_t i = 0; i < t.columns.size(); ++i) {
    if (i) out += ',';
    out += csv_field(t.columns[i].name);
  }
  out += "\n";
  for (const auto& row : t.rows) {
    for (size_t i = 0; i < row.size(); ++i) {
      if (i) out += ',';
      if (const auto* v = std::get_if<double>(&row[i])) out += number_text(*v);
      else if (const auto* s = std::get_if<std::string>(&row[i])) out += csv_field(*s);
    }
    out += "\n";
  }
  return out;
}

std::string to_json(const ExportData& d) {
  Json between = Json::array();
  for (const auto& [f, levels] : d.between) between.push_back({{"name", f}, {"levels", levels}});
  Json participants = Json::array();
  for (const auto& p : d.participants) {
    Json arm = Json::object();
    for (const auto& [f, l] : p.allocation.arm) arm[f] = l;
    Json corrections = Json::array();
    for (const auto& c : p.corrections)
      corrections.push_back({{"id", c.id}, {"table", c.table}, {"row_key", c.row_key}, {"column", c.column},
                             {"old_value", opt_json(c.old_value)}, {"new_value", opt_json(c.new_value)},
                             {"reason", c.reason}, {"at_utc", c.at_utc}});
    Json tasks = Json::array();
    for (const auto& t : p.tasks) {
      Json trials = Json::array();
      for (const auto& tr : t.trials) {
        Json metrics = Json::object();
        for (const auto& [name, vu] : tr.metrics) metrics[name] = {{"value", vu.first}, {"unit", vu.second}};
        trials.push_back({{"trial_index", tr.trial_index}, {"started_utc", tr.started_utc}, {"ended_utc", tr.ended_utc}, {"metrics", metrics},
                          {"corrected", tr.corrected}});
      }
      Json tlx = Json::object();
      for (const auto& [k, v] : t.nasa_tlx) tlx[k] = v;
      Json presentation = nullptr;
      if (!t.tlx_presentation.empty()) {
        Json shown = Json::array();
        for (const auto& c : t.tlx_presentation)
          shown.push_back({{"position", c.position}, {"pair", c.pair_index}, {"left", c.left}, {"right", c.right}, {"chosen", c.chosen}});
        presentation = {{"order_seed", t.tlx_order_seed}, {"comparisons", shown}};
      }
      tasks.push_back({{"task", t.task_id},
                       {"within_level", t.within_level},
                       {"position", t.position + 1},
                       {"shader_override", opt_json(t.shader_override)},
                       {"trials", trials},
                       {"nasa_tlx", tlx},
                       {"nasa_tlx_presentation", presentation},
                       {"realism_likert7", t.realism ? Json(*t.realism) : Json(nullptr)},
                       {"corrected", t.corrected}});
    }
    participants.push_back({{"code", p.code},
                            {"gender", std::string(1, p.gender)},
                            {"age_years", p.age_years ? Json(*p.age_years) : Json(nullptr)},
                            {"simulated", p.simulated},
                            {"enrolled_utc", p.enrolled_utc},
                            {"allocation", {{"slot", p.allocation.slot},
                                            {"stratum", p.allocation.stratum},
                                            {"stratum_position", p.allocation.stratum_position},
                                            {"block_index", p.allocation.block_index},
                                            {"block_size", p.allocation.block_size},
                                            {"arm", arm},
                                            {"sub_arm", opt_json(p.allocation.sub_arm)},
                                            {"within_order", p.allocation.within_order}}},
                            {"session_state", p.session_state},
                            {"withdrawal_reason", opt_json(p.withdrawal_reason)},
                            {"analysable", p.analysable},
                            {"tasks", tasks},
                            {"corrected", p.corrected},
                            {"corrections", corrections}});
  }
  Json j = {{"format", "heritage.export.v1"},
            {"study", {{"protocol_id", d.protocol_id}, {"title", d.title}, {"seed", d.seed}, {"created_utc", d.created_utc},
                       {"tool_version", d.tool_version}, {"protocol_sha256", d.protocol_sha256}}},
            {"design", {{"between", between}, {"within", {{"name", d.within_factor}, {"levels", d.within_levels}}}, {"tasks", d.task_ids}}},
            {"participants", participants}};
  return j.dump(2) + "\n";
}

common::Result<std::string> export_study(Database& db, ExportFormat format, const std::filesystem::path& out,
                                         const std::string& at_utc, const std::string& actor) {
  auto data = load_export_data(db);
  HERITAGE_TRY(data);
  std::string bytes;
  std::size_t rows = data->participants.size();
  switch (format) {
    case ExportFormat::csv: {
      const auto t = long_table(*data);
      rows = t.rows.size();
      bytes = to_csv(t);
      break;
    }
    case ExportFormat::csv_wide: bytes = to_csv(wide_table(*data)); break;
    case ExportFormat::json: bytes = to_json(*data); break;
    case ExportFormat::sav: {
      const auto t = long_table(*data);
      rows = t.rows.size();
      auto sav = to_sav(t, data->title);
      HERITAGE_TRY(sav);
      bytes = std::move(*sav);
      break;
    }
  }
  const std::string file = out.string();
  std::error_code ec;
  const auto parent = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(parent, ec)) return common::bad_input("--out", "", "folder '" + parent.string() + "' does not exist");
  const auto tmp = parent / ("." + out.filename().string() + ".writing-" + std::to_string(::getpid()));
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.flush();
    if (!f) {
      std::filesystem::remove(tmp, ec);
      return failure(file, "", "cannot write the export");
    }
  }
  // Audit first: if the audit row cannot be written, no file appears.
  Json details = {{"format", to_string(format)}, {"file", file}, {"sha256", store::sha256_hex(bytes)},
                  {"bytes", bytes.size()}, {"rows", rows}, {"participants", data->participants.size()},
                  {"corrected_cells", data->corrected_cells}};
  auto tx = store::Transaction::begin(db);
  if (!tx.ok()) {
    std::filesystem::remove(tmp, ec);
    return tx.error();
  }
  if (auto a = store::append_audit(db, {at_utc, actor, "export", out.filename().string(), details.dump()}); !a.ok()) {
    std::filesystem::remove(tmp, ec);
    return a.error();
  }
  std::filesystem::rename(tmp, out, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return failure(file, "", "cannot move the export into place: " + ec.message());
  }
  HERITAGE_TRY(tx->commit());
  return bytes;
}

}  // namespace heritage::study
