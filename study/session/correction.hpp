// Corrections to stored study data: they never overwrite, they append. A
// correction names a cell the way a data manager sees it in an export (a
// table, a row key and a column), is checked against the stored row and the
// rules of its value (a finite metric, a TLX rating in steps of 5, weights
// that still sum to 15, a realism rating 1..7, a gender F|M|X, an age), and
// is written with its audit row in one transaction. The original value stays
// in its table; readers (the exports) take the latest correction of a cell.
// Not for the sealed allocation, session states or trial statuses, which are
// facts of the run and are never corrected.
//
// Correctable cells (row keys use the participant code, as the exports do):
//   participant             row CODE                   column gender | age_years
//   trial_metric            row CODE/TASK/TRIAL_INDEX  column a metric name (tct_s, ...)
//   questionnaire_response  row CODE/TASK/INSTRUMENT   column an item (mental, weight_mental, realism, ...)
// TRIAL_INDEX is the completed trial's trial_index as the exports print it;
// INSTRUMENT is nasa_tlx or realism_likert7. The TLX scores raw_0_100 and
// weighted_0_100 are derived: they are not corrected directly but recomputed
// (and appended as corrections of their own) when a rating or weight changes.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "common/result.hpp"
#include "study/store/corrections.hpp"
#include "study/store/database.hpp"

namespace heritage::study {

inline constexpr const char* kCorrectableTables = "participant, trial_metric, questionnaire_response";

// One requested edit of one row: column -> new value as text. Several columns
// of one row change together (e.g. two TLX weights, so the sum stays 15).
struct CorrectionEdit {
  std::string table;
  std::string row_key;
  std::vector<std::pair<std::string, std::string>> values;
  std::string reason;  // required, stored verbatim
};

// The stored form, the cell keys and the latest-correction rule are the store's.
using store::CellKey;
using store::correction_participant;
using store::CorrectionRecord;
using store::latest_corrections;
using store::load_corrections;
using store::questionnaire_row_key;
using store::trial_row_key;

// Checks the edit against the database and appends one correction per changed
// cell (plus the recomputed TLX scores) with their audit rows, atomically.
// Bad input (unknown table, row or column; a value its scale refuses; no
// reason; a value equal to the current one) is refused naming the flag
// (--table, --row, --column, --value, --reason) and nothing is written.
// Returns the records appended, in order.
common::Result<std::vector<CorrectionRecord>> append_correction(store::Database& db, const CorrectionEdit& edit,
                                                                const std::string& at_utc, const std::string& actor);

// The text form of a stored number in a correction (shortest round-trip).
std::string correction_number_text(double value);

// Checks that every correction row matches its audit row (the audit chain
// holds the content, so an edited or deleted correction shows), that every
// audited correction still exists, and that each cell's corrections chain:
// the first old value equals the value still stored in the table (so an
// overwritten original shows) and each later one the previous new value.
struct CorrectionVerification {
  std::int64_t corrections = 0;
  std::optional<std::int64_t> first_bad_id;  // correction id; empty when all hold
  std::string problem;
  bool ok() const { return !first_bad_id.has_value(); }
};
common::Result<CorrectionVerification> verify_corrections(store::Database& db);

}  // namespace heritage::study
