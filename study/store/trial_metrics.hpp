// A trial's metrics (table trial_metric): name, value and unit, written in
// the trial's commit transaction.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "study/store/database.hpp"

namespace heritage::study::store {

struct MetricRecord {
  std::string name;  // e.g. tct_s
  double value = 0;
  std::string unit;  // e.g. s
};

// The one INSERT of a trial_metric row (a cached statement: the commit path).
Status insert_trial_metric(Database& db, std::int64_t trial_id, const MetricRecord& metric);
// A trial's metrics, by name.
Result<std::vector<MetricRecord>> trial_metrics(Database& db, std::int64_t trial_id);

// A completed counted trial's metric with what the dataset groups it by.
struct TrialMetricRow {
  std::string code;
  std::string arm_json;  // the participant's allocation arm
  std::string task;
  std::string within_level;
  int trial_index = 0;
  MetricRecord metric;   // as stored (corrections: store/effective_values.hpp)
};
// Every metric of every completed counted trial, ordered by participant
// code, within level, metric name and trial index.
Result<std::vector<TrialMetricRow>> counted_trial_metrics(Database& db);

}  // namespace heritage::study::store
