// The aligned rank transform ANOVA (Wobbrock, Findlater, Gergle and Higgins,
// CHI 2011), as ARTool's art() and anova.art() (issue 16 item 4).
//
// For each effect of the full factorial of the fixed factors, the response
// is aligned (the residual from the full-factorial cell means plus the
// effect's estimate: the inclusion-exclusion sum of the marginal means of
// the factors it involves, signed by order; for up to three factors this is
// ARTool's rule term for term, while for four or more ARTool's code also
// subtracts lower-order terms that merely share a factor, which breaks its
// own zero-sum check, and the inclusion-exclusion here does not), rounded
// to 8 decimals (as
// ARTool, so that ties are found consistently), given average ranks, and
// the full factorial model is fitted to the ranks; only the effect's own
// row is kept. Without a subject the model is lm with Type III tests
// (sum-to-zero coding, ARTool's default); with a subject it is
// aov(... + Error(subject)) with sequential sums of squares in the subject
// and within strata, as ARTool does for Error() models. ARTool's two checks
// are computed: each aligned response sums to zero, and the ANOVA of each
// aligned (unranked) response gives F of about 0 for every other effect.
//
// ART-C contrasts (Elkin, Kay, Higgins and Wobbrock, UIST 2021; art.con):
// the factors of a term are combined into one factor, the response aligned
// and ranked for that factor's main effect in the full factorial of it and
// the remaining factors, and the estimated marginal means of the combined
// levels compared pairwise, Tukey-adjusted (emmeans' default for
// art.con). Without a subject the model is lm. With Error(subject) (aov),
// for a balanced design and a term whose factors are all between or all
// within subjects, the term is estimated in one stratum and the contrasts
// use that stratum's residual mean square and df (as emmeans does for an
// aovlist then); other terms of an Error(subject) model return bad_input.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/csv.hpp"
#include "analysis/dataset.hpp"
#include "analysis/distributions.hpp"
#include "common/result.hpp"

namespace heritage::analysis::models {

struct ArtData {
  std::string source;
  std::string dv;
  std::vector<double> y;
  std::vector<Factor> factors;         // the fixed factors, in formula order
  std::vector<bool> within;            // per factor: varies within subject
  std::optional<SubjectIds> subject;   // Error(subject) when present
};

struct ArtSpec {
  std::string dv;
  std::optional<std::string> subject;
  std::vector<std::string> between;
  std::vector<std::string> within;
};

// Reads the named columns (the response must be numeric; factors are
// sorted as R's factor() sorts them). Bad input: a missing column, an empty
// or non-numeric response (file:line), a within factor without a subject,
// a between factor that varies within a subject.
common::Result<ArtData> art_data_from_csv(const CsvTable& table, const ArtSpec& spec);

struct ArtTest {
  std::string effect;       // "Moisture:Fertilizer"
  std::string aligned_by;   // the effect the response was aligned for
  std::string error;        // "residual" (lm), the subject name or "Within" (aov)
  double df1 = 0.0, df2 = 0.0;
  double ss = 0.0, ss_error = 0.0;
  double F = 0.0;
  PValue p;
};

struct ArtResult {
  std::string model;                    // "lm" (Type III) or "aov" (Type I in strata)
  std::string dv;
  std::string subject;
  std::vector<std::string> effects;     // every effect of the full factorial, R's order
  std::vector<ArtTest> anova;           // the ART tests: one row per effect (and stratum)
  size_t n_observations = 0;
  // ARTool's checks (summary.art).
  std::vector<double> aligned_sums;     // per effect: sum of its aligned responses
  bool aligned_sums_zero = true;        // mean |sum| <= sqrt(machine eps), as all.equal
  std::vector<ArtTest> aligned_anova;   // other effects' F on each aligned response
  double max_aligned_F = 0.0;
  bool aligned_F_zero = true;
  std::vector<std::string> warnings;
  Eigen::MatrixXd aligned;              // n x effects
  Eigen::MatrixXd ranks;                // n x effects
};

common::Result<ArtResult> art_anova(const ArtData& data);

// The aligned response for every effect (n x effects), as art()'s aligned.
Eigen::MatrixXd art_align(const std::vector<double>& y, const std::vector<Factor>& factors,
                          const std::vector<std::uint32_t>& terms);
// Average ranks (ties share the mean rank) of x rounded to 8 decimals.
Eigen::VectorXd art_rank(const Eigen::VectorXd& x);

struct ArtContrast {
  std::string contrast;  // "m1,f1 - m1,f2"
  double estimate = 0.0, se = 0.0, df = 0.0, t = 0.0;
  double p = 1.0;        // Tukey-adjusted
};

struct ArtContrasts {
  std::string term;                // "Moisture" or "Moisture:Fertilizer"
  std::string adjust = "tukey";
  size_t n_means = 0;
  std::vector<ArtContrast> rows;
};

// term: factor names joined by ':' as in the ANOVA table.
common::Result<ArtContrasts> art_contrasts(const ArtData& data, const std::string& term);

}  // namespace heritage::analysis::models
