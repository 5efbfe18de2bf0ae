// Report writers for analysis results: aligned text tables, JSON, CSV,
// Markdown and LaTeX (booktabs) for ANOVA tables, descriptives, simple
// effects and the seed's arm x task table, plus the APA sentence of an
// effect. Non-finite numbers are never printed as "nan": an infinite F is
// "inf" (JSON: the string "inf"), an undefined value is "n/a" (JSON: null).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/anova_table.hpp"
#include "analysis/descriptives.hpp"

namespace heritage::analysis {

enum class Format { text, json, csv, markdown, latex };
std::optional<Format> parse_format(std::string_view name);

// "F(1, 118) = 35.21, p < .001, ηp² = .23" (with GG-corrected df when the
// effect has a Greenhouse-Geisser correction and `corrected` is true).
std::string apa_sentence(const Effect& effect, bool corrected = false);

nlohmann::json to_json(const PValue& p);
// A number for JSON: NaN -> null, +-infinity -> "inf" / "-inf".
nlohmann::json json_number(double v);
// printf-formats v; "n/a" for NaN, "inf" / "-inf" for infinities.
std::string number_text(double v, const char* format);
nlohmann::json to_json(const AnovaTable& table);
nlohmann::json to_json(const Descriptives& d);
nlohmann::json to_json(const std::vector<SimpleEffect>& effects);
nlohmann::json to_json(const std::vector<ArmTaskRow>& rows);

void write_anova(std::ostream& os, const AnovaTable& table, Format format);
void write_descriptives(std::ostream& os, const Descriptives& d, Format format);
void write_simple_effects(std::ostream& os, const std::vector<SimpleEffect>& effects, Format format);
void write_arm_task_table(std::ostream& os, const std::vector<ArmTaskRow>& rows, const std::string& dv, Format format);

// A table of strings written in any of the formats (the building block of the
// writers above; also used by the CLI for small tables).
struct TextTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> numeric;  // per column: right-aligned in text, r in LaTeX
};
void write_table(std::ostream& os, const TextTable& table, Format format);

}  // namespace heritage::analysis
