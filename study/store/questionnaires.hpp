// Questionnaire answers (table questionnaire_response: one row per item) and
// the NASA-TLX pair presentation stored with a weighted response (table
// tlx_presentation, schema v2).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "study/store/database.hpp"

namespace heritage::study::store {

struct QuestionnaireItem {
  std::string instrument;  // nasa_tlx | realism_likert7
  std::string task;
  std::string item;        // e.g. mental, weight_mental, realism
  double value = 0;
};

// The one INSERT of a questionnaire_response row.
Status insert_questionnaire_item(Database& db, std::int64_t session_id, const QuestionnaireItem& item,
                                 const std::string& recorded_utc);
Result<bool> has_questionnaire_response(Database& db, std::int64_t session_id, const std::string& instrument,
                                        const std::string& task);
// A session's answers, in the order recorded.
Result<std::vector<QuestionnaireItem>> questionnaire_items(Database& db, std::int64_t session_id);

// One of the 15 comparisons as shown.
struct TlxPresentationRow {
  std::string code;  // the participant's (read only)
  std::string task;
  int position = 0;  // 1..15
  int pair_index = 0;
  std::string left_item, right_item, chosen;
  std::string order_seed;  // decimal uint64
};

// The one INSERT of a tlx_presentation row.
Status insert_tlx_presentation(Database& db, std::int64_t session_id, const TlxPresentationRow& row);
// A session's presentations by task and position (none in a schema-v1 study opened read-only).
Result<std::vector<TlxPresentationRow>> tlx_presentation(Database& db, std::int64_t session_id);
// Every presentation, by participant code, task and position.
Result<std::vector<TlxPresentationRow>> all_tlx_presentations(Database& db);

}  // namespace heritage::study::store
