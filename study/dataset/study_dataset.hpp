// Long-format datasets from a Heritage study database, for the analysis
// module: one row per participant x within level x metric, from completed,
// non-practice trials (replicate trials averaged; the quality metrics
// servo_overruns and ended_by_experimenter, store/trial_quality.hpp, are
// the exclusion rules' and not measures), plus one row per
// participant x task for every questionnaire score (NASA-TLX raw, weighted
// and the six ratings on 0-100, the realism rating), named as the export's
// columns name them (tlx_raw, tlx_weighted, tlx_mental, ..., realism),
// joined to the allocation's arm and sub-arm, and the design that the
// study's protocol snapshot
// declares (between factor from design.between[0], within factor from
// design.within[0]). Metric values are the store's effective values
// (store/effective_values.hpp): a metric that `heritage study correct`
// corrected enters with its latest corrected value, exactly as the exports
// show it. Opens the database read-only and never writes to it.
//
// This is the study side of the study -> analysis edge: it builds the
// neutral analysis::Dataset, so analysis/ never sees the study database.
#pragma once

#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "analysis/dataset.hpp"
#include "common/result.hpp"
#include "study/store/database.hpp"

namespace heritage::study {

struct StudyDesign {
  std::string protocol_id;
  std::string between;                      // e.g. mode
  std::vector<std::string> between_levels;
  std::optional<std::string> within;        // e.g. material
  std::vector<std::string> within_levels;
  std::vector<std::pair<std::string, std::string>> tasks;  // task id -> within level, protocol order
  struct Override {
    std::string name;                      // the sub-arm, e.g. blinn_phong_ablation
    std::string shader;                    // "" when it sets none
    std::vector<std::string> tasks;        // tasks it applies to (empty: all)
  };
  std::vector<Override> overrides;
};

struct StudyRow {
  std::string participant;
  std::string between_level;
  std::string within_level;
  std::string task;
  int trial_index = 0;                 // in `trials`; 0 in `rows`
  std::optional<std::string> sub_arm;  // the override subset the participant's slot belongs to
  std::string metric;
  double value = 0.0;  // mean over the participant's completed trials of that level
  std::string unit;
  int corrected_trials = 0;  // trials whose value came from a correction
};

struct StudyData {
  std::string db_file;
  StudyDesign design;
  std::vector<std::string> metrics;  // measure names present (trial metrics and questionnaire scores), sorted
  std::vector<StudyRow> rows;
  // The trial metrics unaveraged: one row per completed counted trial and
  // metric (effective values), in `rows`' order: the mixed models' observations.
  std::vector<StudyRow> trials;
  int corrected_values = 0;  // trial metric values taken from corrections, all metrics
};

// Trials and participants left out (an analysis plan's exclusion rules,
// planned_analysis.hpp): an excluded trial's metrics do not enter its
// participant's means; an excluded participant contributes no row at all.
struct DataExclusions {
  std::set<std::tuple<std::string, std::string, int>> trials;  // participant code, task, trial index
  std::set<std::string> participants;                          // codes
};

// Failure (exit 1) when the database cannot be opened or has no protocol;
// an empty `rows` when no trial has been completed yet (the caller says so).
common::Result<StudyData> load_study_data(const std::filesystem::path& db, const DataExclusions& exclusions = {});
// The same from a database already opened (and checked) by store::open_study.
common::Result<StudyData> load_study_data(store::Database& db, const std::string& file, const DataExclusions& exclusions = {});

// The dataset of one metric: dv = metric, subject = participant, between and
// within as the design declares. Bad input when the metric is not present.
common::Result<analysis::Dataset> study_dataset(const StudyData& data, const std::string& metric);

// The rows of one measure, optionally of one task only, with or without the
// within factor (a task-scoped dataset has one within level: between only).
struct DatasetScope {
  std::string metric;
  std::optional<std::string> task;
  bool with_within = true;
};
analysis::Dataset scoped_dataset(const StudyData& data, const DatasetScope& scope);

// The measure name of a stored questionnaire item, as the export's column
// (nasa_tlx raw_0_100 -> tlx_raw, frustration -> tlx_frustration,
// realism_likert7 realism -> realism); nullopt for what is not analysed
// (the TLX weights).
std::optional<std::string> questionnaire_measure(const std::string& instrument, const std::string& item);

// True for the NASA-TLX scores (stored on 0-100; the seed reports 0-10).
bool is_tlx_measure(const std::string& measure);

}  // namespace heritage::study
