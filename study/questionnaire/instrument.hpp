// The questionnaire instruments a protocol can ask for, and the one name of
// each under which its answers are stored (questionnaire_response.instrument),
// corrected (row key CODE/TASK/INSTRUMENT) and exported.
#pragma once

#include <optional>
#include <string_view>

namespace heritage::study {

enum class Questionnaire { nasa_tlx, realism_likert7 };

inline constexpr const char* kTlxInstrument = "nasa_tlx";
inline constexpr const char* kRealismInstrument = "realism_likert7";

constexpr const char* instrument_name(Questionnaire q) {
  return q == Questionnaire::nasa_tlx ? kTlxInstrument : kRealismInstrument;
}

// The instrument a stored name stands for; empty for any other text.
constexpr std::optional<Questionnaire> parse_instrument(std::string_view name) {
  if (name == kTlxInstrument) return Questionnaire::nasa_tlx;
  if (name == kRealismInstrument) return Questionnaire::realism_likert7;
  return std::nullopt;
}

}  // namespace heritage::study
