// The correction table as stored, and the one definition of a correction's
// cell key. A correction names a cell the way the exports show it: a table,
// a row key and a column. Row keys (built only here):
//   participant             CODE
//   trial_metric            CODE/TASK/TRIAL_INDEX
//   questionnaire_response  CODE/TASK/INSTRUMENT
// Corrections append, never overwrite; the latest one of a cell (highest id)
// is its value (store/effective_values.hpp applies it). The rules a new
// correction must pass are study/session/correction.hpp's.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "study/store/database.hpp"

namespace heritage::study::store {

struct CorrectionRecord {
  std::int64_t id = 0;
  std::string table, row_key, column;
  std::optional<std::string> old_value;  // the cell's value before this correction (empty: NULL)
  std::optional<std::string> new_value;
  std::string reason;
  std::string at_utc;
};

// The one INSERT of a correction row; returns its id.
Result<std::int64_t> insert_correction(Database& db, const CorrectionRecord& correction);
// Every correction, in the order appended.
Result<std::vector<CorrectionRecord>> load_corrections(Database& db);

// (table, row key, column)
using CellKey = std::tuple<std::string, std::string, std::string>;
// The latest correction of each cell.
std::map<CellKey, CorrectionRecord> latest_corrections(const std::vector<CorrectionRecord>& all);

inline constexpr const char* kParticipantTable = "participant";
inline constexpr const char* kTrialMetricTable = "trial_metric";
inline constexpr const char* kQuestionnaireTable = "questionnaire_response";

std::string participant_row_key(const std::string& code);
std::string trial_row_key(const std::string& code, const std::string& task, int trial_index);
std::string questionnaire_row_key(const std::string& code, const std::string& task, const std::string& instrument);
// Splits a row key into its n parts from the right, so the first part (the
// participant code) may itself hold a '/'; empty when a part is missing.
std::optional<std::vector<std::string>> split_row_key(const std::string& key, size_t n);
// The participant code a correction's row belongs to.
std::string correction_participant(const CorrectionRecord& correction);

}  // namespace heritage::study::store
