// Effective values: a stored cell with its latest correction applied. This
// is the one place that rule lives; the exports (and `study status` through
// them) and the analysis dataset read corrected cells only through it.
// A correction whose new value is NULL keeps the stored value (the cell still
// counts as corrected); a numeric cell whose correction is not a finite
// number is bad input naming correction.new_value.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "study/store/corrections.hpp"
#include "study/store/database.hpp"

namespace heritage::study::store {

struct EffectiveNumber {
  double value = 0;
  bool corrected = false;  // the value comes from a correction
};

class EffectiveValues {
 public:
  static Result<EffectiveValues> load(Database& db);

  // A trial's metric and a questionnaire item, given their stored values.
  Result<EffectiveNumber> trial_metric(const std::string& code, const std::string& task, int trial_index,
                                       const std::string& metric, double stored) const;
  Result<EffectiveNumber> questionnaire_item(const std::string& code, const std::string& task, const std::string& instrument,
                                             const std::string& item, double stored) const;
  // The latest correction of a participant column (gender, age_years); nullptr when none.
  const CorrectionRecord* participant_cell(const std::string& code, const std::string& column) const;
  // Every correction of a participant's rows, in the order appended.
  std::vector<CorrectionRecord> of_participant(const std::string& code) const;

 private:
  Result<EffectiveNumber> number(const CellKey& cell, double stored) const;
  std::string file_;
  std::vector<CorrectionRecord> all_;
  std::map<CellKey, CorrectionRecord> latest_;
};

}  // namespace heritage::study::store
