#include "study/power/planned_effects.hpp"

#include <cmath>
#include <limits>

namespace heritage::study::power {

EffectSelection planned_effects(const std::optional<AnalysisPlan>& plan, const StudyAnalysis& pilot) {
  EffectSelection out;
  out.source = plan ? "analysis_plan" : "every ANOVA effect";
  const auto planned = [&](const std::string& dv, const std::string& effect) {
    if (!plan) return true;
    for (const Hypothesis& h : plan->hypotheses) {
      const PlannedMeasure* m = plan->find_measure(h.measure);
      if (h.measure == dv && h.effect == effect && m && m->model == MeasureModel::anova) return true;
    }
    return false;
  };
  for (const MeasureAnalysis& m : pilot.analyses) {
    if (!m.output) continue;
    for (const analysis::Effect& e : m.output->anova.effects)
      if (planned(m.dv, e.name)) out.effects.push_back(PlannedEffect{m.dv, e.name, m.scope});
  }
  if (plan)
    for (const Hypothesis& h : plan->hypotheses) {
      const PlannedMeasure* m = plan->find_measure(h.measure);
      if (!m || m->model != MeasureModel::anova)
        out.not_simulated.push_back(h.id + " (" + h.measure + ": " + (m ? to_string(m->model) : "not a planned measure") + ")");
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
