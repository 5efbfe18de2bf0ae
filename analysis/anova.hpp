// ANOVA of any factorial design: any number of between-subjects factors
// crossed with any number of within-subjects factors, balanced or not, as
// afex::aov_ez (car::Anova on the multivariate linear model of each
// subject's cell means) computes it.
//
// - Each subject contributes one value per within cell (replicate rows are
//   averaged); subjects missing a within cell are excluded and listed.
// - Effects are (between term) x (within term), named as R names them
//   (`treatment:gender:phase:hour`) and ordered as afex orders them. Effect
//   B:W is tested against its own stratum, subject x W within the between
//   cells: SS and error SS are the traces of car's hypothesis and error SSP
//   matrices on orthonormal contrasts of W, df1 = df(B) df(W), df2 =
//   (N - between cells) df(W).
// - Type III: sum-to-zero coding, each term after every other (car type 3,
//   SPSS SSTYPE(3)). Type II: each term after all terms that do not contain
//   it (car type 2). Type I: sequential, in the order above (base R's aov
//   with Error strata). The within main effects (between intercept) test the
//   unweighted mean of the cell means under Type III and the weighted (grand)
//   mean under Types I and II.
// - Every within term with more than one df gets Mauchly's test and the
//   Greenhouse-Geisser and Huynh-Feldt corrections, as car's
//   summary.Anova.mlm: HF = ((dfe+1) p GG - 2) / (p (dfe - p GG)), used
//   capped at 1; Mauchly's p with car's w2 term, which takes the number of
//   within cells where the textbook has the term's df (the two agree for
//   one within factor of three levels). Not available (and said in a note)
//   when the term's error SSP matrix is singular.
// - Generalized eta squared as afex's anova(): SS / (SS + the error SS of
//   every stratum + the SS of every effect that involves an observed factor
//   - this effect's SS if it involves one). By default no factor is observed
//   (all manipulated); `observed` names the measured ones (e.g. gender).
//
// Bad input (a factor with one level, a subject in two between cells, an
// empty between cell under Type III, zero residual df, an unknown observed
// factor) returns an Error naming the file and the column.
#pragma once

#include <string>
#include <vector>

#include "analysis/anova_table.hpp"
#include "analysis/dataset.hpp"
#include "common/result.hpp"

namespace heritage::analysis {

struct AnovaOptions {
  SsType type = SsType::type3;
  std::vector<std::string> observed;  // factors measured rather than manipulated (afex `observed`)
};

// The general design: data.between and data.within as given (either may be
// empty, not both); a within factor needs data.subject.
common::Result<AnovaTable> factorial_anova(const Dataset& data, const AnovaOptions& options);

// factorial_anova of a dataset without within factors (bad input if it has any).
common::Result<AnovaTable> between_anova(const Dataset& data, SsType type);

// factorial_anova of a dataset with at least one within factor.
common::Result<AnovaTable> mixed_anova(const Dataset& data, SsType type);

// factorial_anova with the default options.
common::Result<AnovaTable> run_anova(const Dataset& data, SsType type);

}  // namespace heritage::analysis
