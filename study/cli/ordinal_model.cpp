#include "study/cli/ordinal_model.hpp"

#include <vector>

#include "analysis/csv.hpp"
#include "analysis/models/formula.hpp"
#include "analysis/models/model_frame.hpp"
#include "analysis/models/ordinal.hpp"
#include "analysis/models/ordinal_frame.hpp"
#include "analysis/models/ordinal_report.hpp"
#include "analysis/report.hpp"

namespace heritage::cli {

int run_ordinal_model(Context& ctx, const OrdinalModelOptions& o) {
  using namespace heritage::analysis;
  using namespace heritage::analysis::models;
  auto format = parse_format(o.format);
  if (!format || *format == Format::csv)
    return ctx.fail(common::bad_input("--format", "", "unknown format '" + o.format + "' (text, json, markdown, latex)"));
  Link link = Link::logit;
  if (o.link == "probit") link = Link::probit;
  else if (!o.link.empty() && o.link != "logit")
    return ctx.fail(common::bad_input("--link", "", "the ordinal family has the logit and probit links, not '" + o.link + "'"));
  auto formula = parse_formula(o.formula);
  if (!formula) return ctx.fail(formula.error());
  const std::vector<std::string>& factors = o.factors;
  if (o.r_script) {
    ctx.out << "d <- read.csv(\"" << o.csv << "\")\n";
    ctx.out << "d$" << formula->response << " <- factor(d$" << formula->response << ", ordered = TRUE)\n";
    for (const auto& f : factors) ctx.out << "d$" << f << " <- factor(d$" << f << ")\n";
    ctx.out << "summary(" << ordinal_r_call(*formula, link) << ")\n";
    return 0;
  }
  auto table = read_csv(o.csv);
  if (!table) return ctx.fail(table.error());
  auto data = data_frame_from_csv(*table, formula->variables(), factors);
  if (!data) return ctx.fail(data.error());
  auto od = ordinal_data(*formula, *data);
  if (!od) return ctx.fail(od.error());
  auto fit = formula->random.empty() ? fit_clm(*od, link) : fit_clmm(*od, link);
  if (!fit) return ctx.fail(fit.error());
  write_ordinal(ctx.out, *fit, *format);
  return 0;
}

}  // namespace heritage::cli
