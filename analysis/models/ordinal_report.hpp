// Writers for ordinal models (issue 16 item 6): JSON with `thresholds`,
// `fixed` rows {term, estimate, se, z, p}, `random` rows {group, term,
// variance, sd}, `loglik`, `aic` and `warnings`; text and Markdown tables.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>

#include "analysis/models/ordinal.hpp"
#include "analysis/report.hpp"

namespace heritage::analysis::models {

nlohmann::json to_json(const OrdinalFit& fit);
void write_ordinal(std::ostream& os, const OrdinalFit& fit, Format format);

}  // namespace heritage::analysis::models
