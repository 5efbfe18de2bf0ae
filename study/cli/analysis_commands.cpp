// Registers the analysis subcommands (issue 3): anova (a CSV), analyze (a
// study database, the design its protocol declares), power (noncentral F)
// and check-summary (reported mean +- SD against reported p). Outputs are
// written only after the analysis succeeded, so bad input writes nothing.
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/anova.hpp"
#include "analysis/consistency.hpp"
#include "analysis/csv.hpp"
#include "analysis/dataset.hpp"
#include "analysis/measure_analysis.hpp"
#include "analysis/descriptives.hpp"
#include "analysis/power.hpp"
#include "analysis/r_script.hpp"
#include "analysis/report.hpp"
#include "analysis/svg_plot.hpp"
#include "common/output_file.hpp"
#include "study/cli/commands.hpp"
#include "study/cli/plan_report.hpp"
#include "study/dataset/planned_analysis.hpp"
#include "study/dataset/replication.hpp"
#include "study/dataset/study_analysis.hpp"
#include "study/dataset/study_dataset.hpp"
#include "study/dataset/study_models.hpp"
#include "study/store/provenance.hpp"
#include "study/store/study_store.hpp"

namespace heritage::cli {

namespace {

using namespace heritage::analysis;

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

common::Result<Format> format_of(const std::string& name) {
  if (auto f = parse_format(name)) return *f;
  return common::bad_input("--format", "", "unknown format '" + name + "' (text, json, csv, markdown, latex)");
}

common::Result<SsType> ss_type_of(int t) {
  if (t < 1 || t > 3) return common::bad_input("--ss-type", "", "must be 1, 2 or 3");
  return static_cast<SsType>(t);
}

// Writes text to a file; a failure to write is exit 1.
common::Status write_file(const std::string& path, const std::string& text) {
  return common::write_output_file(path, text, /*replace=*/true);
}

struct AnovaCommandOptions {
  std::string csv, dv, subject, between, within, observed, format = "text", input = "exact", svg, r_script;
  int ss_type = 3;
};

int run_anova_command(Context& ctx, const AnovaCommandOptions& o) {
  auto format = format_of(o.format);
  if (!format) return ctx.fail(format.error());
  auto type = ss_type_of(o.ss_type);
  if (!type) return ctx.fail(type.error());
  if (o.input != "exact" && o.input != "double")
    return ctx.fail(common::bad_input("--input", "", "must be exact or double"));
  DatasetSpec spec;
  spec.dv = o.dv;
  spec.subject = o.subject;
  spec.between = split_commas(o.between);
  spec.within = split_commas(o.within);
  spec.input = o.input == "exact" ? NumericInput::exact_decimal : NumericInput::plain_double;
  if (spec.between.empty() && spec.within.empty())
    return ctx.fail(common::bad_input("--between", "", "name a between factor (--between) or a within factor (--within)"));
  const AnovaOptions options{*type, split_commas(o.observed)};
  auto table = read_csv(o.csv);
  if (!table) return ctx.fail(table.error());
  auto data = dataset_from_csv(*table, spec);
  if (!data) return ctx.fail(data.error());
  auto result = analyse(*data, options);
  if (!result) return ctx.fail(result.error());
  std::ostringstream svg;
  if (!o.svg.empty()) {
    Descriptives d = result->descriptives;
    if (d.factors.size() != 2)
      return ctx.fail(common::bad_input("--svg", "", "an interaction plot needs two factors"));
    auto st = write_interaction_svg(svg, d, PlotSpec{"Interaction: " + d.factors[0] + " x " + d.factors[1], o.dv});
    if (!st) return ctx.fail(st.error());
  }
  std::ostringstream rs;
  if (!o.r_script.empty()) {
    RScriptSpec r;
    r.csv_path = o.csv;
    r.dv = o.dv;
    r.subject = o.subject;
    r.between = spec.between;
    r.within = spec.within;
    r.observed = options.observed;
    r.ss_type = *type;
    write_r_script(rs, r);
  }
  if (!o.svg.empty())
    if (auto st = write_file(o.svg, svg.str()); !st) return ctx.fail(st.error());
  if (!o.r_script.empty())
    if (auto st = write_file(o.r_script, rs.str()); !st) return ctx.fail(st.error());
  write_output(ctx.out, *result, *format);
  return 0;
}

struct AnalyzeOptions {
  std::string db, dv, format = "text", svg_dir, replication, r_script;
  int ss_type = 3;
  bool models = false;  // also the model each measure calls for (study/dataset/study_models.hpp)
};

common::Result<study::store::Provenance> read_analysis_provenance(const std::string& db) {
  auto opened = study::store::open_study(db, /*read_only=*/true);
  HERITAGE_TRY(opened);
  return study::store::read_provenance(*opened);
}

std::string fmt_num(double v, const char* f = "%.3g") { return number_text(v, f); }

void write_comparisons(std::ostream& os, const std::vector<study::OverrideComparison>& cs, Format format) {
  TextTable t;
  t.caption = "Comparisons declared by the protocol's condition overrides (rest of the arm vs the sub-arm)";
  t.header = {"dv", "task", "groups", "n", "mean", "SD", "Welch t", "df", "p", "Hedges g [95% CI]", "Brunner-Munzel W", "p (BM)"};
  t.numeric = {false, false, false, false, false, false, true, true, true, false, true, true};
  for (const auto& c : cs)
    t.rows.push_back({c.dv, c.scope, c.rest.name + " vs " + c.subset.name,
                      std::to_string(c.rest.summary.n) + " vs " + std::to_string(c.subset.summary.n),
                      fmt_num(c.rest.summary.mean) + " vs " + fmt_num(c.subset.summary.mean),
                      fmt_num(c.rest.summary.sd) + " vs " + fmt_num(c.subset.summary.sd), fmt_num(c.welch.t, "%.3f"),
                      fmt_num(c.welch.df, "%.1f"), c.welch.p.text(),
                      fmt_num(c.welch.effect.g, "%.2f") + " [" + fmt_num(c.welch.effect.ci_low, "%.2f") + ", " +
                          fmt_num(c.welch.effect.ci_high, "%.2f") + "]",
                      fmt_num(c.rank.statistic, "%.3f"), c.rank.p.text()});
  write_table(os, t, format);
}

void write_replication(std::ostream& os, const std::vector<study::ReplicationRow>& rows, Format format) {
  TextTable t;
  t.caption = "The seed's reported claims and the study (source: emergent = from the engine, device, motor and "
              "perception model; set:<parameter> = fixed by a response-model parameter, an assumption reproduced)";
  t.header = {"claim", "measure", "groups", "seed", "seed p", "study", "study test", "p", "holds", "source"};
  t.numeric = {false, false, false, false, false, false, false, true, false, false};
  for (const auto& r : rows)
    t.rows.push_back({r.claim.label, r.claim.measure + " (" + r.claim.task + ")", r.group_1 + " vs " + r.group_2,
                      fmt_num(r.claim.seed_1) + " vs " + fmt_num(r.claim.seed_2), r.claim.seed_p.empty() ? "-" : r.claim.seed_p,
                      fmt_num(r.simulated_1) + " vs " + fmt_num(r.simulated_2), r.test.empty() ? "n/a" : r.test, r.p.text(),
                      r.holds ? (*r.holds ? "yes" : "no") : "n/a", r.claim.source});
  write_table(os, t, format);
}

void write_measure(std::ostream& os, const study::MeasureAnalysis& m, Format format) {
  if (m.not_analysed) {
    os << m.dv << " (" << (m.scope == "all" ? "all tasks" : "task " + m.scope) << "): not analysed: " << *m.not_analysed
       << '\n';
    return;
  }
  if (m.scope != "all") os << m.dv << " in task " << m.scope << " (measured in this task only)\n";
  write_output(os, *m.output, format);
  if (m.tlx && format != Format::csv) {
    os << "\n" << m.dv << " on the seed's 0-10 scale (the stored 0-100 / 10):\n";
    write_descriptives(os, rescaled(m.output->descriptives, 0.1), format);
  }
}

// The planned/exploratory label and what an analysis is, for the text formats.
std::string what_of(const study::PlannedStudyAnalysis& a, const study::MeasureAnalysis& m) {
  std::string what = m.dv + (m.scope == "all" ? "" : " in task " + m.scope) + ", " +
                     (m.design.empty() ? std::string("ANOVA") : m.design + " ANOVA");
  if (a.plan)
    if (const auto* pm = a.plan->plan.find_measure(m.dv))
      what += std::string("; the plan: ") + (pm->primary ? "primary" : "secondary") + " measure, model " +
              std::string(study::to_string(pm->model));
  return what;
}

int run_analyze_command(Context& ctx, const AnalyzeOptions& o) {
  auto format = format_of(o.format);
  if (!format) return ctx.fail(format.error());
  auto type = ss_type_of(o.ss_type);
  if (!type) return ctx.fail(type.error());
  std::optional<std::vector<study::ReplicationClaim>> claims;
  if (!o.replication.empty()) {
    std::ifstream in(o.replication);
    if (!in) return ctx.fail(common::bad_input(o.replication, "", "cannot open the file"));
    const nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
    if (doc.is_discarded()) return ctx.fail(common::bad_input(o.replication, "", "not valid JSON"));
    auto c = study::read_claims(doc, o.replication);
    if (!c) return ctx.fail(c.error());
    claims = std::move(*c);
  }
  // The sealed plan (when the protocol has one): its exclusions, every
  // analysis labelled planned or exploratory, the hypotheses tested.
  auto planned = study::analyse_with_plan(o.db, *type, o.dv.empty() ? std::nullopt : std::optional<std::string>(o.dv));
  if (!planned) return ctx.fail(planned.error());
  if (planned->data.rows.empty())
    return ctx.fail(common::failure(o.db, "trial_metric",
                                    "the study has no completed trials with metrics yet: nothing to analyse"));
  auto provenance = read_analysis_provenance(o.db);
  if (!provenance) return ctx.fail(provenance.error());
  if (planned->data.corrected_values > 0)
    ctx.err << o.db << ": " << planned->data.corrected_values
            << " stored value(s) taken from corrections (heritage study correct); originals stay stored\n";
  if (planned->exclusions.excluded_trials > 0 || !planned->exclusions.data.participants.empty())
    ctx.err << o.db << ": the sealed plan's exclusion rules leave out " << planned->exclusions.excluded_trials << " counted trial(s) ("
            << planned->exclusions.data.participants.size() << " participant(s) whole)\n";
  const study::StudyAnalysis* result = &planned->analysis;
  const std::string exploratory = study::exploratory_label(*planned);
  std::vector<study::ReplicationRow> replication;
  if (claims) replication = study::replicate(planned->data, *claims);
  if (!o.r_script.empty() && !o.models)
    return ctx.fail(common::bad_input("--r-script", "", "writes the R script of the models: add --models"));
  auto fitted = o.models ? study::fit_study_models(planned->data, o.dv.empty() ? std::nullopt : std::optional<std::string>(o.dv))
                         : common::Result<std::vector<study::MeasureModelFit>>(std::vector<study::MeasureModelFit>{});
  if (!fitted) return ctx.fail(fitted.error());
  // The plan's own models first (planned), then those --models adds (exploratory; one the plan has is not fitted twice).
  std::vector<std::pair<const study::MeasureModelFit*, std::string>> models;  // fit, label
  for (const auto& f : planned->fits) models.emplace_back(&f, study::kPlannedLabel);
  for (const auto& f : *fitted) {
    const auto* pm = planned->plan ? planned->plan->plan.find_measure(f.dv) : nullptr;
    if (!(pm && pm->model == f.model)) models.emplace_back(&f, exploratory);
  }
  if (!o.r_script.empty()) {
    const std::string csv = std::filesystem::path(o.db).filename().replace_extension(".csv").string();
    std::vector<study::MeasureModelFit> all;
    for (const auto& [f, label] : models) all.push_back(*f);
    std::ostringstream script;
    script << "# Provenance of the data these models are fitted on (heritage analyze):\n";
    study::store::write_provenance_lines(script, *provenance, "# ");
    script << study::models_r_script(all, csv);
    if (auto w = write_file(o.r_script, script.str()); !w) return ctx.fail(w.error());
  }

  std::vector<std::pair<std::string, std::string>> svgs;  // path, text
  if (!o.svg_dir.empty())
    for (const auto& m : result->analyses) {
      if (!m.output || m.output->descriptives.factors.size() != 2) continue;
      const Descriptives d = m.tlx ? rescaled(m.output->descriptives, 0.1) : m.output->descriptives;
      std::ostringstream svg;
      const std::string y = m.tlx ? m.dv + " (0-10)" : m.unit.empty() ? m.dv : m.dv + " [" + m.unit + "]";
      auto st = write_interaction_svg(svg, d, PlotSpec{m.dv + ": " + d.factors[0] + " x " + d.factors[1], y});
      if (!st) return ctx.fail(st.error());
      svgs.emplace_back(o.svg_dir + "/" + m.dv + ".svg", svg.str());
    }
  for (const auto& [path, text] : svgs)
    if (auto w = write_file(path, text); !w) return ctx.fail(w.error());

  // Planned analyses first, then the exploratory ones (protocol order within each).
  std::vector<const study::MeasureAnalysis*> ordered;
  for (const auto& m : result->analyses)
    if (study::label_of(*planned, m) == study::kPlannedLabel) ordered.push_back(&m);
  for (const auto& m : result->analyses)
    if (study::label_of(*planned, m) != study::kPlannedLabel) ordered.push_back(&m);

  if (*format == Format::json) {
    nlohmann::json analyses = nlohmann::json::array(), comparisons = nlohmann::json::array();
    for (const auto* m : ordered) {
      analyses.push_back(study::to_json(*m));
      if (planned->plan) analyses.back()["label"] = study::label_of(*planned, *m);
    }
    for (const auto& c : result->comparisons) {
      comparisons.push_back(study::to_json(c));
      if (planned->plan) comparisons.back()["label"] = exploratory;
    }
    nlohmann::json j{{"db", o.db},
                     {"protocol_id", planned->data.design.protocol_id},
                     {"corrected_values", planned->data.corrected_values},
                     {"analysis_plan", study::plan_json(*planned)},
                     {"analyses", analyses},
                     {"comparisons", comparisons},
                     {"provenance", study::store::provenance_json(*provenance)}};
    if (o.models || !planned->fits.empty()) {
      j["models"] = nlohmann::json::array();
      for (const auto& [f, label] : models) {
        j["models"].push_back(study::to_json(*f));
        if (planned->plan) j["models"].back()["label"] = label;
      }
    }
    if (claims) {
      nlohmann::json rows = nlohmann::json::array();
      for (const auto& r : replication) {
        rows.push_back(study::to_json(r));
        if (planned->plan) rows.back()["label"] = exploratory;
      }
      j["replication"] = rows;
    }
    ctx.out << j.dump(2) << '\n';
    return 0;
  }
  if (planned->plan) {
    write_plan_summary(ctx.out, *planned, *format);
    ctx.out << '\n';
  }
  for (size_t i = 0; i < ordered.size(); ++i) {
    if (i) ctx.out << '\n';
    write_label(ctx.out, study::label_of(*planned, *ordered[i]), what_of(*planned, *ordered[i]), *format);
    write_measure(ctx.out, *ordered[i], *format);
    const std::string& dv = ordered[i]->dv;
    if (i + 1 == ordered.size() || ordered[i + 1]->dv != dv)  // after the measure's last ANOVA
      for (const auto& [f, label] : models)
        if (f->dv == dv && *format != Format::csv) {
          ctx.out << '\n';
          write_label(ctx.out, label, f->dv + (f->scope == "all" ? "" : " in task " + f->scope) + ", model " + study::to_string(f->model),
                      *format);
          study::write_measure_model(ctx.out, *f, *format);
        }
  }
  if (!result->comparisons.empty() && *format != Format::csv) {
    ctx.out << '\n';
    write_label(ctx.out, exploratory, "the comparisons the protocol's condition overrides declare", *format);
    write_comparisons(ctx.out, result->comparisons, *format);
  }
  if (claims && *format != Format::csv) {
    ctx.out << '\n';
    write_label(ctx.out, exploratory, "the replication of the seed's reported claims", *format);
    write_replication(ctx.out, replication, *format);
  }
  ctx.out << '\n';
  write_provenance_block(ctx.out, *provenance, *format);
  return 0;
}

struct PowerOptions {
  double f = 0.0, alpha = 0.05, target = 0.0, df = 1.0, rho = 0.5, epsilon = 1.0;
  long long n = 0;
  int groups = 2, measurements = 2;
  std::string design = "between", format = "text";
};

int run_power_command(Context& ctx, const PowerOptions& o) {
  auto format = format_of(o.format);
  if (!format) return ctx.fail(format.error());
  if (o.groups < 1) return ctx.fail(common::bad_input("--groups", "", "must be at least 1"));
  PowerDesign design;
  if (o.design == "between") {
    design = BetweenDesign{o.df, static_cast<size_t>(o.groups)};
  } else if (o.design == "within-between") {
    if (o.measurements < 1) return ctx.fail(common::bad_input("--measurements", "", "must be at least 2"));
    design = WithinBetweenDesign{static_cast<size_t>(o.groups), static_cast<size_t>(o.measurements), o.rho, o.epsilon};
  } else {
    return ctx.fail(common::bad_input("--design", "", "must be between or within-between"));
  }
  if ((o.n > 0) == (o.target > 0.0))
    return ctx.fail(common::bad_input("--n", "", "give exactly one of --n (to get power) or --power (to get N)"));
  auto r = o.n > 0 ? power_at(design, o.f, o.alpha, static_cast<size_t>(o.n)) : sample_size_for(design, o.f, o.alpha, o.target);
  if (!r) return ctx.fail(r.error());
  if (*format == Format::json) {
    ctx.out << nlohmann::json{{"design", o.design}, {"f", o.f}, {"alpha", o.alpha}, {"total_n", r->total_n},
                              {"power", r->power}, {"lambda", r->lambda}, {"df1", r->df1}, {"df2", r->df2},
                              {"critical_F", r->critical_F}}
                   .dump(2)
            << '\n';
    return 0;
  }
  TextTable t;
  t.caption = o.n > 0 ? "Power (noncentral F)" : "Sample size (noncentral F)";
  t.header = {"design", "f", "alpha", "total N", "power", "lambda", "df1", "df2", "critical F"};
  t.numeric = {false, true, true, true, true, true, true, true, true};
  auto g = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  t.rows.push_back({o.design, g(o.f), g(o.alpha), std::to_string(r->total_n), g(r->power), g(r->lambda), g(r->df1),
                    g(r->df2), g(r->critical_F)});
  write_table(ctx.out, t, *format);
  return 0;
}

int run_check_summary(Context& ctx, const std::string& file, const std::string& format_name, bool strict) {
  auto format = format_of(format_name);
  if (!format) return ctx.fail(format.error());
  std::ifstream in(file);
  if (!in) return ctx.fail(common::bad_input(file, "", "cannot open the file"));
  nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
  if (doc.is_discarded()) return ctx.fail(common::bad_input(file, "", "not valid JSON"));
  auto checks = check_summaries(doc, file);
  if (!checks) return ctx.fail(checks.error());
  size_t flagged = 0;
  for (const auto& c : *checks) flagged += c.consistent ? 0 : 1;
  if (*format == Format::json) {
    nlohmann::json arr = nlohmann::json::array();
    for (const auto& c : *checks) {
      nlohmann::json g = nlohmann::json::array();
      for (const auto& x : c.groups) g.push_back({{"name", x.name}, {"mean", x.mean}, {"sd", x.sd}, {"n", x.n}});
      arr.push_back({{"where", c.where}, {"groups", g}, {"test", c.test}, {"statistic", c.statistic}, {"df1", c.df1},
                     {"df2", c.df2}, {"p", c.p}, {"p_min", c.p_min}, {"p_max", c.p_max},
                     {"reported", !c.reported.empty()}, {"consistent", c.consistent}, {"verdict", c.verdict}});
    }
    ctx.out << nlohmann::json{{"file", file}, {"checks", arr}, {"flagged", flagged}}.dump(2) << '\n';
  } else {
    for (const auto& c : *checks) {
      ctx.out << c.where << ": ";
      for (size_t i = 0; i < c.groups.size(); ++i)
        ctx.out << (i ? " vs " : "") << c.groups[i].name << " " << c.groups[i].mean << " ± " << c.groups[i].sd
                << " (n=" << c.groups[i].n << ")";
      ctx.out << "\n  " << c.verdict << '\n';
    }
    ctx.out << flagged << " of " << checks->size() << " comparisons flagged\n";
  }
  if (strict && flagged > 0) ctx.exit_code = 1;
  return ctx.exit_code;
}

}  // namespace

void add_analysis_commands(CLI::App& app, Context& ctx) {
  auto anova_opts = std::make_shared<AnovaCommandOptions>();
  CLI::App* anova = app.add_subcommand(
      "anova", "ANOVA of a long-format CSV: any between factors crossed with any within factors (as afex::aov_ez)");
  anova->add_option("--csv", anova_opts->csv, "long-format CSV file (RFC 4180, header row; empty or NA = missing)")->required();
  anova->add_option("--dv", anova_opts->dv, "dependent-variable column")->required();
  anova->add_option("--subject", anova_opts->subject, "subject column")->required();
  anova->add_option("--between", anova_opts->between, "between-subjects factor column(s), comma-separated: A or A,B,...");
  anova->add_option("--within", anova_opts->within, "within-subjects factor column(s), comma-separated: W or W1,W2,...");
  anova->add_option("--ss-type,--type", anova_opts->ss_type,
                    "sums of squares type: 2 or 3 (default 3, as afex and SPSS); 1 = sequential");
  anova->add_option("--observed", anova_opts->observed,
                    "factor(s) measured rather than manipulated, comma-separated (afex `observed`, for ges)");
  anova->add_option("--format", anova_opts->format, "text, json, csv, markdown or latex");
  anova->add_option("--input", anova_opts->input, "exact (exact-decimal centring, default) or double");
  anova->add_option("--svg", anova_opts->svg, "also write an interaction plot (SVG) to this file");
  anova->add_option("--r-script", anova_opts->r_script, "also write an R (afex/car) script reproducing the analysis");
  anova->callback([&ctx, anova_opts] { run_anova_command(ctx, *anova_opts); });

  auto analyze_opts = std::make_shared<AnalyzeOptions>();
  CLI::App* analyze = app.add_subcommand("analyze", "analyse a study database with the design its protocol declares");
  analyze->add_option("--db", analyze_opts->db, "study database")->required();
  analyze->add_option("--dv", analyze_opts->dv, "measure to analyse, as the export names its column (default: every measure)");
  analyze->add_option("--format", analyze_opts->format, "text, json, csv, markdown or latex");
  analyze->add_option("--ss-type", analyze_opts->ss_type, "sums of squares type: 1, 2 or 3 (default 3)");
  analyze->add_option("--svg-dir", analyze_opts->svg_dir, "also write one interaction plot per mixed analysis into this folder");
  analyze->add_option("--replication", analyze_opts->replication,
                      "the seed's reported claims (protocols/reported/paper-replication.json): print them beside the study");
  analyze->add_flag("--models", analyze_opts->models,
                    "also fit the model each measure calls for on the trials (LMM on log time, binomial GLMM of "
                    "stitch errors, CLMM of the rating, Poisson GLMM of counts, else LMM)");
  analyze->add_option("--r-script", analyze_opts->r_script,
                      "with --models: write the same models as an R script (lme4, lmerTest, ordinal) on the long CSV export");
  analyze->callback([&ctx, analyze_opts] { run_analyze_command(ctx, *analyze_opts); });

  auto power_opts = std::make_shared<PowerOptions>();
  CLI::App* power = app.add_subcommand("power", "power or sample size of an F test (noncentral F, G*Power conventions)");
  power->add_option("--f", power_opts->f, "Cohen's effect size f")->required();
  power->add_option("--alpha", power_opts->alpha, "significance level (default 0.05)");
  power->add_option("--n", power_opts->n, "total sample size: report the power");
  power->add_option("--power", power_opts->target, "target power: report the smallest total N");
  power->add_option("--design", power_opts->design, "between (fixed effects, main effects and interactions) or within-between");
  power->add_option("--df", power_opts->df, "numerator df of the effect (between design)");
  power->add_option("--groups", power_opts->groups, "number of cells (between) or groups (within-between)");
  power->add_option("--measurements", power_opts->measurements, "levels of the within factor (within-between)");
  power->add_option("--rho", power_opts->rho, "correlation among repeated measures (within-between, default 0.5)");
  power->add_option("--epsilon", power_opts->epsilon, "nonsphericity correction (within-between, default 1)");
  power->add_option("--format", power_opts->format, "text or json");
  power->callback([&ctx, power_opts] { run_power_command(ctx, *power_opts); });

  auto summary_file = std::make_shared<std::string>();
  auto summary_format = std::make_shared<std::string>("text");
  auto strict = std::make_shared<bool>(false);
  CLI::App* check = app.add_subcommand("check-summary", "check reported p-values against reported mean ± SD and n");
  check->add_option("file", *summary_file, "JSON file of summaries (e.g. protocols/reported/paper-replication.json)")->required();
  check->add_option("--format", *summary_format, "text or json");
  check->add_flag("--strict", *strict, "exit 1 when a reported p is flagged");
  check->callback([&ctx, summary_file, summary_format, strict] { run_check_summary(ctx, *summary_file, *summary_format, *strict); });
}

}  // namespace heritage::cli
