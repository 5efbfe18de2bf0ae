#include "study/cli/plan_report.hpp"

#include <sstream>

namespace heritage::cli {

using analysis::Format;

namespace {

std::string latex_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '_' || c == '%' || c == '&' || c == '#' || c == '$') out += '\\';
    out += c;
  }
  return out;
}

std::string or_dash(const std::optional<std::string>& s) { return s ? *s : "-"; }

}  // namespace

void write_label(std::ostream& os, const std::string& label, const std::string& what, Format format) {
  if (label.empty()) return;
  switch (format) {
    case Format::csv: os << "label," << label << "," << what << "\n"; break;
    case Format::markdown: os << "**" << label << "**: " << what << "\n\n"; break;
    case Format::latex: os << "\\noindent\\textbf{" << latex_text(label) << "}: " << latex_text(what) << "\\par\n"; break;
    default: os << "[" << label << "] " << what << "\n"; break;
  }
}

void write_plan_summary(std::ostream& os, const study::PlannedStudyAnalysis& a, Format format) {
  if (!a.plan) return;
  const auto& plan = a.plan->plan;
  const std::string seal = "sealed analysis plan, sha256 " + a.plan->sha256 +
                           (a.plan->sealed ? "" : " (the database predates the seal: not sealed at study init)") +
                           "; alpha " + analysis::number_text(plan.alpha, "%g") + ", correction " +
                           std::string(study::to_string(plan.correction)) + " over the family of " +
                           std::to_string(a.family_size) + " hypothesis tests";
  write_label(os, study::kPlannedLabel, seal, format);
  analysis::TextTable ex;
  ex.caption = "Exclusions (the plan's rules): " + std::to_string(a.exclusions.excluded_trials) + " counted trial(s) excluded of " +
               std::to_string(a.exclusions.completed_trials) + " completed trials";
  ex.header = {"rule", "trials excluded", "participants excluded", "rule text", "note"};
  ex.numeric = {false, true, true, false, false};
  for (const auto& r : a.exclusions.rules) {
    std::string who;
    for (const auto& p : r.participants) who += (who.empty() ? "" : " ") + p;
    ex.rows.push_back({std::string(study::to_string(r.kind)), std::to_string(r.trials),
                       std::to_string(r.participants.size()) + (who.empty() ? "" : " (" + who + ")"), r.description,
                       r.note.empty() ? "-" : r.note});
  }
  os << '\n';
  analysis::write_table(os, ex, format);
  analysis::TextTable h;
  h.caption = "Hypotheses of the sealed plan: two-sided tests in each measure's planned model; " +
              std::string(study::to_string(plan.correction)) + "-adjusted p over the family; supported = adjusted p < alpha "
              "and, when a direction is predicted, the marginal means in that order";
  h.header = {"id", "measure", "effect", "scope", "model", "test", "p", "p adjusted", "predicted", "observed", "supported"};
  h.numeric = {false, false, false, false, false, false, true, true, false, false, false};
  for (const auto& t : a.hypotheses) {
    const auto& d = t.hypothesis.direction;
    h.rows.push_back({t.hypothesis.id, t.hypothesis.measure, t.hypothesis.effect, t.scope, t.model,
                      t.not_tested ? "not tested: " + *t.not_tested : or_dash(t.test), t.p ? t.p->text() : "-",
                      t.p_adjusted ? analysis::number_text(*t.p_adjusted, "%.4g") : "-",
                      d ? d->lower + " < " + d->higher : "two-sided", or_dash(t.observed),
                      t.supported ? (*t.supported ? "yes" : "no") : "-"});
  }
  os << '\n';
  analysis::write_table(os, h, format);
}

void write_provenance_block(std::ostream& os, const study::store::Provenance& p, Format format) {
  switch (format) {
    case Format::csv: study::store::write_provenance_lines(os, p, "# "); break;
    case Format::markdown:
      os << "## Provenance\n\n";
      study::store::write_provenance_lines(os, p, "- ");
      break;
    case Format::latex:
      os << "\\paragraph{Provenance}\n\\begin{verbatim}\n";
      study::store::write_provenance_lines(os, p, "");
      os << "\\end{verbatim}\n";
      break;
    default:
      os << "Provenance\n";
      study::store::write_provenance_lines(os, p, "  ");
      break;
  }
}

}  // namespace heritage::cli
