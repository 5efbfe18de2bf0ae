#include "study/dataset/study_dataset.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <set>

#include "study/store/effective_values.hpp"
#include "study/store/protocol_snapshot.hpp"
#include "study/store/study_store.hpp"
#include "study/store/trial_metrics.hpp"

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
  return d;
}

}  // namespace

common::Result<StudyData> load_study_data(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return common::failure(file, "", "no such database");
  auto db = store::open_study(path, /*read_only=*/true);
  HERITAGE_TRY(db);
  StudyData out;
  out.db_file = file;
  auto design = design_of(*db);
  HERITAGE_TRY(design);
  out.design = std::move(*design);
  auto effective = store::EffectiveValues::load(*db);
  HERITAGE_TRY(effective);
  // One row per completed counted trial and metric, ordered by participant,
  // within level and metric, so each group's replicates are adjacent.
  auto rows = store::counted_trial_metrics(*db);
  HERITAGE_TRY(rows);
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
    auto value = effective->trial_metric(row.code, row.task, row.trial_index, row.metric.name, row.metric.value);
    HERITAGE_TRY(value);
    if (value->corrected) ++out.corrected_values;
    const bool same_group = !out.rows.empty() && out.rows.back().participant == row.code &&
                            out.rows.back().within_level == row.within_level && out.rows.back().metric == row.metric.name;
    if (!same_group) {
      close_group();
      StudyRow r;
      r.participant = row.code;
      const nlohmann::json arm = nlohmann::json::parse(row.arm_json, nullptr, false);
      if (arm.is_discarded() || !arm.is_object() || !arm.contains(out.design.between) ||
          !arm[out.design.between].is_string())
        return common::bad_input(file, "allocation.arm",
                                 "participant " + r.participant + ": arm " + row.arm_json + " has no string '" +
                                     out.design.between + "'");
      r.between_level = arm[out.design.between].get<std::string>();
      r.within_level = row.within_level;
      r.metric = row.metric.name;
      r.unit = row.metric.unit;
      metrics.insert(r.metric);
      out.rows.push_back(std::move(r));
    }
    sum += value->value;
    ++count;
    if (value->corrected) ++out.rows.back().corrected_trials;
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
  ds.input = analysis::NumericInput::plain_double;
  for (const auto& r : data.rows) {
    if (r.metric != metric) continue;
    subj.push_back(r.participant);
    between.push_back(r.between_level);
    within.push_back(r.within_level);
    ds.dv.push_back(r.value);
    ds.lines.push_back(0);
  }
  ds.subject = analysis::make_subject_ids("participant", subj);
  ds.between.push_back(analysis::make_factor(data.design.between, between));
  order_levels(ds.between.back(), data.design.between_levels);
  if (data.design.within) {
    ds.within.push_back(analysis::make_factor(*data.design.within, within));
    order_levels(ds.within.back(), data.design.within_levels);
  }
  return ds;
}

}  // namespace heritage::study
