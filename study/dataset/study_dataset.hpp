// Long-format datasets from a Heritage study database, for the analysis
// module: one row per participant x within level x metric, from completed,
// non-practice trials (replicate trials averaged), joined to the
// allocation's arm, and the design that the study's protocol snapshot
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
#include <string>
#include <vector>

#include "analysis/dataset.hpp"
#include "common/result.hpp"

namespace heritage::study {

struct StudyDesign {
  std::string protocol_id;
  std::string between;                      // e.g. mode
  std::vector<std::string> between_levels;
  std::optional<std::string> within;        // e.g. material
  std::vector<std::string> within_levels;
};

struct StudyRow {
  std::string participant;
  std::string between_level;
  std::string within_level;
  std::string metric;
  double value = 0.0;  // mean over the participant's completed trials of that level
  std::string unit;
  int corrected_trials = 0;  // trials whose value came from a correction
};

struct StudyData {
  std::string db_file;
  StudyDesign design;
  std::vector<std::string> metrics;  // metric names present, sorted
  std::vector<StudyRow> rows;
  int corrected_values = 0;  // trial metric values taken from corrections, all metrics
};

// Failure (exit 1) when the database cannot be opened or has no protocol;
// an empty `rows` when no trial has been completed yet (the caller says so).
common::Result<StudyData> load_study_data(const std::filesystem::path& db);

// The dataset of one metric: dv = metric, subject = participant, between and
// within as the design declares. Bad input when the metric is not present.
common::Result<analysis::Dataset> study_dataset(const StudyData& data, const std::string& metric);

}  // namespace heritage::study
