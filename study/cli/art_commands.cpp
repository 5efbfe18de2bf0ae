// Registers `heritage art` (issue 16 item 5): the aligned rank transform
// ANOVA of a long-format CSV, with the flags of `heritage anova` (--csv,
// --dv, --subject, --between A[,B], --within W[,V], --format), ART-C
// contrasts for one term (--contrasts A:B) and the equivalent ARTool script
// (--r-script FILE). Outputs are written only after the analysis succeeded.
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/csv.hpp"
#include "analysis/models/art.hpp"
#include "analysis/models/art_report.hpp"
#include "analysis/report.hpp"
#include "study/cli/commands.hpp"

namespace heritage::cli {

namespace {

using namespace heritage::analysis;

struct ArtOptions {
  std::string csv, dv, subject, between, within, format = "text", contrasts, r_script;
};

std::vector<std::string> comma_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

int run_art_command(Context& ctx, const ArtOptions& o) {
  const auto format = parse_format(o.format);
  if (!format || *format == Format::csv || *format == Format::latex)
    return ctx.fail(common::bad_input("--format", "", "unknown format '" + o.format + "' (text, json, markdown)"));
  models::ArtSpec spec;
  spec.dv = o.dv;
  if (!o.subject.empty()) spec.subject = o.subject;
  spec.between = comma_list(o.between);
  spec.within = comma_list(o.within);
  auto table = read_csv(o.csv);
  if (!table) return ctx.fail(table.error());
  auto data = models::art_data_from_csv(*table, spec);
  if (!data) return ctx.fail(data.error());
  auto result = models::art_anova(*data);
  if (!result) return ctx.fail(result.error());
  std::optional<models::ArtContrasts> contrasts;
  if (!o.contrasts.empty()) {
    auto c = models::art_contrasts(*data, o.contrasts);
    if (!c) return ctx.fail(c.error());
    contrasts = std::move(*c);
  }
  if (!o.r_script.empty()) {
    std::ostringstream rs;
    std::optional<std::string> term;
    if (!o.contrasts.empty()) term = o.contrasts;
    models::write_art_r_script(rs, *result, *data, o.csv, term);
    std::ofstream out(o.r_script, std::ios::binary | std::ios::trunc);
    out << rs.str();
    out.close();
    if (!out) return ctx.fail(common::failure(o.r_script, "", "cannot write the R script"));
  }
  models::write_art(ctx.out, *result, contrasts, *format);
  return 0;
}

}  // namespace

void add_art_commands(CLI::App& app, Context& ctx) {
  auto opts = std::make_shared<ArtOptions>();
  CLI::App* art = app.add_subcommand("art", "aligned rank transform ANOVA of a long-format CSV (as ARTool)");
  art->add_option("--csv", opts->csv, "long-format CSV file (header row)")->required();
  art->add_option("--dv", opts->dv, "dependent-variable column (numeric or ordinal codes)")->required();
  art->add_option("--subject", opts->subject, "subject column: the Error(subject) stratum of repeated measures");
  art->add_option("--between", opts->between, "between-subjects factor column(s): A or A,B");
  art->add_option("--within", opts->within, "within-subjects factor column(s): W or W,V");
  art->add_option("--format", opts->format, "text, json or markdown");
  art->add_option("--contrasts", opts->contrasts, "ART-C pairwise contrasts of one term, e.g. A or A:B (designs without repeated measures)");
  art->add_option("--r-script", opts->r_script, "also write an R (ARTool) script reproducing the analysis");
  art->callback([&ctx, opts] { run_art_command(ctx, *opts); });
}

}  // namespace heritage::cli
