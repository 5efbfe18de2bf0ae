// Registers `heritage model` (issue 16): a mixed model of a long-format CSV
// from an lme4 formula. The gaussian family is a linear mixed model (REML or
// ML) with Satterthwaite or Kenward-Roger tests; binomial and poisson are
// GLMMs as lme4::glmer (Laplace or --nagq K); ordinal is a CLM/CLMM.
// Output is written only after the whole analysis succeeded, so bad input writes nothing.
#include <memory>
#include <string>
#include <vector>

#include "analysis/csv.hpp"
#include "analysis/models/formula.hpp"
#include "analysis/models/glmm.hpp"
#include "analysis/models/glmm_frame.hpp"
#include "analysis/models/glmm_report.hpp"
#include "analysis/models/lmm.hpp"
#include "analysis/models/lmm_report.hpp"
#include "analysis/models/lmm_tests.hpp"
#include "analysis/models/model_frame.hpp"
#include "analysis/report.hpp"
#include "study/cli/commands.hpp"
#include "study/cli/ordinal_model.hpp"

namespace heritage::cli {

namespace {

using namespace heritage::analysis;
using namespace heritage::analysis::models;

struct ModelOptions {
  std::string csv, formula, family = "gaussian", link, df = "satterthwaite", transform, format = "text";
  std::vector<std::string> factors;
  bool reml = false, ml = false, r_script = false;
  int nagq = 1;
};

// The binomial (logit) and Poisson (log) GLMMs, as lme4::glmer.
int run_glmm(Context& ctx, const ModelOptions& o) {
  const auto format = parse_format(o.format);
  const Family family = o.family == "binomial" ? Family::binomial : Family::poisson;
  const std::string link = family == Family::binomial ? "logit" : "log";
  if (!o.link.empty() && o.link != link)
    return ctx.fail(common::bad_input("--link", "", "the " + o.family + " family has the " + link + " link only, not '" + o.link + "'"));
  if (o.reml) return ctx.fail(common::bad_input("--reml", "", "a GLMM is fitted by maximum likelihood, not REML"));
  if (!o.transform.empty() && o.transform != "none")
    return ctx.fail(common::bad_input("--transform", "", "the " + o.family + " family takes the response untransformed"));
  auto table = read_csv(o.csv);
  if (!table) return ctx.fail(table.error());
  auto g = glmm_frame(o.formula, *table, o.factors, family == Family::binomial);
  if (!g) return ctx.fail(g.error());
  GlmmOptions go;
  go.nagq = o.nagq;
  go.weights = g->weights;
  if (o.r_script) {
    if (go.nagq < 1 || go.nagq > 25) return ctx.fail(common::bad_input("--nagq", "", "nAGQ must be 1 to 25"));
    ctx.out << glmm_r_script({o.csv, g->lme4_formula, o.factors, family, o.nagq});
    return 0;
  }
  auto fit = fit_glmm(g->frame, family, go);
  if (!fit) return ctx.fail(fit.error());
  write_glmm(ctx.out, *fit, g->lme4_formula, *format);
  return 0;
}

int run_model(Context& ctx, const ModelOptions& o) {
  auto format = parse_format(o.format);
  if (!format || *format == Format::csv)
    return ctx.fail(common::bad_input("--format", "", "unknown format '" + o.format + "' (text, json, markdown, latex)"));
  if (o.reml && o.ml) return ctx.fail(common::bad_input("--ml", "", "--reml and --ml exclude each other"));
  DfMethod df = DfMethod::satterthwaite;
  if (o.df == "kenward-roger" || o.df == "kr") df = DfMethod::kenward_roger;
  else if (o.df != "satterthwaite")
    return ctx.fail(common::bad_input("--df", "", "unknown df method '" + o.df + "' (satterthwaite, kenward-roger)"));
  if (o.family == "ordinal") return run_ordinal_model(ctx, {o.csv, o.formula, o.link, o.factors, o.format, o.r_script});
  if (o.family == "binomial" || o.family == "poisson") return run_glmm(ctx, o);
  if (o.family != "gaussian")
    return ctx.fail(common::bad_input("--family", "", "unknown family '" + o.family + "' (gaussian, binomial, poisson, ordinal)"));
  if (!o.link.empty() && o.link != "identity")
    return ctx.fail(common::bad_input("--link", "", "the gaussian family has the identity link only, not '" + o.link + "'"));
  auto formula = parse_formula(o.formula);
  if (!formula) return ctx.fail(formula.error());
  if (!o.transform.empty() && o.transform != "none") {
    if (o.transform != "log")
      return ctx.fail(common::bad_input("--transform", "", "unknown transform '" + o.transform + "' (log, none)"));
    if (!formula->response_transform.empty())
      return ctx.fail(common::bad_input("--transform", "", "the formula already transforms the response"));
    formula->response_transform = "log";
  }
  const std::vector<std::string>& factors = o.factors;
  auto table = read_csv(o.csv);
  if (!table) return ctx.fail(table.error());
  auto data = data_frame_from_csv(*table, formula->variables(), factors);
  if (!data) return ctx.fail(data.error());
  auto frame = build_model_frame(*formula, *data);
  if (!frame) return ctx.fail(frame.error());
  const bool reml = !o.ml;
  if (o.r_script) {
    ctx.out << lmm_r_script({o.csv, formula->lme4_text(), factors, reml, df});
    return 0;
  }
  LmmOptions lo;
  lo.reml = reml;
  auto fit = fit_lmm(*frame, lo);
  if (!fit) return ctx.fail(fit.error());
  auto tests = test_lmm(*fit, *frame, *data, df);
  if (!tests) return ctx.fail(tests.error());
  write_lmm(ctx.out, *fit, *tests, formula->lme4_text(), *format);
  return 0;
}

}  // namespace

void add_model_commands(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<ModelOptions>();
  CLI::App* model = app.add_subcommand("model", "mixed model of a long-format CSV from an lme4 formula (lme4/lmerTest)");
  model->add_option("--csv", o->csv, "long-format CSV file, one row per observation (empty or NA = missing)")->required();
  model->add_option("--formula", o->formula, "lme4 formula, e.g. \"tct_s ~ mode*material + (1|participant)\"")->required();
  model->add_option("--family", o->family, "gaussian (linear mixed model; default), binomial, poisson or ordinal");
  model->add_option("--link", o->link, "link function (gaussian: identity)");
  model->add_flag("--reml", o->reml, "fit by REML (the default)");
  model->add_flag("--ml", o->ml, "fit by maximum likelihood");
  model->add_option("--df", o->df, "denominator df: satterthwaite (default, as lmerTest) or kenward-roger (as pbkrtest)");
  model->add_option("--transform", o->transform, "transform the response: log or none");
  model->add_option("--factor", o->factors, "numeric columns to treat as factors: A or A,B (as R's factor())")
      ->delimiter(',');
  model->add_option("--nagq", o->nagq, "binomial/poisson: 1 = Laplace (default), K > 1 = adaptive Gauss-Hermite points (one scalar random effect)");
  model->add_option("--format", o->format, "text, json, markdown or latex");
  model->add_flag("--r-script", o->r_script, "print the equivalent lme4/lmerTest R script instead of fitting");
  model->callback([&ctx, o] { run_model(ctx, *o); });
}

}  // namespace heritage::cli
