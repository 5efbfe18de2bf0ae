// Writers for the aligned rank transform: JSON (anova rows {effect, error,
// df1, df2, F, p}, ARTool's two checks, ART-C contrasts), text and Markdown
// tables, and the R (ARTool) script that reproduces the analysis.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>

#include "analysis/models/art.hpp"
#include "analysis/report.hpp"

namespace heritage::analysis::models {

// "DryMatter ~ Moisture*Fertilizer + Error(Tray)" (no Error() for lm).
std::string art_formula(const ArtResult& result);

nlohmann::json to_json(const ArtResult& result, const std::optional<ArtContrasts>& contrasts);
void write_art(std::ostream& os, const ArtResult& result, const std::optional<ArtContrasts>& contrasts,
               Format format);
// An R script (ARTool, emmeans for art.con) reading csv_path.
void write_art_r_script(std::ostream& os, const ArtResult& result, const ArtData& data, const std::string& csv_path,
                        const std::optional<std::string>& contrast_term);

}  // namespace heritage::analysis::models
