// Every analysis of a study database (issue 15): each measure the study logs
// (trial metrics and questionnaire scores) analysed with the design its data
// support, and the comparisons the protocol's condition overrides declare.
//   - measured in every within level: the mixed ANOVA (mode x material);
//   - measured in some tasks only (glaze_cv, mean_error_mm, ...): the
//     between-subjects ANOVA within each such task, with a Welch t-test and
//     Hedges' g when the between factor has two levels;
//   - NASA-TLX scores and the realism rating are asked after every task and
//     so are analysed like a metric measured in every task; TLX is also
//     described on the seed's 0-10;
//   - an override (the Blinn-Phong ablation sub-arm) against the rest of its
//     arm, in the tasks it applies to, on realism and tct_s: Welch t, Hedges'
//     g with its CI and the Brunner-Munzel rank test.
// A measure that cannot be analysed (no variance, one level, too few
// subjects) gets the reason, never an error.
#pragma once

#include <nlohmann/json.hpp>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analysis/measure_analysis.hpp"
#include "analysis/rank_tests.hpp"
#include "common/result.hpp"
#include "study/dataset/study_dataset.hpp"

namespace heritage::study {

struct MeasureAnalysis {
  std::string dv;
  std::string scope = "all";  // "all" or a task id
  std::string design;         // mixed | between | within
  std::string unit;
  bool tlx = false;           // described on 0-10 too
  std::optional<std::string> not_analysed;  // why it could not be analysed
  std::optional<analysis::AnalysisOutput> output;
};

struct GroupValues {
  std::string name;
  std::vector<double> values;  // one per participant
  analysis::CellSummary summary;
};

struct OverrideComparison {
  std::string dv, scope, override_name;
  GroupValues rest, subset;  // the rest of the arm, the override's sub-arm; differences are rest - subset
  analysis::TTest welch;
  analysis::RankTest rank;
};

struct StudyAnalysis {
  std::vector<MeasureAnalysis> analyses;
  std::vector<OverrideComparison> comparisons;
};

// Bad input (exit 2) only for a `dv` that is not one of data.metrics; the
// message lists the valid names.
common::Result<StudyAnalysis> analyse_study(const StudyData& data, analysis::SsType type,
                                            const std::optional<std::string>& dv = std::nullopt);

// Per-participant values (mean over its rows) of a measure in a task, split by
// a predicate on the row; the groups' summaries are filled in.
struct RowFilter {
  std::string metric, task;
};
std::pair<GroupValues, GroupValues> two_groups(const StudyData& data, const RowFilter& filter,
                                               const std::function<int(const StudyRow&)>& group_of);

nlohmann::json to_json(const MeasureAnalysis& a);
nlohmann::json to_json(const OverrideComparison& c);

}  // namespace heritage::study
