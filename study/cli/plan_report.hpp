// How `heritage analyze` writes a sealed analysis plan's part of its report
// in the text formats (text, csv, markdown, latex): the plan and its seal,
// the exclusions with their counts, the hypotheses with the corrected
// p-values, the label in front of each analysis, and the provenance block.
// JSON gets the same content from study::plan_json and store::provenance_json.
#pragma once

#include <ostream>
#include <string>

#include "analysis/report.hpp"
#include "study/dataset/planned_analysis.hpp"
#include "study/store/provenance.hpp"

namespace heritage::cli {

// The plan's hash, the exclusions and the hypothesis tests (nothing without a plan).
void write_plan_summary(std::ostream& os, const study::PlannedStudyAnalysis& a, analysis::Format format);

// One line naming what follows as `label` (planned, exploratory ...), with `what` it is.
void write_label(std::ostream& os, const std::string& label, const std::string& what, analysis::Format format);

// The provenance (store::write_provenance_lines) as a block of the format.
void write_provenance_block(std::ostream& os, const study::store::Provenance& p, analysis::Format format);

}  // namespace heritage::cli
