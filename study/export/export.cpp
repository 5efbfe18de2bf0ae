#include "study/export/export.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <set>

#include "common/output_file.hpp"
#include "engine/scene/shading_model.hpp"
#include "study/questionnaire/nasa_tlx.hpp"
#include "study/store/audit.hpp"
#include "study/store/effective_values.hpp"
#include "study/store/participants.hpp"
#include "study/store/protocol_snapshot.hpp"
#include "study/store/questionnaires.hpp"
#include "study/store/sessions.hpp"
#include "study/store/study_record.hpp"
#include "study/store/trial_metrics.hpp"
#include "study/store/trials.hpp"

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
  auto study = store::read_study(db);
  HERITAGE_TRY(study);
  d.protocol_id = study->protocol_id;
  d.title = study->title;
  d.seed = study->seed;
  d.created_utc = study->created_utc;
  d.tool_version = study->tool_version;
  auto design = store::read_snapshot_design(db);
  HERITAGE_TRY(design);
  d.protocol_sha256 = design->snapshot.sha256;
  d.between = design->between;
  if (design->within_factor) {
    d.within_factor = *design->within_factor;
    d.within_levels = design->within_levels;
  }
  for (const auto& t : design->tasks) {
    d.task_ids.push_back(t.id);
    d.task_trials[t.id] = t.trials;
    if (std::find(d.within_levels.begin(), d.within_levels.end(), t.within_level) == d.within_levels.end())
      d.within_levels.push_back(t.within_level);
  }
  for (const auto& o : design->overrides) d.sub_arms.push_back(o.name);

  // Every cell's exported value is its effective value: the latest correction, else the stored value.
  auto effective = store::EffectiveValues::load(db);
  HERITAGE_TRY(effective);
  auto enrolled = store::enrolled_participants(db);
  HERITAGE_TRY(enrolled);
  for (const auto& e : *enrolled) {
    ExportParticipant p;
    p.code = e.participant.code;
    p.gender = e.participant.gender;
    p.age_years = e.participant.age_years;
    p.simulated = e.participant.simulated;
    p.enrolled_utc = e.participant.enrolled_utc;
    auto allocation = allocation_row(e.allocation);
    HERITAGE_TRY(allocation);
    p.allocation = std::move(*allocation);
    p.session_state = e.session_state;
    auto withdrawal = store::withdrawal_reason(db, e.participant.id);
    HERITAGE_TRY(withdrawal);
    p.withdrawal_reason = *withdrawal;
    p.analysable = p.session_state == "complete" && !p.withdrawal_reason;
    if (const auto* c = effective->participant_cell(p.code, "gender")) {
      ++d.corrected_cells;
      if (c->new_value && c->new_value->size() == 1) {
        p.gender = (*c->new_value)[0];
        p.corrected.insert("gender");
      }
    }
    if (const auto* c = effective->participant_cell(p.code, "age_years")) {
      ++d.corrected_cells;
      p.age_years.reset();
      int age = 0;
      if (c->new_value && std::from_chars(c->new_value->data(), c->new_value->data() + c->new_value->size(), age).ec == std::errc())
        p.age_years = age;
      p.corrected.insert("age_years");
    }
    p.corrections = effective->of_participant(p.code);

    for (const auto& level : p.allocation.within_order) {
      const auto it = std::find_if(design->tasks.begin(), design->tasks.end(),
                                   [&](const store::SnapshotTask& t) { return t.within_level == level; });
      if (it == design->tasks.end()) continue;
      ExportTask t;
      t.task_id = it->id;
      t.within_level = it->within_level;
      t.position = static_cast<int>(p.tasks.size());
      for (const auto& o : design->overrides)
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

    auto trials = store::completed_counted_trial_rows(db, e.session_id);
    HERITAGE_TRY(trials);
    for (const auto& row : *trials) {
      ExportTask* t = task_of(row.task);
      if (!t) continue;
      ExportTrial trial;
      trial.trial_index = row.trial_index;
      trial.started_utc = row.started_utc;
      trial.ended_utc = row.ended_utc;
      auto metrics = store::trial_metrics(db, row.id);
      HERITAGE_TRY(metrics);
      for (const auto& m : *metrics) {
        auto value = effective->trial_metric(p.code, t->task_id, trial.trial_index, m.name, m.value);
        HERITAGE_TRY(value);
        if (value->corrected) {
          ++d.corrected_cells;
          trial.corrected.insert(m.name);
        }
        trial.metrics[m.name] = {value->value, m.unit};
        d.metric_units[m.name] = m.unit;
      }
      t->trials.push_back(std::move(trial));
    }

    auto items = store::questionnaire_items(db, e.session_id);
    HERITAGE_TRY(items);
    for (const auto& i : *items) {
      ExportTask* t = task_of(i.task);
      if (!t) continue;
      auto value = effective->questionnaire_item(p.code, t->task_id, i.instrument, i.item, i.value);
      HERITAGE_TRY(value);
      if (value->corrected) {
        ++d.corrected_cells;
        t->corrected.insert(i.item);
      }
      if (i.instrument == "nasa_tlx") t->nasa_tlx[i.item] = value->value;
      else if (i.instrument == "realism_likert7") t->realism = value->value;
    }
    auto shown = store::tlx_presentation(db, e.session_id);
    HERITAGE_TRY(shown);
    for (const auto& x : *shown) {
      ExportTask* t = task_of(x.task);
      if (!t) continue;
      t->tlx_order_seed = x.order_seed;
      t->tlx_presentation.push_back({x.position, x.pair_index, x.left_item, x.right_item, x.chosen});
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
  t.columns.push_back({"shader_override", "Shader set by the override", Type::category,
                       {engine::kShadingModelNames.begin(), engine::kShadingModelNames.end()}});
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

common::Result<std::string> export_study(Database& db, ExportFormat format, const ExportTarget& target) {
  HERITAGE_TRY(check_export_target(target));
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
  HERITAGE_TRY(common::write_temporary(common::temporary_sibling(target.out), bytes, target.out));
  const std::string digest = store::sha256_hex(bytes);
  Json details = {{"format", to_string(format)}, {"file", target.out.string()}, {"sha256", digest},
                  {"bytes", bytes.size()}, {"rows", rows}, {"participants", data->participants.size()},
                  {"corrected_cells", data->corrected_cells}};
  HERITAGE_TRY(commit_export(db, target, to_string(format), digest, bytes.size(), std::move(details)));
  return bytes;
}

}  // namespace heritage::study
