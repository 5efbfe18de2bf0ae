#include "study/session/condition.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>

namespace heritage::study {

std::string Condition::level_of(const std::string& factor) const {
  for (const auto& [f, level] : arm)
    if (f == factor) return level;
  return {};
}

std::string Condition::task_json(const TaskCondition& t) const {
  nlohmann::ordered_json arm_j = nlohmann::ordered_json::object();
  for (const auto& [f, level] : arm) arm_j[f] = level;
  nlohmann::ordered_json j = {
      {"arm", arm_j},
      {"sub_arm", sub_arm ? nlohmann::ordered_json(*sub_arm) : nlohmann::ordered_json(nullptr)},
      {"task", t.task_id},
      {"within_level", t.within_level},
      {"task_position", t.position},
      {"shader_override", t.shader_override ? nlohmann::ordered_json(*t.shader_override) : nlohmann::ordered_json(nullptr)},
      {"input", modality.input},
      {"display", modality.display},
      {"haptics", modality.haptics}};
  return j.dump();
}

common::Result<Condition> condition_for(const Protocol& p, const AllocationRow& a, const std::string& code) {
  Condition c;
  c.participant_code = code;
  c.stratum = a.stratum;
  c.arm = a.arm;
  c.sub_arm = a.sub_arm;
  c.within_order = a.within_order;
  const std::string level = c.level_of(p.modality_factor);
  const Modality* m = p.find_modality(level);
  if (!m) return common::failure("", "allocation.arm", "the arm has no level of the modality factor '" + p.modality_factor + "'");
  c.modality = *m;
  const ConditionOverride* ov = nullptr;
  if (a.sub_arm)
    for (const auto& o : p.overrides)
      if (o.name == *a.sub_arm) ov = &o;
  if (a.sub_arm && !ov) return common::failure("", "allocation.sub_arm", "'" + *a.sub_arm + "' is not an override of the protocol");
  for (const auto& level_name : a.within_order) {
    const auto it = std::find_if(p.tasks.begin(), p.tasks.end(), [&](const Task& t) { return t.within_level == level_name; });
    if (it == p.tasks.end()) return common::failure("", "allocation.within_order", "'" + level_name + "' has no task in the protocol");
    TaskCondition t;
    t.position = static_cast<int>(c.tasks.size());
    t.task_id = it->id;
    t.within_level = it->within_level;
    t.trials = it->trials;
    t.practice_trial = it->practice_trial;
    if (ov && ov->shader && std::find(ov->tasks.begin(), ov->tasks.end(), it->id) != ov->tasks.end())
      t.shader_override = engine::to_string(*ov->shader);
    c.tasks.push_back(std::move(t));
  }
  return c;
}

}  // namespace heritage::study
