// What an analysis plan's exclusion rules read about each completed trial
// (study/protocol/analysis_plan.hpp, study/dataset/planned_analysis.hpp):
// whether it was a practice trial, its haptic servo overruns (the trial
// metric servo_overruns that live and simulated sessions commit from the
// servo core's counter; absent in a database from before simulated trials
// logged it), whether the experimenter ended it, its device_lost events,
// and how many telemetry samples the logger stored and dropped.
//
// The two quality metrics are named here, the one place the store reads
// them; study/session/trial_metrics.hpp declares their units for the
// writers. They describe how a trial ran, not the task: the exports show
// them, the analyses of measures leave them out.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "study/store/database.hpp"

namespace heritage::study::store {

inline constexpr std::string_view kServoOverrunsName = "servo_overruns";             // servo ticks that overran in the trial
inline constexpr std::string_view kEndedByExperimenterName = "ended_by_experimenter";  // 1 when ended by hand
bool is_quality_metric(std::string_view name);

struct TrialQuality {
  std::string code;  // participant
  std::string task;
  int trial_index = 0;
  bool practice = false;
  std::optional<std::int64_t> servo_overruns;  // empty: the trial has no servo_overruns metric
  bool ended_by_experimenter = false;
  std::int64_t device_lost_events = 0;
  std::int64_t telemetry_samples = 0;  // stored
  std::int64_t telemetry_dropped = 0;  // lost before the database
};

// Every completed trial (practice ones too), by participant code, task and trial index.
Result<std::vector<TrialQuality>> completed_trial_quality(Database& db);

}  // namespace heritage::study::store
