#include "study/protocol/analysis_plan.hpp"

#include <algorithm>
#include <array>
#include <cstdio>

#include "common/json_reader.hpp"

namespace heritage::study {

using common::JsonObject;
using common::Result;
using common::Status;

namespace {

constexpr std::array<std::pair<MeasureModel, std::string_view>, 7> kModels{{
    {MeasureModel::anova, "anova"},
    {MeasureModel::lmm, "lmm"},
    {MeasureModel::lmm_log, "lmm_log"},
    {MeasureModel::glmm_binomial, "glmm_binomial"},
    {MeasureModel::glmm_poisson, "glmm_poisson"},
    {MeasureModel::clmm, "clmm"},
    {MeasureModel::art, "art"},
}};

constexpr std::array<std::pair<Correction, std::string_view>, 4> kCorrections{{
    {Correction::none, "none"}, {Correction::holm, "holm"}, {Correction::bonferroni, "bonferroni"}, {Correction::fdr, "fdr"}}};

constexpr std::array<std::pair<ExclusionKind, std::string_view>, 5> kRules{{
    {ExclusionKind::practice_trials, "practice_trials"},
    {ExclusionKind::servo_overruns, "servo_overruns"},
    {ExclusionKind::telemetry_dropped, "telemetry_dropped"},
    {ExclusionKind::device_lost, "device_lost"},
    {ExclusionKind::ended_by_experimenter, "ended_by_experimenter"},
}};

template <typename E, size_t N>
std::string_view name_of(const std::array<std::pair<E, std::string_view>, N>& table, E e) {
  for (const auto& [value, name] : table)
    if (value == e) return name;
  return "?";
}

template <typename E, size_t N>
std::vector<std::string> names_of(const std::array<std::pair<E, std::string_view>, N>& table) {
  std::vector<std::string> out;
  for (const auto& entry : table) out.emplace_back(entry.second);
  return out;
}

std::string percent_text(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", fraction * 100.0);
  return buf;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

template <typename T, typename R>
Status assign(T& out, R&& r) {
  if (!r.ok()) return r.error();
  out = static_cast<T>(*r);
  return {};
}

class PlanReader {
 public:
  PlanReader(std::string file, const PlanDesign& design) : file_(std::move(file)), design_(design) {}

  Result<AnalysisPlan> read(const nlohmann::json& value) {
    AnalysisPlan plan;
    JsonObject o(value, file_, "/analysis_plan");
    HERITAGE_TRY(o.expect_object());
    HERITAGE_TRY(assign(plan.alpha, o.number("alpha", 1e-6, 0.5, 0.05)));
    auto correction = o.enumeration("correction", names_of(kCorrections), std::string("holm"));
    HERITAGE_TRY(correction);
    for (const auto& [c, name] : kCorrections)
      if (name == *correction) plan.correction = c;
    HERITAGE_TRY(read_measures(o, "primary", true, 1, plan));
    HERITAGE_TRY(read_measures(o, "secondary", false, 0, plan));
    auto hyps = o.array("hypotheses", 1);
    HERITAGE_TRY(hyps);
    for (size_t i = 0; i < (*hyps)->size(); ++i) {
      JsonObject h = o.element("hypotheses", i);
      HERITAGE_TRY(h.expect_object());
      HERITAGE_TRY(read_hypothesis(h, plan));
    }
    if (o.has("exclusions")) {
      auto rules = o.array("exclusions", 0);
      HERITAGE_TRY(rules);
      for (size_t i = 0; i < (*rules)->size(); ++i) {
        JsonObject r = o.element("exclusions", i);
        HERITAGE_TRY(r.expect_object());
        HERITAGE_TRY(read_rule(r, plan));
      }
    }
    if (o.has("power")) {
      auto p = o.object("power");
      HERITAGE_TRY(p);
      PowerPlan power;
      HERITAGE_TRY(assign(power.effect_size_f, p->positive("effect_size_f", 5.0)));
      HERITAGE_TRY(assign(power.target_power, p->number("target_power", 0.5, 0.9999, 0.8)));
      HERITAGE_TRY(assign(power.correlation, p->number("correlation", -0.99, 0.99, 0.5)));
      HERITAGE_TRY(p->no_unknown_keys());
      plan.power = power;
    }
    HERITAGE_TRY(o.no_unknown_keys());
    return plan;
  }

 private:
  Status read_measures(JsonObject& o, const char* key, bool primary, size_t min_size, AnalysisPlan& plan) {
    if (!primary && !o.has(key)) return {};
    auto list = o.array(key, min_size);
    HERITAGE_TRY(list);
    for (size_t i = 0; i < (*list)->size(); ++i) {
      JsonObject m = o.element(key, i);
      HERITAGE_TRY(m.expect_object());
      PlannedMeasure pm;
      pm.primary = primary;
      HERITAGE_TRY(assign(pm.measure, m.string("measure")));
      if (pm.measure.empty() || pm.measure.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
        return m.error_at("measure", "'" + pm.measure + "' is not a measure name (a-z, 0-9 and '_', as the export names its column)");
      if (plan.find_measure(pm.measure))
        return m.error_at("measure", "measure '" + pm.measure + "' is planned twice");
      auto model = m.string("model");
      HERITAGE_TRY(model);
      const auto named = measure_model_named(*model);
      if (!named) return m.error_at("model", "unknown model \"" + *model + "\"; expected one of " + joined(measure_model_names()));
      pm.model = *named;
      HERITAGE_TRY(m.no_unknown_keys());
      plan.measures.push_back(std::move(pm));
    }
    return {};
  }

  const std::vector<std::string>* levels_of(const std::string& factor) const {
    for (const auto& [name, levels] : design_.factors)
      if (name == factor) return &levels;
    return nullptr;
  }

  Status read_hypothesis(JsonObject& h, AnalysisPlan& plan) {
    Hypothesis hy;
    HERITAGE_TRY(assign(hy.id, h.string("id")));
    for (const auto& other : plan.hypotheses)
      if (other.id == hy.id) return h.error_at("id", "hypothesis '" + hy.id + "' is defined twice");
    HERITAGE_TRY(assign(hy.text, h.string("text")));
    HERITAGE_TRY(assign(hy.measure, h.string("measure")));
    if (!plan.find_measure(hy.measure))
      return h.error_at("measure", "'" + hy.measure + "' is not a primary or secondary measure of the plan");
    HERITAGE_TRY(assign(hy.effect, h.string("effect")));
    // A term: factors of the design joined by ':' (each at most once).
    std::vector<std::string> parts;
    for (size_t start = 0;;) {
      const size_t colon = hy.effect.find(':', start);
      parts.push_back(hy.effect.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
    std::vector<std::string> known;
    for (const auto& f : design_.factors) known.push_back(f.first);
    for (const auto& part : parts) {
      if (!levels_of(part))
        return h.error_at("effect", "'" + part + "' is not a factor of the design (" + joined(known) + ")");
      if (std::count(parts.begin(), parts.end(), part) > 1) return h.error_at("effect", "names '" + part + "' twice");
    }
    auto direction = h.string("direction", std::string("two_sided"));
    HERITAGE_TRY(direction);
    if (*direction != "two_sided") {
      const bool less = direction->find(" < ") != std::string::npos;
      const size_t at = direction->find(less ? " < " : " > ");
      if (at == std::string::npos)
        return h.error_at("direction", "'" + *direction + "' is neither \"two_sided\" nor \"LEVEL < LEVEL\" / \"LEVEL > LEVEL\"");
      if (parts.size() != 1) return h.error_at("direction", "a direction needs a one-factor effect, not the interaction '" + hy.effect + "'");
      const std::string a = direction->substr(0, at), b = direction->substr(at + 3);
      const auto& levels = *levels_of(parts[0]);
      for (const auto& level : {a, b})
        if (std::find(levels.begin(), levels.end(), level) == levels.end())
          return h.error_at("direction", "'" + level + "' is not a level of '" + parts[0] + "' (" + joined(levels) + ")");
      if (a == b) return h.error_at("direction", "compares '" + a + "' with itself");
      hy.direction = less ? Direction{a, b} : Direction{b, a};
    }
    HERITAGE_TRY(h.no_unknown_keys());
    plan.hypotheses.push_back(std::move(hy));
    return {};
  }

  Status read_rule(JsonObject& r, AnalysisPlan& plan) {
    auto name = r.enumeration("rule", names_of(kRules));
    HERITAGE_TRY(name);
    ExclusionRule rule;
    for (const auto& [k, n] : kRules)
      if (n == *name) rule.kind = k;
    for (const auto& other : plan.exclusions)
      if (other.kind == rule.kind) return r.error_at("rule", "rule '" + *name + "' is given twice");
    if (rule.kind == ExclusionKind::servo_overruns) {
      if (r.has("max_per_trial")) HERITAGE_TRY(assign(rule.max_per_trial, r.integer("max_per_trial", 0, 1LL << 40)));
      if (r.has("max_per_session")) HERITAGE_TRY(assign(rule.max_per_session, r.integer("max_per_session", 0, 1LL << 40)));
      if (!rule.max_per_trial && !rule.max_per_session)
        return r.error_at("rule", "servo_overruns needs max_per_trial or max_per_session (or both)");
    } else if (rule.kind == ExclusionKind::telemetry_dropped) {
      HERITAGE_TRY(assign(rule.max_fraction, r.number("max_fraction", 0.0, 1.0)));
    }
    HERITAGE_TRY(r.no_unknown_keys());
    plan.exclusions.push_back(rule);
    return {};
  }

  std::string file_;
  const PlanDesign& design_;
};

}  // namespace

const char* to_string(MeasureModel m) { return name_of(kModels, m).data(); }
std::string_view to_string(Correction c) { return name_of(kCorrections, c); }
std::string_view to_string(ExclusionKind k) { return name_of(kRules, k); }

std::optional<MeasureModel> measure_model_named(std::string_view name) {
  for (const auto& [m, n] : kModels)
    if (n == name) return m;
  return std::nullopt;
}

const std::vector<std::string>& measure_model_names() {
  static const std::vector<std::string> names = names_of(kModels);
  return names;
}

std::string ExclusionRule::describe() const {
  switch (kind) {
    case ExclusionKind::practice_trials: return "practice trials are excluded from every analysis";
    case ExclusionKind::servo_overruns: {
      std::string s;
      if (max_per_trial)
        s = "a trial with more than " + std::to_string(*max_per_trial) + " haptic servo overruns is excluded";
      if (max_per_session)
        s += (s.empty() ? "" : "; ") + std::string("a participant whose session has more than ") +
             std::to_string(*max_per_session) + " servo overruns in its counted trials is excluded";
      return s + " (servo overruns: ticks whose interval exceeded 1.5 servo periods, the trial metric servo_overruns)";
    }
    case ExclusionKind::telemetry_dropped:
      return "a trial whose logger dropped more than " + percent_text(max_fraction) +
             " % of its telemetry samples is excluded";
    case ExclusionKind::device_lost: return "a trial during which the haptic device stopped answering (a device_lost event) is excluded";
    case ExclusionKind::ended_by_experimenter: return "a trial the experimenter ended by hand (metric ended_by_experimenter) is excluded";
  }
  return {};
}

const PlannedMeasure* AnalysisPlan::find_measure(const std::string& measure) const {
  for (const auto& m : measures)
    if (m.measure == measure) return &m;
  return nullptr;
}

Result<AnalysisPlan> parse_analysis_plan(const nlohmann::json& plan, const std::string& file, const PlanDesign& design) {
  return PlanReader(file, design).read(plan);
}

std::string plan_canonical_json(const nlohmann::json& plan) { return plan.dump(); }

nlohmann::json to_json(const AnalysisPlan& plan) {
  nlohmann::json measures = nlohmann::json::array(), hypotheses = nlohmann::json::array(), rules = nlohmann::json::array();
  for (const auto& m : plan.measures)
    measures.push_back({{"measure", m.measure}, {"model", to_string(m.model)}, {"role", m.primary ? "primary" : "secondary"}});
  for (const auto& h : plan.hypotheses)
    hypotheses.push_back({{"id", h.id},
                          {"text", h.text},
                          {"measure", h.measure},
                          {"effect", h.effect},
                          {"direction", h.direction ? h.direction->lower + " < " + h.direction->higher : "two_sided"}});
  for (const auto& r : plan.exclusions) rules.push_back({{"rule", to_string(r.kind)}, {"description", r.describe()}});
  nlohmann::json j{{"alpha", plan.alpha},
                   {"correction", to_string(plan.correction)},
                   {"measures", measures},
                   {"hypotheses", hypotheses},
                   {"exclusions", rules}};
  if (plan.power)
    j["power"] = {{"effect_size_f", plan.power->effect_size_f},
                  {"target_power", plan.power->target_power},
                  {"correlation", plan.power->correlation}};
  return j;
}

}  // namespace heritage::study
