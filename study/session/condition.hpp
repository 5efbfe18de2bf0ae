// What one participant does, as revealed by the allocation: the arm (between
// levels), the override sub-arm, the within order, and per task (in that
// order) the trials, the shader override and the modality. The interactive
// app and simulated participants read this to configure the engine
// (study/protocol/scene_overrides.hpp takes TaskCondition::shader_override).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/result.hpp"
#include "study/enrollment/allocation.hpp"
#include "study/protocol/protocol.hpp"

namespace heritage::study {

struct TaskCondition {
  int position = 0;  // 0-based place in the participant's order
  std::string task_id;
  std::string within_level;
  int trials = 1;                              // counted trials
  bool practice_trial = false;                 // one uncounted practice trial first (trial_index 0)
  std::optional<std::string> shader_override;  // set when the sub-arm's override names this task
  int total_trials() const { return trials + (practice_trial ? 1 : 0); }
  bool is_practice(int trial_index) const { return practice_trial && trial_index == 0; }
};

struct Condition {
  std::string participant_code;
  std::string stratum;
  ArmLevels arm;
  std::optional<std::string> sub_arm;
  std::vector<std::string> within_order;
  Modality modality;                // how the modality factor's level is presented
  std::vector<TaskCondition> tasks;  // in the participant's order

  // The level of a between factor ("" when the factor is unknown).
  std::string level_of(const std::string& factor) const;
  // The exact condition of one task, as stored with each trial.
  std::string task_json(const TaskCondition& task) const;
};

common::Result<Condition> condition_for(const Protocol& protocol, const AllocationRow& allocation,
                                        const std::string& participant_code);

}  // namespace heritage::study
