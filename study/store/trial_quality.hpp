// What an analysis plan's exclusion rules read about each completed trial
// (study/protocol/analysis_plan.hpp, study/dataset/planned_analysis.hpp):
// whether it was a practice trial, its haptic servo overruns (the trial
// metric servo_overruns the session app commits; absent for simulated
// participants), whether the experimenter ended it, its device_lost events,
// and how many telemetry samples the logger stored and dropped.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "study/store/database.hpp"

namespace heritage::study::store {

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
