#include "study/dataset/planned_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "analysis/descriptives.hpp"
#include "analysis/models/art.hpp"
#include "analysis/report.hpp"
#include "study/store/protocol_snapshot.hpp"
#include "study/store/study_store.hpp"
#include "study/store/trial_quality.hpp"

namespace heritage::study {

namespace {

// The factors of an effect term ("mode:material"), sorted, so that a plan's
// "material:mode" finds R's "mode:material".
std::vector<std::string> term_parts(const std::string& term) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (;;) {
    const size_t colon = term.find(':', start);
    parts.push_back(term.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  std::sort(parts.begin(), parts.end());
  return parts;
}

std::string fixed(double v, const char* format) { return analysis::number_text(v, format); }

// Marginal mean of each level of `factor` (unweighted over the other factors' cells).
std::map<std::string, double> marginal_means(const analysis::Descriptives& d, const std::string& factor) {
  std::map<std::string, std::pair<double, int>> sums;
  const auto at = std::find(d.factors.begin(), d.factors.end(), factor);
  if (at == d.factors.end()) return {};
  const size_t k = static_cast<size_t>(at - d.factors.begin());
  for (const auto& c : d.cells) {
    auto& s = sums[c.levels[k]];
    s.first += c.mean;
    ++s.second;
  }
  std::map<std::string, double> out;
  for (const auto& [level, s] : sums) out[level] = s.first / s.second;
  return out;
}

// The test of one hypothesis in one of its measure's ANOVAs.
HypothesisTest test_in(const Hypothesis& h, const MeasureAnalysis& m) {
  HypothesisTest t;
  t.hypothesis = h;
  t.scope = m.scope;
  t.model = "anova";
  if (m.not_analysed) {
    t.not_tested = "the measure was not analysed: " + *m.not_analysed;
    return t;
  }
  const auto wanted = term_parts(h.effect);
  const analysis::Effect* effect = nullptr;
  for (const auto& e : m.output->anova.effects)
    if (term_parts(e.name) == wanted) effect = &e;
  if (!effect) {
    t.not_tested = "the " + m.design + " ANOVA of " + m.dv + (m.scope == "all" ? "" : " in task " + m.scope) +
                   " has no effect " + h.effect;
    return t;
  }
  t.test = "F(" + fixed(effect->df1, "%g") + ", " + fixed(effect->df2, "%g") + ") = " + fixed(effect->F, "%.2f");
  t.p = effect->p;
  if (wanted.size() == 1) {
    const auto means = marginal_means(m.output->descriptives, wanted[0]);
    if (means.size() == 2) {
      const auto lo = std::min_element(means.begin(), means.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
      const auto hi = lo == means.begin() ? std::next(means.begin()) : means.begin();
      t.observed = lo->first + " < " + hi->first;
    }
  }
  return t;
}

// A test row's p as the model writers store it ("p_underflow" when only the bound).
analysis::PValue p_of(const nlohmann::json& row) {
  return {row["p"].get<double>(), row.value("p_underflow", false) ? analysis::PValue::Kind::underflow : analysis::PValue::Kind::value};
}

// The effect's test in a mixed model's fit (study_models.hpp): the F test of
// the term (LMM, Satterthwaite df), the likelihood-ratio test of the term
// (CLMM, Type II: analysis/models/ordinal_lr.hpp), or for the GLMM the Wald
// z of its one coefficient where that coefficient is the effect (a model of
// the between factor alone, or the highest-order term of a crossed model).
HypothesisTest test_in_fit(const Hypothesis& h, const MeasureModelFit& fit, const StudyAnalysis& anovas) {
  HypothesisTest t;
  t.hypothesis = h;
  t.scope = fit.scope;
  t.model = to_string(fit.model);
  if (fit.not_fitted) {
    t.not_tested = "the model was not fitted: " + *fit.not_fitted;
    return t;
  }
  const auto wanted = term_parts(h.effect);
  const nlohmann::json& j = fit.json;
  if (j.contains("anova")) {
    for (const auto& row : j["anova"])
      if (term_parts(row.value("effect", std::string())) == wanted && row["p"].is_number()) {
        t.test = "F(" + fixed(row["df1"].get<double>(), "%.3g") + ", " + fixed(row["df2"].get<double>(), "%.3g") +
                 ") = " + fixed(row["F"].get<double>(), "%.2f");
        t.p = p_of(row);
      }
  } else if (fit.model == MeasureModel::clmm) {
    for (const auto& row : j.value("lr_tests", nlohmann::json::array()))
      if (term_parts(row.value("effect", std::string())) == wanted && row["p"].is_number()) {
        t.test = "LR chi2(" + std::to_string(row["df"].get<int>()) + ") = " + fixed(row["chisq"].get<double>(), "%.2f");
        t.p = p_of(row);
      }
    if (!t.p && j.contains("lr_tests_not_computed"))
      t.not_tested = "the likelihood-ratio tests of the clmm failed: " + j["lr_tests_not_computed"].get<std::string>();
  } else {
    const size_t factors = j.contains("levels") ? j["levels"].size() : 0;
    std::vector<const nlohmann::json*> rows;
    for (const auto& row : j.value("fixed", nlohmann::json::array())) {
      const auto parts = term_parts(row.value("term", std::string()));
      if (parts.size() != wanted.size()) continue;
      bool match = true;
      for (const auto& part : parts)
        match = match && std::any_of(wanted.begin(), wanted.end(), [&](const std::string& f) { return part.rfind(f, 0) == 0; });
      if (match) rows.push_back(&row);
    }
    if (wanted.size() < factors)
      t.not_tested = "in the crossed " + t.model + " a coefficient of " + h.effect +
                     " is its simple effect at the reference level; its main effect needs a likelihood-ratio test, "
                     "which this build does not compute";
    else if (rows.size() != 1)
      t.not_tested = "the " + t.model + " has " + std::to_string(rows.size()) + " coefficients of " + h.effect + " (1 needed for a Wald test)";
    else if ((*rows[0])["p"].is_number()) {
      t.test = "z = " + fixed((*rows[0]).value("z", std::nan("")), "%.2f");
      t.p = analysis::PValue{(*rows[0])["p"].get<double>(), analysis::PValue::Kind::value};
    }
  }
  if (!t.p && !t.not_tested) t.not_tested = "the " + t.model + " of " + fit.dv + " has no test of " + h.effect;
  // The direction from the participant means, as for the ANOVA.
  for (const auto& m : anovas.analyses)
    if (m.dv == fit.dv && m.scope == fit.scope && m.output && wanted.size() == 1) t.observed = test_in(h, m).observed;
  return t;
}

// The aligned rank transform of a measure's per-participant cell means (the
// data of its ANOVA, scoped_dataset), as ARTool's art(y ~ between * within +
// (1|participant)) then anova(): for the mixed design, over the participants
// with every within cell (the complete subjects the ANOVA uses), the ranks
// fitted with Error(participant) strata; within a task, one value per
// participant (lm).
analysis::models::ArtData art_data_of(const analysis::Dataset& ds) {
  analysis::models::ArtData d;
  d.source = ds.source;
  d.dv = ds.dv_name;
  std::vector<bool> keep(ds.rows(), true);
  if (!ds.within.empty()) {
    std::map<std::uint32_t, std::set<std::uint32_t>> cells;
    for (size_t i = 0; i < ds.rows(); ++i) cells[ds.subject->codes[i]].insert(ds.within.front().codes[i]);
    for (size_t i = 0; i < ds.rows(); ++i)
      keep[i] = cells[ds.subject->codes[i]].size() == ds.within.front().levels.size();
  }
  for (const auto* group : {&ds.between, &ds.within})
    for (const auto& f : *group) {
      d.factors.push_back(analysis::Factor{f.name, f.levels, {}});  // the protocol's level order, as the ANOVA's
      d.within.push_back(group == &ds.within);
    }
  std::vector<std::string> subjects;
  for (size_t i = 0; i < ds.rows(); ++i) {
    if (!keep[i]) continue;
    d.y.push_back(ds.dv[i] + ds.dv_offset);
    subjects.emplace_back(ds.subject->id(ds.subject->codes[i]));
    size_t k = 0;
    for (const auto* group : {&ds.between, &ds.within})
      for (const auto& f : *group) d.factors[k++].codes.push_back(f.codes[i]);
  }
  d.subject = analysis::make_subject_ids("participant", subjects);
  return d;
}

// The test of a hypothesis in the ART of one of its measure's analyses.
HypothesisTest art_test_in(const Hypothesis& h, const MeasureAnalysis& m, const StudyData& data) {
  HypothesisTest t = test_in(h, m);  // the reason it cannot be analysed, and the observed order
  t.model = to_string(MeasureModel::art);
  t.test.reset();
  t.p.reset();
  if (m.not_analysed) return t;
  t.not_tested.reset();
  const bool all = m.scope == "all";
  auto result = analysis::models::art_anova(
      art_data_of(scoped_dataset(data, DatasetScope{m.dv, all ? std::nullopt : std::optional<std::string>(m.scope), all})));
  if (!result) {
    t.not_tested = "the aligned rank transform failed: " + result.error().message();
    return t;
  }
  const auto wanted = term_parts(h.effect);
  for (const auto& row : result->anova)
    if (term_parts(row.effect) == wanted) {
      t.test = "ART F(" + fixed(row.df1, "%g") + ", " + fixed(row.df2, "%g") + ") = " + fixed(row.F, "%.2f");
      t.p = row.p;
    }
  if (!t.p) t.not_tested = "the aligned rank transform of " + m.dv + " has no effect " + h.effect;
  return t;
}

std::vector<double> adjusted(const std::vector<double>& p, Correction c) {
  switch (c) {
    case Correction::none: return p;
    case Correction::holm: return analysis::holm(p);
    case Correction::bonferroni: return analysis::bonferroni(p);
    case Correction::fdr: return analysis::benjamini_hochberg(p);
  }
  return p;
}

void apply_correction(PlannedStudyAnalysis& a) {
  std::vector<double> p;
  std::vector<size_t> index;
  for (size_t i = 0; i < a.hypotheses.size(); ++i)
    if (a.hypotheses[i].p && a.hypotheses[i].p->kind != analysis::PValue::Kind::undefined) {
      p.push_back(a.hypotheses[i].p->p);
      index.push_back(i);
    }
  a.family_size = p.size();
  const auto adj = adjusted(p, a.plan->plan.correction);
  for (size_t k = 0; k < index.size(); ++k) {
    HypothesisTest& t = a.hypotheses[index[k]];
    t.p_adjusted = adj[k];
    const bool significant = adj[k] < a.plan->plan.alpha;
    const auto& d = t.hypothesis.direction;
    t.supported = significant && (!d || (t.observed && *t.observed == d->lower + " < " + d->higher));
  }
}

HypothesisTest no_values(const Hypothesis& h, MeasureModel model) {
  HypothesisTest t;
  t.hypothesis = h;
  t.model = to_string(model);
  t.not_tested = "the database has no values of " + h.measure + " (after the exclusions)";
  return t;
}

void test_hypotheses(PlannedStudyAnalysis& a, const std::optional<std::string>& dv) {
  for (const auto& h : a.plan->plan.hypotheses) {
    if (dv && h.measure != *dv) continue;
    const PlannedMeasure* pm = a.plan->plan.find_measure(h.measure);
    if (pm->model == MeasureModel::art) {
      bool any = false;
      for (const auto& m : a.analysis.analyses)
        if (m.dv == h.measure) {
          a.hypotheses.push_back(art_test_in(h, m, a.data));
          any = true;
        }
      if (!any) a.hypotheses.push_back(no_values(h, pm->model));
      continue;
    }
    if (pm->model != MeasureModel::anova) {
      bool any = false;
      for (const auto& fit : a.fits)
        if (fit.dv == h.measure) {
          a.hypotheses.push_back(test_in_fit(h, fit, a.analysis));
          any = true;
        }
      if (!any) a.hypotheses.push_back(no_values(h, pm->model));
      continue;
    }
    bool any = false;
    for (const auto& m : a.analysis.analyses)
      if (m.dv == h.measure) {
        a.hypotheses.push_back(test_in(h, m));
        any = true;
      }
    if (!any) a.hypotheses.push_back(no_values(h, pm->model));
  }
  apply_correction(a);
}

RuleCount count_rule(const ExclusionRule& rule, const std::vector<store::TrialQuality>& trials, PlanExclusions& out) {
  RuleCount c;
  c.kind = rule.kind;
  c.description = rule.describe();
  auto exclude_trial = [&](const store::TrialQuality& t) {
    ++c.trials;
    out.data.trials.insert({t.code, t.task, t.trial_index});
  };
  switch (rule.kind) {
    case ExclusionKind::practice_trials:
      for (const auto& t : trials) c.trials += t.practice ? 1 : 0;
      break;
    case ExclusionKind::servo_overruns: {
      std::map<std::string, std::int64_t> per_session;
      int recorded = 0;
      for (const auto& t : trials) {
        if (t.practice || !t.servo_overruns) continue;
        ++recorded;
        per_session[t.code] += *t.servo_overruns;
        if (rule.max_per_trial && *t.servo_overruns > *rule.max_per_trial) exclude_trial(t);
      }
      if (rule.max_per_session)
        for (const auto& [code, n] : per_session)
          if (n > *rule.max_per_session) {
            c.participants.push_back(code);
            out.data.participants.insert(code);
          }
      if (recorded == 0) c.note = "no counted trial records servo overruns (a database written before every trial logged the metric servo_overruns)";
      break;
    }
    case ExclusionKind::telemetry_dropped: {
      int without = 0;
      for (const auto& t : trials) {
        if (t.practice) continue;
        const std::int64_t total = t.telemetry_samples + t.telemetry_dropped;
        if (total == 0) {
          ++without;
          continue;
        }
        if (static_cast<double>(t.telemetry_dropped) / static_cast<double>(total) > rule.max_fraction) exclude_trial(t);
      }
      if (without > 0) c.note = std::to_string(without) + " counted trial(s) have no telemetry; the rule does not apply to them";
      break;
    }
    case ExclusionKind::device_lost:
      for (const auto& t : trials)
        if (!t.practice && t.device_lost_events > 0) exclude_trial(t);
      break;
    case ExclusionKind::ended_by_experimenter:
      for (const auto& t : trials)
        if (!t.practice && t.ended_by_experimenter) exclude_trial(t);
      break;
  }
  return c;
}

}  // namespace

common::Result<std::optional<StudyPlan>> read_study_plan(const std::filesystem::path& path) {
  auto db = store::open_study(path, /*read_only=*/true);
  HERITAGE_TRY(db);
  auto design = store::read_snapshot_design(*db);
  HERITAGE_TRY(design);
  const auto protocol = nlohmann::json::parse(design->snapshot.json, nullptr, /*allow_exceptions=*/false);
  if (!protocol.is_object() || !protocol.contains("analysis_plan")) return std::optional<StudyPlan>();
  auto seal = store::read_plan_seal(*db);
  HERITAGE_TRY(seal);
  if (!seal->ok())
    return common::failure(path.string(), "analysis_plan_seal",
                           "the analysis plan does not match its seal (" + *seal->problem + "); `heritage study verify` checks the file");
  PlanDesign pd;
  for (const auto& [factor, levels] : design->between) pd.factors.emplace_back(factor, levels);
  if (design->within_factor) pd.factors.emplace_back(*design->within_factor, design->within_levels);
  auto plan = parse_analysis_plan(protocol.at("analysis_plan"), path.string() + " (protocol snapshot)", pd);
  HERITAGE_TRY(plan);
  StudyPlan out;
  out.plan = std::move(*plan);
  out.sha256 = *seal->plan_sha256;
  out.sealed = seal->sealed_sha256.has_value();
  return std::optional<StudyPlan>(std::move(out));
}

common::Result<PlanExclusions> plan_exclusions(const std::filesystem::path& path, const AnalysisPlan& plan) {
  auto db = store::open_study(path, /*read_only=*/true);
  HERITAGE_TRY(db);
  auto trials = store::completed_trial_quality(*db);
  HERITAGE_TRY(trials);
  PlanExclusions out;
  out.completed_trials = static_cast<int>(trials->size());
  for (const auto& rule : plan.exclusions) out.rules.push_back(count_rule(rule, *trials, out));
  for (const auto& t : *trials)
    if (!t.practice && (out.data.trials.count({t.code, t.task, t.trial_index}) || out.data.participants.count(t.code)))
      ++out.excluded_trials;
  return out;
}

common::Result<PlannedStudyAnalysis> analyse_with_plan(const std::filesystem::path& db, analysis::SsType type,
                                                       const std::optional<std::string>& dv) {
  PlannedStudyAnalysis out;
  std::error_code ec;
  if (!std::filesystem::exists(db, ec)) return common::failure(db.string(), "", "no such database");
  auto plan = read_study_plan(db);
  HERITAGE_TRY(plan);
  out.plan = std::move(*plan);
  if (out.plan) {
    auto exclusions = plan_exclusions(db, out.plan->plan);
    HERITAGE_TRY(exclusions);
    out.exclusions = std::move(*exclusions);
  }
  auto data = load_study_data(db, out.exclusions.data);
  HERITAGE_TRY(data);
  out.data = std::move(*data);
  if (out.data.rows.empty()) return out;
  auto analysis = analyse_study(out.data, type, dv);
  HERITAGE_TRY(analysis);
  out.analysis = std::move(*analysis);
  if (out.plan) {
    for (const auto& m : out.plan->plan.measures) {
      if (m.model == MeasureModel::anova || m.model == MeasureModel::art || (dv && m.measure != *dv)) continue;
      if (std::find(out.data.metrics.begin(), out.data.metrics.end(), m.measure) == out.data.metrics.end()) continue;
      auto fits = fit_measure_model(out.data, m.measure, m.model);
      HERITAGE_TRY(fits);
      for (auto& f : *fits) out.fits.push_back(std::move(f));
    }
    test_hypotheses(out, dv);
  }
  return out;
}

std::string label_of(const PlannedStudyAnalysis& a, const MeasureAnalysis& m) {
  if (!a.plan) return "";
  const PlannedMeasure* pm = a.plan->plan.find_measure(m.dv);
  return pm && pm->model == MeasureModel::anova ? kPlannedLabel : kExploratoryLabel;
}

std::string exploratory_label(const PlannedStudyAnalysis& a) { return a.plan ? kExploratoryLabel : ""; }

nlohmann::json plan_json(const PlannedStudyAnalysis& a) {
  if (!a.plan) return nullptr;
  nlohmann::json rules = nlohmann::json::array(), hypotheses = nlohmann::json::array();
  for (const auto& r : a.exclusions.rules)
    rules.push_back({{"rule", to_string(r.kind)},
                     {"description", r.description},
                     {"excluded_trials", r.trials},
                     {"excluded_participants", r.participants},
                     {"note", r.note.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.note)}});
  for (const auto& t : a.hypotheses) {
    const auto& h = t.hypothesis;
    hypotheses.push_back({{"id", h.id},
                          {"measure", h.measure},
                          {"effect", h.effect},
                          {"scope", t.scope},
                          {"model", t.model},
                          {"predicted", h.direction ? h.direction->lower + " < " + h.direction->higher : "two_sided"},
                          {"test", t.test ? nlohmann::json(*t.test) : nlohmann::json(nullptr)},
                          {"p", t.p ? analysis::to_json(*t.p) : nlohmann::json(nullptr)},
                          {"p_adjusted", t.p_adjusted ? analysis::json_number(*t.p_adjusted) : nlohmann::json(nullptr)},
                          {"observed", t.observed ? nlohmann::json(*t.observed) : nlohmann::json(nullptr)},
                          {"supported", t.supported ? nlohmann::json(*t.supported) : nlohmann::json(nullptr)},
                          {"not_tested", t.not_tested ? nlohmann::json(*t.not_tested) : nlohmann::json(nullptr)}});
  }
  return {{"sha256", a.plan->sha256},
          {"sealed", a.plan->sealed},
          {"alpha", a.plan->plan.alpha},
          {"correction", to_string(a.plan->plan.correction)},
          {"family_size", a.family_size},
          {"plan", to_json(a.plan->plan)},
          {"exclusions",
           {{"completed_trials", a.exclusions.completed_trials}, {"excluded_trials", a.exclusions.excluded_trials}, {"rules", rules}}},
          {"hypotheses", hypotheses}};
}

}  // namespace heritage::study
