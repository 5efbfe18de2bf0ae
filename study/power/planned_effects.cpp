#include "study/power/planned_effects.hpp"

#include <cmath>
#include <limits>

namespace heritage::study::power {

std::vector<PlannedEffect> planned_effects(const nlohmann::json& /*protocol_document*/, const StudyAnalysis& pilot) {
  std::vector<PlannedEffect> out;
  for (const MeasureAnalysis& m : pilot.analyses) {
    if (!m.output) continue;
    for (const analysis::Effect& e : m.output->anova.effects) out.push_back(PlannedEffect{m.dv, e.name, m.scope});
  }
  return out;
}

EffectOutcome effect_outcome(const analysis::AnovaTable& table, const std::string& effect) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  for (const analysis::Effect& e : table.effects) {
    if (e.name != effect) continue;
    if (e.p.kind == analysis::PValue::Kind::undefined) return {nan, nan};
    // An underflowed p is below its reported bound, an exact zero is zero: both significant.
    const double p = e.p.kind == analysis::PValue::Kind::exact_zero ? 0.0 : e.p.p;
    return {p, e.partial_eta_sq};
  }
  return {nan, nan};
}

EffectOutcome effect_outcome(const StudyAnalysis& analysis, const PlannedEffect& effect) {
  for (const MeasureAnalysis& m : analysis.analyses)
    if (m.dv == effect.dv && m.scope == effect.scope && m.output) return effect_outcome(m.output->anova, effect.effect);
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  return {nan, nan};
}

}  // namespace heritage::study::power
