#include "study/dataset/study_models.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "analysis/models/formula.hpp"
#include "analysis/models/glmm.hpp"
#include "analysis/models/glmm_report.hpp"
#include "analysis/models/lmm.hpp"
#include "analysis/models/lmm_report.hpp"
#include "analysis/models/lmm_tests.hpp"
#include "analysis/models/model_frame.hpp"
#include "analysis/models/ordinal.hpp"
#include "analysis/models/ordinal_frame.hpp"
#include "analysis/models/ordinal_lr.hpp"
#include "analysis/models/ordinal_report.hpp"
#include "analysis/r_script.hpp"

namespace heritage::study {

namespace {

namespace am = analysis::models;
using analysis::Format;
using analysis::r_string_literal;

// The stitch outcomes of embroidery trials come from these two metrics.
constexpr const char* kStitchErrorMetric = "error_rate_percent";
constexpr const char* kStitchedMetric = "stitched";
constexpr const char* kMissColumn = "miss";
constexpr const char* kParticipant = "participant";

// The observations of a measure: its trials, or for a questionnaire score
// (asked once per task) its per-task rows.
std::vector<const StudyRow*> observations_of(const StudyData& data, const std::string& dv) {
  std::vector<const StudyRow*> out;
  for (const auto& r : data.trials)
    if (r.metric == dv) out.push_back(&r);
  if (!out.empty()) return out;
  for (const auto& r : data.rows)
    if (r.metric == dv) out.push_back(&r);
  return out;
}

bool from_questionnaire(const StudyData& data, const std::string& dv) {
  return std::none_of(data.trials.begin(), data.trials.end(), [&](const StudyRow& r) { return r.metric == dv; });
}

bool has_stitch_counts(const StudyData& data, const std::string& task) {
  return std::any_of(data.trials.begin(), data.trials.end(),
                     [&](const StudyRow& r) { return r.metric == kStitchedMetric && r.task == task; });
}

// Where a measure is modelled: across every within level (the between factor
// crossed with the within factor) or in each task that has it.
struct Scope {
  std::string name = "all";
  std::optional<std::string> task;
  bool crossed = false;
};

// per_task: one scope per task even where the measure is taken in every
// within level (the binomial model: only some tasks have stitches).
std::vector<Scope> scopes_of(const StudyData& data, const std::vector<const StudyRow*>& obs, bool per_task) {
  std::set<std::string> study_levels, measure_levels, tasks;
  for (const auto& r : data.rows) study_levels.insert(r.within_level);
  for (const StudyRow* r : obs) {
    measure_levels.insert(r->within_level);
    tasks.insert(r->task);
  }
  if (!per_task && data.design.within && measure_levels.size() >= 2 && measure_levels == study_levels)
    return {Scope{"all", {}, true}};
  std::vector<Scope> out;
  for (const auto& task : data.design.tasks)
    if (tasks.erase(task.first)) out.push_back(Scope{task.first, task.first, false});
  for (const auto& t : tasks) out.push_back(Scope{t, t, false});
  return out;
}

// One model's data: a row per observation (per stitch for the binomial GLMM).
struct ModelRows {
  std::vector<std::string> participant, between, within;
  std::vector<double> y;
  void add(const StudyRow& r, double value) {
    participant.push_back(r.participant);
    between.push_back(r.between_level);
    within.push_back(r.within_level);
    y.push_back(value);
  }
};

// The stitches of the scope's trials, one row each, 1 for a stitch beyond
// the tolerance: errors = error_rate_percent x stitched / 100 per trial
// (the rate is errors / stitched), so the Bernoulli likelihood is the
// per-stitch one (the covariates are the trial's).
ModelRows stitch_rows(const StudyData& data, const std::vector<const StudyRow*>& rates) {
  std::map<std::tuple<std::string, std::string, int>, double> stitched;
  for (const auto& r : data.trials)
    if (r.metric == kStitchedMetric) stitched[{r.participant, r.task, r.trial_index}] = r.value;
  ModelRows rows;
  for (const StudyRow* r : rates) {
    const auto it = stitched.find({r->participant, r->task, r->trial_index});
    if (it == stitched.end() || !std::isfinite(r->value)) continue;
    const auto n = static_cast<long>(std::lround(it->second));
    const auto errors = std::lround(r->value * static_cast<double>(n) / 100.0);
    for (long k = 0; k < n; ++k) rows.add(*r, k < errors ? 1.0 : 0.0);
  }
  return rows;
}

// A factor column with the given levels first, in that order (the protocol's),
// then any other present level, sorted.
am::DataColumn factor_column(const std::string& name, const std::vector<std::string>& values,
                             const std::vector<std::string>& declared) {
  am::DataColumn c;
  c.name = name;
  c.is_factor = true;
  const std::set<std::string> present(values.begin(), values.end());
  for (const auto& l : declared)
    if (present.count(l)) c.levels.push_back(l);
  for (const auto& l : present)
    if (std::find(c.levels.begin(), c.levels.end(), l) == c.levels.end()) c.levels.push_back(l);
  for (const auto& v : values)
    c.codes.push_back(static_cast<std::int32_t>(std::find(c.levels.begin(), c.levels.end(), v) - c.levels.begin()));
  return c;
}

// Every participant has at least two observations in every within level: a
// random slope for the within factor is then told apart from the residual.
bool supports_within_slope(const ModelRows& rows) {
  std::map<std::pair<std::string, std::string>, int> count;
  std::set<std::string> levels;
  for (size_t i = 0; i < rows.y.size(); ++i) {
    ++count[{rows.participant[i], rows.within[i]}];
    levels.insert(rows.within[i]);
  }
  const std::set<std::string> people(rows.participant.begin(), rows.participant.end());
  for (const auto& p : people)
    for (const auto& l : levels) {
      const auto it = count.find({p, l});
      if (it == count.end() || it->second < 2) return false;
    }
  return true;
}

// Why these rows cannot be modelled, or nullopt.
std::optional<std::string> unfittable(const ModelRows& rows, const StudyDesign& design, MeasureModel model) {
  if (rows.y.empty()) return "no values";
  const std::set<std::string> arms(rows.between.begin(), rows.between.end());
  if (arms.size() < 2)
    return "one level: only " + design.between + " = " + *arms.begin() + " has data, so there is no between comparison";
  const auto [lo, hi] = std::minmax_element(rows.y.begin(), rows.y.end());
  if (*lo == *hi) {
    if (model == MeasureModel::glmm_binomial)
      return std::string("no variance: ") + (*hi > 0 ? "every stitch missed" : "no stitch missed the tolerance");
    return "no variance: every value is " + analysis::number_text(*hi, "%g");
  }
  const std::set<std::string> people(rows.participant.begin(), rows.participant.end());
  if (people.size() >= rows.y.size())
    return "one observation per participant (" + std::to_string(people.size()) +
           "): the random intercept (1 | participant) cannot be told from the residual (lme4 refuses such a model); "
           "the ANOVA is the analysis of this measure";
  if (model == MeasureModel::lmm_log && *lo <= 0)
    return "a value <= 0 (" + analysis::number_text(*lo, "%g") + "): no log scale";
  return std::nullopt;
}

std::string response_text(MeasureModel model, const std::string& dv) {
  if (model == MeasureModel::lmm_log) return "log(" + dv + ")";
  if (model == MeasureModel::glmm_binomial) return kMissColumn;
  return dv;
}

// The R statements that make `d` from `study` (the long export) for this fit.
std::vector<std::string> r_data_steps(const StudyData& data, const std::string& dv, const Scope& scope,
                                      MeasureModel model, const nlohmann::json& levels) {
  std::vector<std::string> steps{"d <- study"};
  if (scope.task) steps.push_back("d <- d[d$task == " + r_string_literal(*scope.task) + ", ]");
  if (from_questionnaire(data, dv))
    steps.push_back("d <- d[!duplicated(d[c(\"participant\", \"task\")]), ]  # one rating per participant and task");
  if (model == MeasureModel::glmm_binomial) {
    steps.push_back("d <- d[!is.na(d$stitched) & !is.na(d$error_rate_percent), ]");
    steps.push_back("d$errors <- round(d$error_rate_percent * d$stitched / 100)");
    steps.push_back("s <- d$stitched");
    steps.push_back("d <- d[rep(seq_len(nrow(d)), s), ]  # one row per stitch");
    steps.push_back("d$miss <- as.integer(sequence(s) <= d$errors)");
  }
  steps.push_back("d$participant <- factor(d$participant)");
  for (const auto& [factor, lv] : levels.items()) {
    std::string c;
    for (const auto& l : lv) c += (c.empty() ? "" : ", ") + r_string_literal(l.get<std::string>());
    const std::string col = "d[[" + r_string_literal(factor) + "]]";
    steps.push_back(col + " <- factor(" + col + ", levels = c(" + c + "))");
  }
  return steps;
}

std::string rendered(const std::function<void(std::ostream&)>& write) {
  std::ostringstream os;
  write(os);
  return os.str();
}

// Fits one scope; a fit that fails sets not_fitted.
MeasureModelFit fit_scope(const StudyData& data, const std::string& dv, MeasureModel model, const Scope& scope,
                          const std::vector<const StudyRow*>& obs) {
  MeasureModelFit out;
  out.dv = dv;
  out.scope = scope.name;
  out.model = model;
  std::vector<const StudyRow*> in_scope;
  for (const StudyRow* r : obs)
    if (!scope.task || r->task == *scope.task) in_scope.push_back(r);
  const StudyDesign& design = data.design;
  const std::string within = design.within.value_or("");
  std::string fixed = design.between + (scope.crossed ? " * " + within : "");
  // The formula before the data: a model that cannot be fitted still names it.
  out.formula = response_text(model, dv) + " ~ " + fixed + " + (1 | participant)";
  if (model == MeasureModel::glmm_binomial && scope.task && !has_stitch_counts(data, *scope.task)) {
    out.not_fitted = "task " + *scope.task + " has no stitch counts (" + kStitchedMetric + "): its " + dv +
                     " is not a share of stitch outcomes, so there is no binomial model";
    return out;
  }
  ModelRows rows;
  if (model == MeasureModel::glmm_binomial) {
    rows = stitch_rows(data, in_scope);
  } else {
    for (const StudyRow* r : in_scope) rows.add(*r, r->value);
  }
  if (auto why = unfittable(rows, design, model)) {
    out.not_fitted = std::move(why);
    return out;
  }
  const bool slope = scope.crossed && model != MeasureModel::clmm && model != MeasureModel::glmm_binomial &&
                     supports_within_slope(rows);
  out.formula = response_text(model, dv) + " ~ " + fixed + " + (" + (slope ? "1 + " + within : std::string("1")) +
                " | participant)";
  auto formula = am::parse_formula(out.formula);
  if (!formula) {
    out.not_fitted = formula.error().message();
    return out;
  }
  am::DataFrame frame_data;
  frame_data.source = data.db_file;
  frame_data.rows = rows.y.size();
  frame_data.lines.assign(rows.y.size(), 0);
  std::vector<std::string> people(rows.participant);
  std::sort(people.begin(), people.end());
  frame_data.columns.push_back(factor_column(kParticipant, rows.participant, people));
  frame_data.columns.push_back(factor_column(design.between, rows.between, design.between_levels));
  nlohmann::json levels = nlohmann::json::object();
  levels[design.between] = frame_data.columns.back().levels;
  if (scope.crossed) {
    frame_data.columns.push_back(factor_column(within, rows.within, design.within_levels));
    levels[within] = frame_data.columns.back().levels;
  }
  am::DataColumn y;
  y.name = formula->response;
  y.values = rows.y;
  frame_data.columns.push_back(std::move(y));
  out.formula = formula->lme4_text();

  nlohmann::json fit_json;
  const std::vector<std::string> steps = r_data_steps(data, dv, scope, model, levels);
  if (model == MeasureModel::clmm) {
    auto od = am::ordinal_data(*formula, frame_data);
    auto fit = od ? am::fit_clmm(*od, am::Link::logit) : common::Result<am::OrdinalFit>(od.error());
    if (!fit) {
      out.not_fitted = fit.error().message();
      return out;
    }
    fit_json = am::to_json(*fit);
    // Each term's test: the likelihood ratio of the model with and without it
    // (a coefficient's Wald z is a simple effect where the factors are crossed).
    auto lr = am::ordinal_lr_tests(*formula, frame_data, am::Link::logit);
    if (lr) {
      fit_json["lr_tests"] = nlohmann::json::array();
      for (const auto& t : *lr) fit_json["lr_tests"].push_back(am::to_json(t));
    } else {
      fit_json["lr_tests_not_computed"] = lr.error().message();
    }
    for (const auto f : {Format::text, Format::markdown, Format::latex})
      out.rendered[f] = rendered([&](std::ostream& os) {
        am::write_ordinal(os, *fit, f);
        if (lr && !lr->empty()) {
          os << '\n';
          am::write_ordinal_lr_tests(os, *lr, f);
        }
      });
    std::string r = "# The same model in R (ordinal::clmm)\nlibrary(ordinal)\n";
    for (const auto& s : steps) r += s + "\n";
    r += "d[[" + r_string_literal(dv) + "]] <- factor(d[[" + r_string_literal(dv) + "]], ordered = TRUE)\n";
    // At its default gradient tolerance (1e-4) clmm's nlminb can stop on a
    // flat likelihood well short of the optimum Heritage's BOBYQA reaches
    // (1e-2 in log likelihood on simulated studies); at 1e-10 it gets there.
    const std::string control = "control = ordinal::clmm.control(gradTol = 1e-10)";
    if (lr)
      for (const auto& t : *lr)
        r += am::ordinal_lr_r_call(*formula, t, am::Link::logit, control) + "lr_tests[[" +
             r_string_literal(dv + " " + scope.name + " " + t.term) + "]] <- lr\n";
    r += "m <- " + am::ordinal_r_call(*formula, am::Link::logit, control) + "\nprint(summary(m))\n";
    out.r_call = std::move(r);
  } else {
    auto frame = am::build_model_frame(*formula, frame_data);
    if (!frame) {
      out.not_fitted = frame.error().message();
      return out;
    }
    if (model == MeasureModel::lmm || model == MeasureModel::lmm_log) {
      auto fit = am::fit_lmm(*frame);
      auto tests = fit ? am::test_lmm(*fit, *frame, frame_data, am::DfMethod::satterthwaite)
                       : common::Result<am::LmmTests>(fit.error());
      if (!tests) {
        out.not_fitted = tests.error().message();
        return out;
      }
      fit_json = am::lmm_json(*fit, *tests, out.formula);
      fit_json["link"] = "identity";
      if (model == MeasureModel::lmm_log) fit_json["transform"] = "log";
      for (const auto f : {Format::text, Format::markdown, Format::latex})
        out.rendered[f] = rendered([&](std::ostream& os) { am::write_lmm(os, *fit, *tests, out.formula, f); });
      out.r_call = am::lmm_r_script({"", out.formula, {}, true, am::DfMethod::satterthwaite}, steps);
    } else {
      const am::Family family = model == MeasureModel::glmm_binomial ? am::Family::binomial : am::Family::poisson;
      auto fit = am::fit_glmm(*frame, family);
      if (!fit) {
        out.not_fitted = fit.error().message();
        return out;
      }
      fit_json = am::glmm_json(*fit, out.formula);
      if (model == MeasureModel::glmm_binomial)
        fit_json["observations"] = "one row per stitch: miss = 1 beyond the tolerance (error_rate_percent x stitched / 100 per trial)";
      for (const auto f : {Format::text, Format::markdown, Format::latex})
        out.rendered[f] = rendered([&](std::ostream& os) { am::write_glmm(os, *fit, out.formula, f); });
      out.r_call = am::glmm_r_script({"", out.formula, {}, family, 1}, steps);
    }
  }
  fit_json["levels"] = levels;
  nlohmann::json reference = nlohmann::json::object();
  for (const auto& [factor, lv] : levels.items()) reference[factor] = lv.front();
  fit_json["reference_levels"] = reference;
  out.json = std::move(fit_json);
  return out;
}

std::string unit_of(const std::vector<const StudyRow*>& obs) { return obs.empty() ? "" : obs.front()->unit; }

bool whole_counts(const std::vector<const StudyRow*>& obs) {
  return !obs.empty() && std::all_of(obs.begin(), obs.end(), [](const StudyRow* r) {
    return r->value >= 0 && std::floor(r->value) == r->value;
  });
}

}  // namespace


MeasureModel default_model_for(const StudyData& data, const std::string& dv) {
  if (dv == "realism") return MeasureModel::clmm;
  const auto obs = observations_of(data, dv);
  const std::string unit = unit_of(obs);
  if (unit == "s") return MeasureModel::lmm_log;
  if (dv == kStitchErrorMetric &&
      std::any_of(data.trials.begin(), data.trials.end(), [](const StudyRow& r) { return r.metric == kStitchedMetric; }))
    return MeasureModel::glmm_binomial;
  if (unit == "1" && whole_counts(obs)) return MeasureModel::glmm_poisson;
  return MeasureModel::lmm;
}

common::Result<std::vector<MeasureModelFit>> fit_measure_model(const StudyData& data, const std::string& dv,
                                                               MeasureModel model) {
  if (std::find(data.metrics.begin(), data.metrics.end(), dv) == data.metrics.end()) {
    std::string known;
    for (const auto& m : data.metrics) known += (known.empty() ? "" : ", ") + m;
    return common::bad_input(data.db_file, "--dv", "no measure named '" + dv + "' (the database has: " + known + ")");
  }
  if (model == MeasureModel::anova || model == MeasureModel::art)
    return common::bad_input(data.db_file, "model",
                             std::string(to_string(model)) + " is an ANOVA of participant means (heritage analyze / "
                                                             "heritage art), not a trial-level model");
  const auto obs = observations_of(data, dv);
  std::vector<MeasureModelFit> out;
  for (const Scope& scope : scopes_of(data, obs, model == MeasureModel::glmm_binomial))
    out.push_back(fit_scope(data, dv, model, scope, obs));
  return out;
}

common::Result<std::vector<MeasureModelFit>> fit_study_models(const StudyData& data, const std::optional<std::string>& dv) {
  std::vector<MeasureModelFit> out;
  for (const auto& measure : data.metrics) {
    if (dv && measure != *dv) continue;
    auto fits = fit_measure_model(data, measure, default_model_for(data, measure));
    HERITAGE_TRY(fits);
    for (auto& f : *fits) out.push_back(std::move(f));
  }
  if (dv && out.empty()) return fit_measure_model(data, *dv, MeasureModel::lmm);  // the unknown-measure error
  return out;
}

nlohmann::json to_json(const MeasureModelFit& fit) {
  nlohmann::json j = fit.json.is_object() ? fit.json : nlohmann::json::object();
  if (j.contains("model")) j["fit"] = j["model"];  // lmm, glmm or clmm, as the model writers name it
  j["dv"] = fit.dv;
  j["scope"] = fit.scope;
  j["model"] = to_string(fit.model);
  j["formula"] = fit.formula;
  j["fitted"] = !fit.not_fitted.has_value();
  if (fit.not_fitted) j["not_fitted"] = *fit.not_fitted;
  return j;
}

void write_measure_model(std::ostream& os, const MeasureModelFit& fit, Format format) {
  const std::string where = fit.scope == "all" ? "all tasks" : "task " + fit.scope;
  const std::string head = "Model for " + fit.dv + " (" + where + "): " + to_string(fit.model) + ", " + fit.formula;
  if (fit.not_fitted) {
    os << (format == Format::latex ? "% " : "") << head << ": not fitted: " << *fit.not_fitted << '\n';
    return;
  }
  const auto it = fit.rendered.find(format);
  if (it == fit.rendered.end()) return;
  os << (format == Format::latex ? "% " : format == Format::markdown ? "**" : "") << head
     << (format == Format::markdown ? "**" : "") << "\n\n"
     << it->second;
}

std::string models_r_script(const std::vector<MeasureModelFit>& fits, const std::string& csv) {
  std::ostringstream os;
  os << "# The models of heritage analyze --models, in R (lme4, lmerTest, ordinal), on the\n"
     << "# long CSV of the study (heritage study export --db DB --format csv --out " << csv
     << " --provenance P.json).\n"
     << "# Usage: Rscript THIS_FILE [CSV]\n"
     << "args <- commandArgs(trailingOnly = TRUE)\n"
     << "study <- read.csv(if (length(args) > 0) args[1] else " << r_string_literal(csv) << ")\n"
     << "fits <- list()  # every model, by \"dv scope\"\n"
     << "lr_tests <- list()  # the likelihood-ratio tests of the CLMMs' terms, by \"dv scope term\"\n";
  for (const auto& f : fits) {
    os << "\n# " << f.dv << " (" << (f.scope == "all" ? "all tasks" : "task " + f.scope) << "): " << to_string(f.model);
    if (f.not_fitted) {
      os << ": not fitted in Heritage (" << *f.not_fitted << ")\n";
      continue;
    }
    const std::string key = f.dv + " " + f.scope;
    os << "\ncat(\"\\n==== \", " << r_string_literal(key) << ", \" " << to_string(f.model) << "\\n\", sep = \"\")\n"
       << f.r_call << "fits[[" << r_string_literal(key) << "]] <- m\n";
  }
  return os.str();
}

}  // namespace heritage::study
