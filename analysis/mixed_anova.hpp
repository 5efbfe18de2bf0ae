// Mixed ANOVA with at most one between-subjects factor and one within-subjects
// factor, the subject given. Each effect is tested against its own stratum:
// the between effect against subjects within groups, the within effect and
// the interaction against the within residual. Subjects missing a within
// level are excluded and listed (as afex does); replicate rows of a subject
// and level are averaged. With more than two within levels it adds Mauchly's
// test and the Greenhouse-Geisser and Huynh-Feldt (Lecoutre form, as car)
// corrections. With unequal group sizes the within effect under Type III
// tests the unweighted mean of the group means (sum-to-zero coding, as afex
// and SPSS); under Types I and II the weighted (grand) mean.
#pragma once

#include "analysis/anova_table.hpp"
#include "analysis/dataset.hpp"
#include "common/result.hpp"

namespace heritage::analysis {

common::Result<AnovaTable> mixed_anova(const Dataset& data, SsType type);

}  // namespace heritage::analysis
