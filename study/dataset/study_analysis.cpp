#include "study/dataset/study_analysis.hpp"

#include "analysis/report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace heritage::study {

namespace {

using analysis::AnalysisOutput;
using analysis::Dataset;

using analysis::json_number;

// Why a dataset cannot be analysed, or nullopt when it can be.
std::optional<std::string> unanalysable(const Dataset& ds) {
  if (ds.rows() == 0) return "no values";
  const auto& between = ds.between.front();
  std::vector<std::set<std::uint32_t>> subjects(between.levels.size());
  for (size_t i = 0; i < ds.rows(); ++i) subjects[between.codes[i]].insert(ds.subject->codes[i]);
  std::vector<std::string> present;
  for (size_t l = 0; l < subjects.size(); ++l)
    if (!subjects[l].empty()) present.push_back(between.levels[l]);
  if (present.size() < 2)
    return "one level: only " + between.name + " = " + (present.empty() ? std::string("(none)") : present[0]) +
           " has data, so there is no between comparison";
  for (size_t l = 0; l < subjects.size(); ++l)
    if (subjects[l].size() == 1)
      return "too few subjects: " + between.name + " = " + between.levels[l] + " has 1 participant (2 needed)";
  const auto [lo, hi] = std::minmax_element(ds.dv.begin(), ds.dv.end());
  if (*lo == *hi) return "no variance: every value is " + analysis::number_text(*hi + ds.dv_offset, "%g");
  return std::nullopt;
}

void run(MeasureAnalysis& m, const Dataset& ds, analysis::SsType type) {
  if (auto why = unanalysable(ds)) {
    m.not_analysed = std::move(why);
    return;
  }
  auto out = analysis::analyse(ds, analysis::AnovaOptions{type, {}});
  if (!out) {
    m.not_analysed = out.error().message();
    return;
  }
  m.design = out->anova.design;
  m.output = std::move(*out);
}

std::string unit_of(const StudyData& data, const std::string& metric) {
  for (const auto& r : data.rows)
    if (r.metric == metric) return r.unit;
  return "";
}

// The measure's analyses: mixed when it is measured in every within level,
// else between within each task that has it.
void analyse_measure(const StudyData& data, const std::string& metric, analysis::SsType type,
                     std::vector<MeasureAnalysis>& out) {
  std::set<std::string> all_levels, levels;
  std::vector<std::string> tasks;
  for (const auto& r : data.rows) {
    all_levels.insert(r.within_level);
    if (r.metric != metric) continue;
    levels.insert(r.within_level);
    if (std::find(tasks.begin(), tasks.end(), r.task) == tasks.end()) tasks.push_back(r.task);
  }
  // Tasks in protocol order.
  std::vector<std::string> ordered;
  for (const auto& [id, level] : data.design.tasks)
    if (std::find(tasks.begin(), tasks.end(), id) != tasks.end()) ordered.push_back(id);
  for (const auto& t : tasks)
    if (std::find(ordered.begin(), ordered.end(), t) == ordered.end()) ordered.push_back(t);
  MeasureAnalysis base;
  base.dv = metric;
  base.unit = unit_of(data, metric);
  base.tlx = is_tlx_measure(metric);
  if (data.design.within && levels.size() >= 2 && levels == all_levels) {
    MeasureAnalysis m = base;
    m.design = "mixed";
    run(m, scoped_dataset(data, DatasetScope{metric, std::nullopt, true}), type);
    out.push_back(std::move(m));
    return;
  }
  for (const auto& task : ordered) {
    MeasureAnalysis m = base;
    m.scope = task;
    m.design = "between";
    run(m, scoped_dataset(data, DatasetScope{metric, task, false}), type);
    out.push_back(std::move(m));
  }
}

void comparisons_of(const StudyData& data, const std::optional<std::string>& dv, std::vector<OverrideComparison>& out) {
  for (const auto& o : data.design.overrides) {
    // The arm of the sub-arm's participants.
    std::set<std::string> arm;
    for (const auto& r : data.rows)
      if (r.sub_arm == o.name) arm.insert(r.between_level);
    if (arm.empty()) continue;
    std::vector<std::string> tasks = o.tasks;
    if (tasks.empty())
      for (const auto& [id, level] : data.design.tasks) tasks.push_back(id);
    for (const std::string metric : {"realism", "tct_s"}) {
      if (dv && *dv != metric) continue;
      if (std::find(data.metrics.begin(), data.metrics.end(), metric) == data.metrics.end()) continue;
      for (const auto& task : tasks) {
        auto [rest, subset] = two_groups(data, RowFilter{metric, task}, [&](const StudyRow& r) {
          if (!arm.count(r.between_level)) return -1;
          return r.sub_arm == o.name ? 1 : 0;
        });
        if (rest.values.empty() || subset.values.empty()) continue;
        std::string arm_name;
        for (const auto& a : arm) arm_name += (arm_name.empty() ? "" : "+") + a;
        rest.name = arm_name + " without " + o.name;
        subset.name = o.name;
        OverrideComparison c;
        c.dv = metric;
        c.scope = task;
        c.override_name = o.name;
        c.welch = analysis::welch_t_test(static_cast<double>(rest.summary.n), rest.summary.mean, rest.summary.sd,
                                         static_cast<double>(subset.summary.n), subset.summary.mean, subset.summary.sd);
        c.rank = analysis::brunner_munzel(rest.values, subset.values);
        c.rest = std::move(rest);
        c.subset = std::move(subset);
        out.push_back(std::move(c));
      }
    }
  }
}

}  // namespace

std::pair<GroupValues, GroupValues> two_groups(const StudyData& data, const RowFilter& filter,
                                               const std::function<int(const StudyRow&)>& group_of) {
  // participant -> (sum, count), per group.
  std::map<std::string, std::pair<double, int>> sums[2];
  for (const auto& r : data.rows) {
    if (r.metric != filter.metric || r.task != filter.task) continue;
    const int g = group_of(r);
    if (g != 0 && g != 1) continue;
    auto& s = sums[g][r.participant];
    s.first += r.value;
    ++s.second;
  }
  GroupValues out[2];
  for (int g = 0; g < 2; ++g) {
    for (const auto& [code, s] : sums[g]) out[g].values.push_back(s.first / s.second);
    out[g].summary = analysis::summarize(out[g].values);
  }
  return {std::move(out[0]), std::move(out[1])};
}

common::Result<StudyAnalysis> analyse_study(const StudyData& data, analysis::SsType type,
                                            const std::optional<std::string>& dv) {
  if (dv && std::find(data.metrics.begin(), data.metrics.end(), *dv) == data.metrics.end()) {
    std::string known;
    for (const auto& m : data.metrics) known += (known.empty() ? "" : ", ") + m;
    return common::bad_input(data.db_file, "--dv", "no measure named '" + *dv + "' (valid names: " + known + ")");
  }
  StudyAnalysis out;
  for (const auto& m : data.metrics)
    if (!dv || *dv == m) analyse_measure(data, m, type, out.analyses);
  comparisons_of(data, dv, out.comparisons);
  return out;
}

nlohmann::json to_json(const MeasureAnalysis& a) {
  nlohmann::json j = a.output ? analysis::to_json(*a.output) : nlohmann::json::object();
  j["dv"] = a.dv;
  j["scope"] = a.scope;
  j["design"] = a.design;
  j["unit"] = a.unit;
  j["analysed"] = !a.not_analysed.has_value();
  if (a.not_analysed) {
    j["reason"] = *a.not_analysed;
    j["effects"] = nlohmann::json::array();
  }
  if (a.output && a.tlx) {
    j["scale"] = "0-100";
    j["descriptives_0_10"] = analysis::to_json(analysis::rescaled(a.output->descriptives, 0.1));
  }
  return j;
}

nlohmann::json to_json(const OverrideComparison& c) {
  auto group = [](const GroupValues& g) {
    return nlohmann::json{{"name", g.name}, {"n", g.summary.n}, {"mean", json_number(g.summary.mean)}, {"sd", json_number(g.summary.sd)},
                          {"median", json_number(g.summary.median)}};
  };
  return nlohmann::json{
      {"dv", c.dv},
      {"scope", c.scope},
      {"override", c.override_name},
      {"groups", {group(c.rest), group(c.subset)}},
      {"welch",
       {{"mean_difference", json_number(c.welch.mean_difference)},
        {"t", json_number(c.welch.t)},
        {"df", json_number(c.welch.df)},
        {"p", analysis::to_json(c.welch.p)},
        {"hedges_g", json_number(c.welch.effect.g)},
        {"hedges_g_ci95", {json_number(c.welch.effect.ci_low), json_number(c.welch.effect.ci_high)}}}},
      {"rank_test",
       {{"name", c.rank.name},
        {"statistic", json_number(c.rank.statistic)},
        {"df", json_number(c.rank.df)},
        {"estimate", json_number(c.rank.estimate)},
        {"p", analysis::to_json(c.rank.p)}}}};
}

}  // namespace heritage::study
