// Writes an R script that reproduces a Heritage ANOVA from the exported CSV
// with afex (aov_ez, sum-to-zero contrasts) and car::Anova, so an analyst can
// cross-check our numbers. `heritage study export --r-script PATH` writes one for
// the exported CSV. The script is text; nothing here runs R.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "analysis/anova_table.hpp"

namespace heritage::analysis {

struct RScriptSpec {
  std::string csv_path;                 // as the script should open it (usually relative: "data.csv")
  std::string dv;
  std::optional<std::string> subject;   // required when `within` is not empty
  std::vector<std::string> between;
  std::vector<std::string> within;
  std::vector<std::string> observed;    // afex `observed` (generalized eta squared)
  SsType ss_type = SsType::type3;
  std::optional<std::string> filter_column;  // long exports with several metrics: keep rows where
  std::optional<std::string> filter_value;   // filter_column == filter_value
};

void write_r_script(std::ostream& os, const RScriptSpec& spec);

// `s` as an R string literal (quoted, with \" and \\ escaped); every R script writer uses it.
std::string r_string_literal(const std::string& s);

}  // namespace heritage::analysis
