// Registers `heritage study preregistration --db D --out FILE.md` (issue 17
// item 4): the preregistration document of a study, in Markdown, fit to
// upload to OSF as it is. Everything in it comes from the database: the
// protocol snapshot (title, hypotheses and the rest of the analysis plan,
// design, tasks, allocation method), the seals (the protocol's and the
// plan's SHA-256, the sealed allocation sequence's hash), the sample size
// with its power justification (analysis/power.hpp, as `heritage power`
// computes it, for the effect size the plan assumes) and the provenance.
// Written as study export writes: checked first, then a temporary file
// renamed into place, an existing file only with --force, and an audit row
// (action "export", so `study verify --export FILE.md` recognises it).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "analysis/power.hpp"
#include "common/clock.hpp"
#include "common/output_file.hpp"
#include "study/cli/commands.hpp"
#include "study/protocol/analysis_plan.hpp"
#include "study/session/trial_metrics.hpp"
#include "study/store/allocation_slots.hpp"
#include "study/store/audit.hpp"
#include "study/store/protocol_snapshot.hpp"
#include "study/store/provenance.hpp"
#include "study/store/study_store.hpp"

namespace heritage::cli {

namespace {

struct PreregistrationArgs {
  std::string db;
  std::string out;
  bool force = false;
};

std::string list_of(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : sep) + i;
  return out;
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

bool is_embroidery(const study::Task& t) { return t.stitch_count || t.stitch_spacing_m || t.error_tolerance_m; }

// The unit of a measure and the tasks that measure it.
struct MeasureFacts {
  std::string unit = "?";
  std::vector<std::string> tasks;
};
MeasureFacts facts_of(const study::Protocol& p, const std::string& measure) {
  MeasureFacts f;
  if (measure.rfind("tlx_", 0) == 0 || measure == "realism") {
    f.unit = measure == "realism" ? "rating 1-7 (7-point Likert)" : "score 0-100 (NASA-TLX)";
    for (const auto& t : p.tasks) f.tasks.push_back(t.id);
    return f;
  }
  for (const auto& t : p.tasks) {
    const auto specs = is_embroidery(t) ? std::vector<study::MetricSpec>(study::kEmbroideryMetrics.begin(), study::kEmbroideryMetrics.end())
                                        : std::vector<study::MetricSpec>(study::kGlazingMetrics.begin(), study::kGlazingMetrics.end());
    for (const auto& s : specs)
      if (s.name == measure) {
        f.unit = std::string(s.unit);
        f.tasks.push_back(t.id);
      }
  }
  return f;
}

// The model's R call on the trial- or participant-level data frame `d`.
std::string r_formula(const study::Protocol& p, const std::string& measure, study::MeasureModel model, bool all_levels) {
  const std::string between = p.between.empty() ? "1" : p.between[0].name;
  const bool within = all_levels && !p.within.empty();
  const std::string fixed = within ? between + " * " + p.within[0].name : between;
  const std::string re = " + (1 | participant)";
  switch (model) {
    case study::MeasureModel::anova:
      return "afex::aov_ez(id = \"participant\", dv = \"" + measure + "\", data = d, between = \"" + between + "\"" +
             (within ? ", within = \"" + p.within[0].name + "\"" : "") + ", type = 3)";
    case study::MeasureModel::lmm: return "lmerTest::lmer(" + measure + " ~ " + fixed + re + ", data = d)";
    case study::MeasureModel::lmm_log: return "lmerTest::lmer(log(" + measure + ") ~ " + fixed + re + ", data = d)";
    case study::MeasureModel::glmm_binomial:
      return "lme4::glmer(cbind(errors, trials - errors) ~ " + fixed + re + ", family = binomial, data = d)  # " + measure +
             " as errors out of trials";
    case study::MeasureModel::glmm_poisson: return "lme4::glmer(" + measure + " ~ " + fixed + re + ", family = poisson, data = d)";
    case study::MeasureModel::clmm:
      return "ordinal::clmm(factor(" + measure + ", ordered = TRUE) ~ " + fixed + re + ", link = \"logit\", data = d)";
    case study::MeasureModel::art: return "ARTool::art(" + measure + " ~ " + fixed + " + (1 | participant), data = d)";
  }
  return "";
}

std::string document(const study::Protocol& p, const study::AnalysisPlan& plan, const std::string& plan_sha,
                     const study::store::PlanSeal& seal, const std::string& sequence_sha, const std::map<std::string, int>& strata,
                     const study::store::Provenance& prov) {
  std::ostringstream d;
  d << "# Preregistration: " << p.title << "\n\n";
  d << "Study `" << p.id << "`. Written by `heritage study preregistration` from the sealed study database; every "
       "section below is read from the protocol snapshot and the analysis plan that `heritage study init` sealed.\n\n";
  if (!p.description.empty()) d << p.description << "\n\n";

  d << "## 1. Hypotheses\n\n";
  for (const auto& h : plan.hypotheses)
    d << "- **" << h.id << "**: " << h.text << " (measure `" << h.measure << "`, effect `" << h.effect << "`, predicted: "
      << (h.direction ? h.direction->lower + " < " + h.direction->higher : std::string("two-sided, no direction")) << ")\n";

  d << "\n## 2. Design\n\n";
  for (const auto& f : p.between) {
    std::vector<std::string> ratio;
    for (int r : f.ratio) ratio.push_back(std::to_string(r));
    d << "- Between-subjects factor `" << f.name << "`: " << list_of(f.levels) << " (allocation ratio " << list_of(ratio, ":") << ")\n";
  }
  for (const auto& f : p.within)
    d << "- Within-subjects factor `" << f.name << "`: " << list_of(f.levels) << " (order: "
      << (f.order == study::OrderScheme::fixed ? "fixed" : f.order == study::OrderScheme::counterbalanced ? "counterbalanced" : "Latin square")
      << ")\n";
  for (const auto& m : p.modalities)
    d << "- Modality `" << m.level << "`: input " << m.input << ", display " << m.display << ", force feedback "
      << (m.haptics ? "on" : "off") << "\n";
  d << "\nTasks, in protocol order:\n\n| task | within level | counted trials | practice trial | time limit [s] |\n|---|---|---|---|---|\n";
  for (const auto& t : p.tasks)
    d << "| " << t.id << " | " << t.within_level << " | " << t.trials << " | " << (t.practice_trial ? "yes" : "no") << " | "
      << num(t.time_limit_s) << " |\n";
  for (const auto& o : p.overrides) {
    std::vector<std::string> where;
    for (const auto& [f, l] : o.where) where.push_back(f + " = " + l);
    d << "\nCondition override `" << o.name << "`: a random subset of n = " << o.n << " of the arm " << list_of(where)
      << " sees shader " << (o.shader ? std::string(engine::to_string(*o.shader)) : std::string("-")) << " in task(s) "
      << list_of(o.tasks) << ".\n";
  }

  d << "\n## 3. Allocation and its seal\n\n";
  std::vector<std::string> vars;
  if (p.stratification.by_gender) vars.push_back("gender");
  if (!p.stratification.age_bands.empty()) vars.push_back("age band");
  std::vector<std::string> blocks;
  for (int b : p.stratification.block_sizes) blocks.push_back(std::to_string(b));
  int slots = 0;
  std::vector<std::string> per;
  for (const auto& [s, n] : strata) {
    slots += n;
    per.push_back(s + " " + std::to_string(n));
  }
  d << "- Method: stratified permuted blocks, block sizes drawn at random from {" << list_of(blocks) << "}, strata by "
    << (vars.empty() ? std::string("none (one stratum)") : list_of(vars)) << "\n";
  for (const auto& b : p.stratification.age_bands)
    d << "  - age band " << b.name << ": " << b.min_years << "-" << b.max_years << " years\n";
  d << "- The whole sequence was generated at `study init` from seed " << p.seed << " and sealed: " << slots << " slots ("
    << list_of(per) << "); a slot is revealed only when a participant is enrolled\n";
  d << "- Sealed sequence SHA-256: `" << sequence_sha << "` (of every slot's sealed columns in slot order; it does not change "
       "as slots are revealed)\n";

  d << "\n## 4. Measures\n\n| measure | role | unit | measured in | model |\n|---|---|---|---|---|\n";
  for (const auto& m : plan.measures) {
    const auto f = facts_of(p, m.measure);
    d << "| `" << m.measure << "` | " << (m.primary ? "primary" : "secondary") << " | " << f.unit << " | "
      << (f.tasks.empty() ? std::string("-") : list_of(f.tasks)) << " | " << study::to_string(m.model) << " |\n";
  }

  d << "\n## 5. Analysis plan\n\n";
  d << "- Significance level alpha = " << num(plan.alpha) << "; multiple-comparison correction: "
    << (plan.correction == study::Correction::fdr ? std::string("Benjamini-Hochberg (false discovery rate)")
                                                  : std::string(study::to_string(plan.correction)))
    << ", over the family of the " << plan.hypotheses.size() << " hypothesis tests (one per hypothesis and task scope)\n";
  d << "- Tests are two-sided; a directional hypothesis is supported when its adjusted p < alpha and the marginal means are "
       "in the predicted order\n";
  d << "- A measure taken in every level of the within factor is analysed with the between factor crossed with the "
       "within factor; a measure taken in one task only, with the between factor within that task\n";
  d << "- Models, in R (data frame `d`: one row per participant and cell for `anova`, per trial for the mixed models):\n\n";
  for (const auto& m : plan.measures) {
    const auto f = facts_of(p, m.measure);
    d << "  - `" << m.measure << "`: `" << r_formula(p, m.measure, m.model, f.tasks.size() == p.tasks.size()) << "`\n";
  }
  d << "- Each hypothesis is the test of its effect's term in its measure's model: the F test (`anova`, `art`: "
       "`anova()` of the aligned rank transform, `lmm`, `lmm_log`: Satterthwaite df); for `clmm` the likelihood-ratio "
       "test `anova(m0, m1)` of the model of every term that does not contain the effect, with (`m1`) and without "
       "(`m0`) it, both fitted by maximum likelihood on the same rows; for the GLMMs the Wald z of the effect's "
       "coefficient\n";
  d << "- Analyses not listed here are exploratory and are labelled `exploratory (not in the sealed plan)` in every "
       "output of `heritage analyze`\n";

  d << "\n## 6. Exclusion rules\n\n";
  if (plan.exclusions.empty()) d << "- none: every completed trial is analysed\n";
  for (const auto& r : plan.exclusions) d << "- `" << study::to_string(r.kind) << "`: " << r.describe() << "\n";
  d << "- Only completed trials enter the analyses (interrupted and aborted attempts are kept in the database, not analysed)\n";

  d << "\n## 7. Sample size and power\n\n";
  d << "- Planned sample size: N = " << p.target_n << "\n";
  if (plan.power) {
    const auto& pw = *plan.power;
    size_t groups = 1;
    for (const auto& f : p.between) groups *= f.levels.size();
    const size_t measurements = p.within.empty() ? 1 : p.within[0].levels.size();
    d << "- Assumed effect size: Cohen's f = " << num(pw.effect_size_f) << ", alpha = " << num(plan.alpha)
      << ", target power = " << num(pw.target_power) << " (noncentral F, G*Power conventions, as `heritage power`)\n";
    auto line = [&](const std::string& what, const analysis::PowerDesign& design, const std::string& command) {
      auto need = analysis::sample_size_for(design, pw.effect_size_f, plan.alpha, pw.target_power);
      auto at = analysis::power_at(design, pw.effect_size_f, plan.alpha, static_cast<size_t>(p.target_n));
      d << "- " << what << ": ";
      if (need.ok()) d << "N = " << need->total_n << " reaches power " << num(need->power) << "; ";
      else d << "no N reaches the target power (" << need.error().reason << "); ";
      if (at.ok()) d << "the planned N = " << p.target_n << " gives power " << num(at->power);
      else d << "power at N = " << p.target_n << ": " << at.error().reason;
      d << " (`" << command << "`)\n";
    };
    line("Between-subjects effect (" + std::to_string(groups) + " cells, df1 = " + std::to_string(groups - 1) + ")",
         analysis::BetweenDesign{static_cast<double>(groups - 1), groups},
         "heritage power --f " + num(pw.effect_size_f) + " --alpha " + num(plan.alpha) + " --power " + num(pw.target_power) +
             " --design between --df " + std::to_string(groups - 1) + " --groups " + std::to_string(groups));
    if (measurements > 1)
      line("Within-between interaction (" + std::to_string(groups) + " groups x " + std::to_string(measurements) +
               " measurements, correlation " + num(pw.correlation) + ")",
           analysis::WithinBetweenDesign{groups, measurements, pw.correlation, 1.0},
           "heritage power --f " + num(pw.effect_size_f) + " --alpha " + num(plan.alpha) + " --power " + num(pw.target_power) +
               " --design within-between --groups " + std::to_string(groups) + " --measurements " + std::to_string(measurements) +
               " --rho " + num(pw.correlation));
  } else {
    d << "- The plan declares no assumed effect size (analysis_plan.power), so no power is computed\n";
  }

  d << "\n## 8. Seals\n\n";
  d << "- Protocol SHA-256 (the exact bytes of the protocol file): `" << prov.protocol_sha256 << "`\n";
  d << "- Analysis plan SHA-256 (its compact canonical JSON): `" << plan_sha << "`"
    << (seal.sealed_sha256 ? ", sealed at " + seal.sealed_utc : std::string(", not sealed (the database predates the seal)")) << "\n";
  d << "- Row chain head when this document was written: `" << study::store::describe_head(prov.chain_head) << "`\n";

  d << "\n## 9. Provenance\n\n";
  study::store::write_provenance_lines(d, prov, "- ");
  return d.str();
}

int run_preregistration(const PreregistrationArgs& args, Context& ctx) {
  const std::filesystem::path out(args.out);
  std::error_code ec;
  if (auto st = common::check_output_path(out, args.force, "--out"); !st.ok()) return ctx.fail(st.error());
  if (!std::filesystem::exists(args.db, ec)) return ctx.fail(common::bad_input(args.db, "--db", "no such database"));
  auto db = study::store::open_study(args.db);
  if (!db.ok()) return ctx.fail(db.error());
  auto protocol = study::store::study_protocol(*db);
  if (!protocol.ok()) return ctx.fail(protocol.error());
  if (!protocol->analysis_plan)
    return ctx.fail(common::bad_input(args.db, "protocol_snapshot",
                                      "the study's protocol declares no analysis_plan: there is nothing to preregister"));
  auto seal = study::store::read_plan_seal(*db);
  if (!seal.ok()) return ctx.fail(seal.error());
  if (!seal->ok()) return ctx.fail(common::failure(args.db, "analysis_plan_seal", *seal->problem));
  auto sequence = study::store::sealed_sequence_sha256(*db);
  if (!sequence.ok()) return ctx.fail(sequence.error());
  auto strata = study::store::slots_per_stratum(*db);
  if (!strata.ok()) return ctx.fail(strata.error());
  auto provenance = study::store::read_provenance(*db);
  if (!provenance.ok()) return ctx.fail(provenance.error());
  const std::string text =
      document(*protocol, *protocol->analysis_plan, *seal->plan_sha256, *seal, *sequence, *strata, *provenance);

  const auto tmp = common::temporary_sibling(out);
  if (auto w = common::write_temporary(tmp, text, out); !w.ok()) return ctx.fail(w.error());
  const std::string digest = study::store::sha256_hex(text);
  const nlohmann::json details = {{"format", "preregistration"}, {"file", args.out}, {"sha256", digest}, {"bytes", text.size()},
                                  {"analysis_plan_sha256", *seal->plan_sha256},
                                  {"chain_head", study::store::describe_head(provenance->chain_head)}};
  auto tx = study::store::Transaction::begin(*db);
  if (!tx.ok()) {
    std::filesystem::remove(tmp, ec);
    return ctx.fail(tx.error());
  }
  if (auto a = study::store::append_audit(*db, {common::system_utc_now(), "cli", "export", out.filename().string(), details.dump()});
      !a.ok()) {
    std::filesystem::remove(tmp, ec);
    return ctx.fail(a.error());
  }
  std::filesystem::rename(tmp, out, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return ctx.fail(common::failure(args.out, "", "cannot move the preregistration into place: " + ec.message()));
  }
  if (auto c = tx->commit(); !c.ok()) return ctx.fail(c.error());
  ctx.out << "wrote " << args.out << " (preregistration, " << text.size() << " bytes, sha256 " << digest << ")\n";
  ctx.out << "  analysis plan sha256 " << *seal->plan_sha256 << ", protocol sha256 " << provenance->protocol_sha256 << "\n";
  return 0;
}

}  // namespace

void add_preregistration_command(CLI::App& study, Context& ctx) {
  auto args = std::make_shared<PreregistrationArgs>();
  auto* cmd = study.add_subcommand("preregistration",
                                   "Write the study's preregistration document (Markdown, for OSF) from its sealed protocol and analysis plan");
  cmd->add_option("--db", args->db, "Study database")->required();
  cmd->add_option("--out", args->out, "Output Markdown file (written atomically; an existing file needs --force)")->required();
  cmd->add_flag("--force", args->force, "replace an existing file");
  cmd->callback([args, &ctx] { run_preregistration(*args, ctx); });
}

}  // namespace heritage::cli
