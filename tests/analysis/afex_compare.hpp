// Comparison of an AnovaTable with afex's results for the same design, in
// the JSON that tests/data/afex/make_reference.R writes (one element of its
// "cases", or what its --case mode prints): the largest relative difference
// per kind of quantity, and test failures for anything structural (effect
// names and order, df, excluded subjects, which effects have corrections).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/anova_table.hpp"

namespace heritage::analysis::testing_support {

// Largest relative difference per kind of quantity: |ours - reference| /
// max(|reference|, floor). The floor keeps a quantity whose true value is 0
// (an effect the data balance out exactly, SS 1e-31 in R, 1e-30 here) from
// counting rounding noise as a relative error of order 1.
struct Diffs {
  std::map<std::string, double> max_rel;
  std::map<std::string, std::string> worst;
  void add(const std::string& kind, const std::string& what, double ours, double reference, double floor = 1e-300);
  void print(const std::string& title) const;
};

void compare_with_afex(const AnovaTable& ours, const nlohmann::json& reference, const std::string& label, Diffs& d);

}  // namespace heritage::analysis::testing_support
