// Between-subjects ANOVA with one or two factors, balanced or not, with sums
// of squares of Type I (sequential), II (each main effect after the other,
// interaction last) and III (sum-to-zero coding, as SPSS SSTYPE(3) and
// car::Anova(type = 3) with contr.sum). Also the dispatcher that picks the
// between or mixed analysis from a Dataset. Bad input (a factor with one
// level, an empty cell under Type III, zero residual df, a subject in two
// cells) returns an Error naming the file and the column.
#pragma once

#include "analysis/anova_table.hpp"
#include "analysis/dataset.hpp"
#include "common/result.hpp"

namespace heritage::analysis {

common::Result<AnovaTable> between_anova(const Dataset& data, SsType type);

// between_anova when the dataset has no within factor, mixed_anova otherwise.
common::Result<AnovaTable> run_anova(const Dataset& data, SsType type);

}  // namespace heritage::analysis
