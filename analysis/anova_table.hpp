// The result of an ANOVA, whatever the design: effects named as R names them
// (`mode`, `material`, `mode:material`), each with its own error term, the
// error strata, the subjects that were excluded and why, and for every within
// term with more than one df Mauchly's test and the Greenhouse-Geisser and
// Huynh-Feldt corrections. An undefined statistic (0/0) is NaN, which every
// writer prints as n/a (JSON null). Plain data; the writers are in report.hpp.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "analysis/distributions.hpp"

namespace heritage::analysis {

enum class SsType { type1 = 1, type2 = 2, type3 = 3 };

struct CorrectedTest {
  double epsilon = 1.0;         // as used for df1 and df2 (Huynh-Feldt: capped at 1; NaN when undefined)
  double epsilon_uncapped = 1.0;  // Huynh-Feldt as car and afex's summary print it (may exceed 1)
  double df1 = 0.0;
  double df2 = 0.0;
  PValue p;
};

struct Effect {
  std::string name;            // "mode", "material", "mode:material"
  double df1 = 0.0;
  double df2 = 0.0;            // df of the effect's own error term
  double ss = 0.0;
  double ms = 0.0;
  double F = 0.0;              // +inf when the error SS is 0 and ss > 0; NaN when both are 0
  PValue p;
  double partial_eta_sq = 0.0; // ss / (ss + error ss); NaN when both are 0
  double ges = 0.0;            // generalized eta squared (afex `ges`, see anova.hpp); NaN when undefined
  std::string error_term;      // the stratum the effect is tested against
  std::optional<CorrectedTest> greenhouse_geisser;
  std::optional<CorrectedTest> huynh_feldt;
};

struct Stratum {
  std::string name;  // "residual", "subject:group" (between subjects), "within residual"
  double df = 0.0;
  double ss = 0.0;
  double ms = 0.0;
};

struct Exclusion {
  std::string subject;
  std::string reason;
};

struct Mauchly {
  std::string effect;  // the within term it applies to ("phase", "phase:hour"); every effect with it shares it
  double W = 1.0;
  PValue p;
};

struct AnovaTable {
  std::string design;                 // "between", "within" (no between factor) or "mixed"
  std::string dv;
  SsType ss_type = SsType::type3;
  std::vector<std::string> between;   // factor names
  std::vector<std::string> within;
  std::vector<std::string> observed;  // factors treated as measured in ges
  size_t n_subjects = 0;              // subjects (or observations without a subject column) analysed
  size_t n_observations = 0;          // rows used
  std::vector<Exclusion> excluded;
  std::vector<Effect> effects;
  std::vector<Stratum> strata;
  std::vector<Mauchly> sphericity;
  std::vector<std::string> notes;     // e.g. "averaged 2 rows per subject and cell"
};

}  // namespace heritage::analysis
