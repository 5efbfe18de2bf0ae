#include "study/store/effective_values.hpp"

#include <charconv>
#include <cmath>

namespace heritage::study::store {

Result<EffectiveValues> EffectiveValues::load(Database& db) {
  auto all = load_corrections(db);
  HERITAGE_TRY(all);
  EffectiveValues v;
  v.file_ = db.path();
  v.latest_ = latest_corrections(*all);
  v.all_ = std::move(*all);
  return v;
}

Result<EffectiveNumber> EffectiveValues::number(const CellKey& cell, double stored) const {
  const auto it = latest_.find(cell);
  if (it == latest_.end()) return EffectiveNumber{stored, false};
  const auto& text = it->second.new_value;
  if (!text) return EffectiveNumber{stored, true};
  double value = 0;
  const char* end = text->data() + text->size();
  const auto parsed = std::from_chars(text->data(), end, value);
  if (text->empty() || parsed.ec != std::errc() || parsed.ptr != end || !std::isfinite(value))
    return common::bad_input(file_, "correction.new_value",
                             "correction " + std::to_string(it->second.id) + " of " + std::get<1>(cell) + " " + std::get<2>(cell) +
                                 " holds '" + *text + "', not a finite number");
  return EffectiveNumber{value, true};
}

Result<EffectiveNumber> EffectiveValues::trial_metric(const std::string& code, const std::string& task, int trial_index,
                                                      const std::string& metric, double stored) const {
  return number({kTrialMetricTable, trial_row_key(code, task, trial_index), metric}, stored);
}

Result<EffectiveNumber> EffectiveValues::questionnaire_item(const std::string& code, const std::string& task,
                                                            const std::string& instrument, const std::string& item,
                                                            double stored) const {
  return number({kQuestionnaireTable, questionnaire_row_key(code, task, instrument), item}, stored);
}

const CorrectionRecord* EffectiveValues::participant_cell(const std::string& code, const std::string& column) const {
  const auto it = latest_.find({kParticipantTable, participant_row_key(code), column});
  return it == latest_.end() ? nullptr : &it->second;
}

std::vector<CorrectionRecord> EffectiveValues::of_participant(const std::string& code) const {
  std::vector<CorrectionRecord> out;
  for (const auto& c : all_)
    if (correction_participant(c) == code) out.push_back(c);
  return out;
}

}  // namespace heritage::study::store
