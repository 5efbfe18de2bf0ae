#include "analysis/models/ordinal_frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace heritage::analysis::models {

namespace {

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

}  // namespace

common::Result<OrdinalData> ordinal_data(const Formula& formula, const DataFrame& data) {
  const DataColumn* response = data.find(formula.response);
  if (!response) return common::bad_input(data.source, formula.response, "no such column");
  if (!formula.response_transform.empty())
    return common::bad_input(data.source, formula.response, "an ordinal response cannot be transformed");
  // A factor response goes through the model frame as its level number.
  DataFrame coded = data;
  std::vector<std::string> factor_levels;
  if (response->is_factor) {
    auto& col = *std::find_if(coded.columns.begin(), coded.columns.end(),
                              [&](const DataColumn& c) { return c.name == formula.response; });
    factor_levels = col.levels;
    col.is_factor = false;
    col.values.resize(col.codes.size());
    for (size_t i = 0; i < col.codes.size(); ++i)
      col.values[i] = col.codes[i] < 0 ? std::nan("") : static_cast<double>(col.codes[i]);
    col.codes.clear();
    col.levels.clear();
  }
  auto frame = build_model_frame(formula, coded);
  if (!frame) return frame.error();
  OrdinalData d;
  d.source = data.source;
  d.response = formula.response;
  std::map<double, std::uint32_t> category;
  for (Eigen::Index i = 0; i < frame->y.size(); ++i) category.emplace(frame->y[i], 0);
  for (auto& [value, index] : category) {
    index = static_cast<std::uint32_t>(d.categories.size());
    d.categories.push_back(response->is_factor ? factor_levels[static_cast<size_t>(value)] : number_text(value));
  }
  for (Eigen::Index i = 0; i < frame->y.size(); ++i) d.y.push_back(category.at(frame->y[i]));
  const DesignMatrix& fx = frame->fixed;
  std::vector<Eigen::Index> keep;
  for (size_t j = 0; j < fx.names.size(); ++j)
    if (fx.term_of_column[j] >= 0) {
      keep.push_back(static_cast<Eigen::Index>(j));
      d.coefficient_names.push_back(fx.names[j]);
    }
  d.X = fx.X(Eigen::all, keep);
  if (frame->random.size() > 1)
    return common::bad_input("--formula", formula.text, "an ordinal model takes at most one random term, (1|g)");
  if (frame->random.size() == 1) {
    const RandomBlock& b = frame->random.front();
    if (b.effects.names.size() != 1 || b.effects.names.front() != "(Intercept)")
      return common::bad_input("--formula", b.term.text(), "clmm here fits a random intercept only: write (1|" +
                                                              b.group.label + ")");
    d.group_name = b.group.label;
    d.group = b.group.codes;
    d.group_levels = b.group.levels;
  }
  return d;
}

std::string ordinal_r_call(const Formula& formula, Link link, const std::string& extra) {
  const bool mixed = !formula.random.empty();
  return std::string(mixed ? "ordinal::clmm(" : "ordinal::clm(") + formula.lme4_text() +
         ", data = d, link = \"" + link_name(link) + "\"" + (extra.empty() ? "" : ", " + extra) + ")";
}

}  // namespace heritage::analysis::models
