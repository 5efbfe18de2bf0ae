// Model formulas in lme4's syntax (analysis/models/formula, issue 17 item 5
// "the formula parser once it exists"): arbitrary bytes as `--formula`. A
// refusal must be bad input naming --formula on one line; an accepted
// formula must print (lme4_text) as a formula that parses again to the same
// response, fixed terms and random terms, so what Heritage fits is what its
// R script asks lme4 to fit. A term is compared as its set of variables: as
// in R, an interaction's label follows the variables' order of first
// appearance, which printing may change (`(a/b+c)^3` has `a:b:c`; printed,
// `a + c + a:b + ...` makes it `a:c:b`).
#include <cstddef>
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/models/formula.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

using heritage::analysis::models::Formula;
using heritage::analysis::models::TermList;

std::string terms(const TermList& t) {
  std::string s = t.intercept ? "1" : "0";
  for (const auto& term : t.terms) {
    auto v = term.variables;
    std::sort(v.begin(), v.end());
    s += " +";
    for (const auto& name : v) s += " " + name;
  }
  return s;
}

std::string summary(const Formula& f) {
  std::string s = f.response_transform + "(" + f.response + ") ~ " + terms(f.fixed);
  for (const auto& r : f.random) {
    auto g = r.group;
    std::sort(g.begin(), g.end());
    s += " + (" + terms(r.effects) + " |";
    for (const auto& name : g) s += " " + name;
    s += ")";
  }
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace heritage;
  const std::string text = fuzz::as_text(data, size);
  auto f = analysis::models::parse_formula(text);
  if (!f.ok()) {
    fuzz::expect_bad_input(f.error(), "--formula");
    return 0;
  }
  const std::string printed = f->lme4_text();
  auto again = analysis::models::parse_formula(printed);
  if (!again.ok()) fuzz::violated("an accepted formula's lme4_text parses", text + " -> " + printed + ": " + again.error().message());
  if (summary(*again) != summary(*f))
    fuzz::violated("lme4_text parses to the same model", summary(*f) + " vs " + summary(*again));
  return 0;
}
