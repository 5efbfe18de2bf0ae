#include "study/dataset/study_dataset.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <map>
#include <set>

#include "study/store/effective_values.hpp"
#include "study/store/participants.hpp"
#include "study/store/protocol_snapshot.hpp"
#include "study/store/questionnaires.hpp"
#include "study/store/study_store.hpp"
#include "study/store/trial_metrics.hpp"
#include "study/store/trial_quality.hpp"

namespace heritage::study {

using analysis::Dataset;
using analysis::Factor;

namespace {

common::Result<StudyDesign> design_of(store::Database& db) {
  auto snapshot = store::read_snapshot_design(db);
  HERITAGE_TRY(snapshot);
  StudyDesign d;
  d.protocol_id = snapshot->protocol_id;
  if (snapshot->between.empty())
    return common::bad_input(db.path(), "/design/between/0/name", "the protocol declares no between-subjects factor");
  d.between = snapshot->between[0].first;
  d.between_levels = snapshot->between[0].second;
  d.within = snapshot->within_factor;
  d.within_levels = snapshot->within_levels;
  for (const auto& t : snapshot->tasks) d.tasks.emplace_back(t.id, t.within_level);
  for (const auto& o : snapshot->overrides) d.overrides.push_back({o.name, o.shader, o.tasks});
  return d;
}

common::Result<std::string> between_level_of(const std::string& file, const std::string& code, const std::string& arm_json,
                                             const std::string& factor) {
  const nlohmann::json arm = nlohmann::json::parse(arm_json, nullptr, false);
  if (arm.is_discarded() || !arm.is_object() || !arm.contains(factor) || !arm[factor].is_string())
    return common::bad_input(file, "allocation.arm",
                             "participant " + code + ": arm " + arm_json + " has no string '" + factor + "'");
  return arm[factor].get<std::string>();
}

// One row per participant x task x questionnaire score, after the trial rows.
common::Status add_questionnaire_rows(store::Database& db, const store::EffectiveValues& effective, StudyData& out,
                                      std::set<std::string>& measures, const std::set<std::string>& excluded) {
  auto enrolled = store::enrolled_participants(db);
  HERITAGE_TRY(enrolled);
  std::map<std::string, std::string> level_of_task(out.design.tasks.begin(), out.design.tasks.end());
  for (const auto& p : *enrolled) {
    if (excluded.count(p.participant.code)) continue;
    auto items = store::questionnaire_items(db, p.session_id);
    HERITAGE_TRY(items);
    if (items->empty()) continue;
    auto level = between_level_of(out.db_file, p.participant.code, p.allocation.arm_json, out.design.between);
    HERITAGE_TRY(level);
    for (const auto& item : *items) {
      const auto name = questionnaire_measure(item.instrument, item.item);
      if (!name) continue;
      auto value = effective.questionnaire_item(p.participant.code, item.task, item.instrument, item.item, item.value);
      HERITAGE_TRY(value);
      StudyRow r;
      r.participant = p.participant.code;
      r.between_level = *level;
      const auto it = level_of_task.find(item.task);
      r.within_level = it == level_of_task.end() ? item.task : it->second;
      r.task = item.task;
      r.sub_arm = p.allocation.sub_arm;
      r.metric = *name;
      r.unit = item.instrument == "nasa_tlx" ? "0-100" : "1-7";
      r.value = value->value;
      r.corrected_trials = value->corrected ? 1 : 0;
      if (value->corrected) ++out.corrected_values;
      measures.insert(r.metric);
      out.rows.push_back(std::move(r));
    }
  }
  return {};
}

}  // namespace

common::Result<StudyData> load_study_data(const std::filesystem::path& path, const DataExclusions& exclusions) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return common::failure(file, "", "no such database");
  auto db = store::open_study(path, /*read_only=*/true);
  HERITAGE_TRY(db);
  return load_study_data(*db, file, exclusions);
}

common::Result<StudyData> load_study_data(store::Database& db, const std::string& file, const DataExclusions& exclusions) {
  StudyData out;
  out.db_file = file;
  auto design = design_of(db);
  HERITAGE_TRY(design);
  out.design = std::move(*design);
  auto effective = store::EffectiveValues::load(db);
  HERITAGE_TRY(effective);
  // One row per completed counted trial and metric, ordered by participant,
  // within level and metric, so each group's replicates are adjacent.
  auto rows = store::counted_trial_metrics(db);
  HERITAGE_TRY(rows);
  std::map<std::string, std::optional<std::string>> sub_arms;
  if (!out.design.overrides.empty()) {
    auto enrolled = store::enrolled_participants(db);
    HERITAGE_TRY(enrolled);
    for (const auto& p : *enrolled) sub_arms[p.participant.code] = p.allocation.sub_arm;
  }
  std::set<std::string> metrics;
  double sum = 0.0;
  int count = 0;
  auto close_group = [&] {
    if (count == 0) return;
    out.rows.back().value = sum / count;
    sum = 0.0;
    count = 0;
  };
  for (const auto& row : *rows) {
    if (store::is_quality_metric(row.metric.name)) continue;  // how the trial ran, not a measure of the task
    if (exclusions.participants.count(row.code) || exclusions.trials.count({row.code, row.task, row.trial_index})) continue;
    auto value = effective->trial_metric(row.code, row.task, row.trial_index, row.metric.name, row.metric.value);
    HERITAGE_TRY(value);
    if (value->corrected) ++out.corrected_values;
    const bool same_group = !out.rows.empty() && out.rows.back().participant == row.code &&
                            out.rows.back().within_level == row.within_level && out.rows.back().metric == row.metric.name;
    if (!same_group) {
      close_group();
      StudyRow r;
      r.participant = row.code;
      auto level = between_level_of(file, row.code, row.arm_json, out.design.between);
      HERITAGE_TRY(level);
      r.between_level = std::move(*level);
      const auto sub = sub_arms.find(row.code);
      if (sub != sub_arms.end()) r.sub_arm = sub->second;
      r.task = row.task;
      r.within_level = row.within_level;
      r.metric = row.metric.name;
      r.unit = row.metric.unit;
      metrics.insert(r.metric);
      out.rows.push_back(std::move(r));
    }
    sum += value->value;
    ++count;
    if (value->corrected) ++out.rows.back().corrected_trials;
    StudyRow trial = out.rows.back();
    trial.trial_index = row.trial_index;
    trial.value = value->value;
    trial.corrected_trials = value->corrected ? 1 : 0;
    out.trials.push_back(std::move(trial));
  }
  close_group();
  HERITAGE_TRY(add_questionnaire_rows(db, *effective, out, metrics, exclusions.participants));
  out.metrics.assign(metrics.begin(), metrics.end());
  return out;
}

std::optional<std::string> questionnaire_measure(const std::string& instrument, const std::string& item) {
  if (instrument == "realism_likert7") return item == "realism" ? std::optional<std::string>("realism") : std::nullopt;
  if (instrument != "nasa_tlx" || item.rfind("weight_", 0) == 0) return std::nullopt;
  if (item == "raw_0_100") return "tlx_raw";
  if (item == "weighted_0_100") return "tlx_weighted";
  return "tlx_" + item;
}

bool is_tlx_measure(const std::string& measure) { return measure.rfind("tlx_", 0) == 0; }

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
  return scoped_dataset(data, DatasetScope{metric, std::nullopt, data.design.within.has_value()});
}

Dataset scoped_dataset(const StudyData& data, const DatasetScope& scope) {
  std::vector<std::string> subj, between, within;
  Dataset ds;
  ds.source = data.db_file;
  ds.dv_name = scope.metric;
  ds.input = analysis::NumericInput::plain_double;
  for (const auto& r : data.rows) {
    if (r.metric != scope.metric || (scope.task && r.task != *scope.task)) continue;
    subj.push_back(r.participant);
    between.push_back(r.between_level);
    within.push_back(r.within_level);
    ds.dv.push_back(r.value);
    ds.lines.push_back(0);
  }
  ds.subject = analysis::make_subject_ids("participant", subj);
  ds.between.push_back(analysis::make_factor(data.design.between, between));
  order_levels(ds.between.back(), data.design.between_levels);
  if (scope.with_within && data.design.within) {
    ds.within.push_back(analysis::make_factor(*data.design.within, within));
    order_levels(ds.within.back(), data.design.within_levels);
  }
  return ds;
}

}  // namespace heritage::study
