#include "analysis/models/ordinal_lr.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <utility>

#include "analysis/models/ordinal_frame.hpp"

namespace heritage::analysis::models {

namespace {

std::vector<std::string> sorted_variables(const Term& t) {
  std::vector<std::string> v = t.variables;
  std::sort(v.begin(), v.end());
  return v;
}

// Every variable of `inner` is one of `outer`'s.
bool contains(const Term& outer, const Term& inner) {
  return std::all_of(inner.variables.begin(), inner.variables.end(), [&](const std::string& v) {
    return std::find(outer.variables.begin(), outer.variables.end(), v) != outer.variables.end();
  });
}

std::optional<Term> find_term(const Formula& formula, const std::string& name) {
  Term wanted;
  size_t start = 0;
  for (;;) {
    const size_t colon = name.find(':', start);
    wanted.variables.push_back(name.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  const auto key = sorted_variables(wanted);
  for (const auto& t : formula.fixed.terms)
    if (sorted_variables(t) == key) return t;
  return std::nullopt;
}

Formula with_terms(const Formula& formula, std::vector<Term> terms) {
  Formula f = formula;
  f.fixed.terms = std::move(terms);
  f.text = f.lme4_text();
  return f;
}

// m1 (every term not containing `term`, and `term`) and m0 (without it).
std::pair<Formula, Formula> marginal_pair(const Formula& formula, const Term& term) {
  std::vector<Term> with, without;
  for (const auto& t : formula.fixed.terms) {
    if (t == term || !contains(t, term)) with.push_back(t);
    if (!contains(t, term)) without.push_back(t);
  }
  return {with_terms(formula, std::move(with)), with_terms(formula, std::move(without))};
}

// The rows of `data` listed in `rows`, in that order.
DataFrame subset(const DataFrame& data, const std::vector<size_t>& rows) {
  DataFrame out;
  out.source = data.source;
  out.rows = rows.size();
  for (size_t r : rows) out.lines.push_back(r < data.lines.size() ? data.lines[r] : 0);
  for (const auto& c : data.columns) {
    DataColumn s;
    s.name = c.name;
    s.is_factor = c.is_factor;
    s.levels = c.levels;
    for (size_t r : rows) {
      if (c.is_factor) s.codes.push_back(c.codes[r]);
      else s.values.push_back(c.values[r]);
    }
    out.columns.push_back(std::move(s));
  }
  return out;
}

struct ModelFit {
  double loglik = 0.0;
  long coefficients = 0;
  std::vector<std::string> warnings;
};

// Fits the models of the tests on one set of rows, each model once.
class Fitter {
 public:
  Fitter(const DataFrame& rows, Link link, const OrdinalControl& control) : rows_(rows), link_(link), control_(control) {}

  common::Result<ModelFit> fit(const Formula& f) {
    const std::string key = f.lme4_text();
    if (const auto it = fits_.find(key); it != fits_.end()) return it->second;
    auto data = ordinal_data(f, rows_);
    HERITAGE_TRY(data);
    auto fitted = f.random.empty() ? fit_clm(*data, link_, control_) : fit_clmm(*data, link_, control_);
    HERITAGE_TRY(fitted);
    ModelFit m{fitted->loglik, static_cast<long>(data->X.cols()), {}};
    for (const auto& w : fitted->warnings) m.warnings.push_back(key + ": " + w);
    fits_.emplace(key, m);
    return m;
  }

 private:
  const DataFrame& rows_;
  Link link_;
  OrdinalControl control_;
  std::map<std::string, ModelFit> fits_;
};

common::Result<OrdinalLrTest> test_with(Fitter& fitter, const Formula& formula, const Term& term) {
  const auto [with, without] = marginal_pair(formula, term);
  auto m1 = fitter.fit(with);
  HERITAGE_TRY(m1);
  auto m0 = fitter.fit(without);
  HERITAGE_TRY(m0);
  OrdinalLrTest t;
  t.term = term.label();
  t.model = with.lme4_text();
  t.reduced = without.lme4_text();
  t.loglik = m1->loglik;
  t.loglik_reduced = m0->loglik;
  t.chisq = 2.0 * (m1->loglik - m0->loglik);
  t.df = static_cast<int>(m1->coefficients - m0->coefficients);
  // pchisq(LR, df, lower.tail = FALSE) is 1 for LR <= 0, as anova.clm prints it.
  t.p = t.chisq > 0 && t.df > 0 ? chi_squared_upper(t.chisq, t.df) : PValue{1.0, PValue::Kind::value};
  t.warnings = m1->warnings;
  t.warnings.insert(t.warnings.end(), m0->warnings.begin(), m0->warnings.end());
  if (t.chisq < -1e-6)
    t.warnings.push_back("the model without " + t.term + " fits better than the model with it (LR = " +
                         std::to_string(t.chisq) + "): an optimum was not reached");
  if (t.df == 0) t.warnings.push_back(t.term + " adds no coefficient (its columns depend on the other terms')");
  return t;
}

// The rows the full model uses (na.omit over every variable of the formula).
common::Result<DataFrame> used_rows(const Formula& formula, const DataFrame& data) {
  auto frame = build_model_frame(formula, data);
  HERITAGE_TRY(frame);
  return subset(data, frame->rows);
}

}  // namespace

common::Result<OrdinalLrTest> ordinal_lr_test(const Formula& formula, const DataFrame& data, const std::string& term,
                                              Link link, const OrdinalControl& control) {
  const auto t = find_term(formula, term);
  if (!t) return common::bad_input("--formula", formula.text, "the model has no fixed term " + term);
  auto rows = used_rows(formula, data);
  HERITAGE_TRY(rows);
  Fitter fitter(*rows, link, control);
  return test_with(fitter, formula, *t);
}

common::Result<std::vector<OrdinalLrTest>> ordinal_lr_tests(const Formula& formula, const DataFrame& data, Link link,
                                                            const OrdinalControl& control) {
  auto rows = used_rows(formula, data);
  HERITAGE_TRY(rows);
  Fitter fitter(*rows, link, control);
  std::vector<OrdinalLrTest> out;
  for (const auto& term : formula.fixed.terms) {
    auto t = test_with(fitter, formula, term);
    HERITAGE_TRY(t);
    out.push_back(std::move(*t));
  }
  return out;
}

std::string ordinal_lr_r_call(const Formula& formula, const OrdinalLrTest& test, Link link, const std::string& extra) {
  const auto t = find_term(formula, test.term);
  if (!t) return "";
  const auto [with, without] = marginal_pair(formula, *t);
  return "# LR test of " + test.term + "\nm0 <- " + ordinal_r_call(without, link, extra) + "\nm1 <- " +
         ordinal_r_call(with, link, extra) + "\nlr <- anova(m0, m1)\nprint(lr)\n";
}

nlohmann::json to_json(const OrdinalLrTest& test) {
  nlohmann::json j{{"effect", test.term},
                   {"model", test.model},
                   {"reduced", test.reduced},
                   {"loglik", test.loglik},
                   {"loglik_reduced", test.loglik_reduced},
                   {"chisq", json_number(test.chisq)},
                   {"df", test.df},
                   {"p", to_json(test.p)},
                   {"warnings", test.warnings}};
  if (test.p.kind == PValue::Kind::underflow) j["p_underflow"] = true;
  return j;
}

void write_ordinal_lr_tests(std::ostream& os, const std::vector<OrdinalLrTest>& tests, Format format) {
  if (format == Format::csv || format == Format::json || tests.empty()) return;
  TextTable t;
  t.caption = "Likelihood-ratio tests (Type II: each term against the model of the terms that do not contain it)";
  t.header = {"Term", "Model", "Without the term", "LR chisq", "df", "p"};
  t.numeric = {false, false, false, true, true, true};
  for (const auto& x : tests)
    t.rows.push_back({x.term, x.model, x.reduced, number_text(x.chisq, "%.4f"), std::to_string(x.df), x.p.text()});
  write_table(os, t, format);
  std::vector<std::string> said;  // a fit two tests share says its warnings once
  for (const auto& x : tests)
    for (const auto& w : x.warnings)
      if (std::find(said.begin(), said.end(), w) == said.end()) {
        said.push_back(w);
        os << "warning (LR tests): " << w << '\n';
      }
}

}  // namespace heritage::analysis::models
