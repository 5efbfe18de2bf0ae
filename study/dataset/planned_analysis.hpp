// `heritage analyze` with a study's sealed analysis plan (issue 17 item 4;
// the plan: study/protocol/analysis_plan.hpp). The plan's exclusion rules
// are applied to the data first, with a count of what each rule excluded and
// why; then every analysis analyse_study() makes is run on what is left and
// labelled: "planned" when the plan analyses that measure with the model
// that produced it (the ANOVA here; a planned mixed model is fitted with
// study_models.hpp and is planned too), else "exploratory (not in the sealed plan)" (every other
// measure, the override comparisons, the replication table). The hypotheses
// are tested in their measure's planned analysis, and the plan's
// multiple-comparison correction is applied over that family of tests (one
// test per hypothesis and scope). Without a plan nothing is excluded or
// labelled: analyze behaves as before.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/distributions.hpp"
#include "common/result.hpp"
#include "study/dataset/study_analysis.hpp"
#include "study/dataset/study_dataset.hpp"
#include "study/dataset/study_models.hpp"
#include "study/protocol/analysis_plan.hpp"

namespace heritage::study {

inline constexpr const char* kPlannedLabel = "planned";
inline constexpr const char* kExploratoryLabel = "exploratory (not in the sealed plan)";

// A study's plan as its protocol snapshot holds it, with its seal.
struct StudyPlan {
  AnalysisPlan plan;
  std::string sha256;      // of the plan as stored (= the seal's when it holds)
  bool sealed = false;     // a seal row exists (a study from before schema 5 has none)
};
// Empty when the protocol declares no plan. Failure (exit 1) when the plan
// no longer matches its seal (`study verify` names the table and column).
common::Result<std::optional<StudyPlan>> read_study_plan(const std::filesystem::path& db);

struct RuleCount {
  ExclusionKind kind = ExclusionKind::practice_trials;
  std::string description;   // the rule (ExclusionRule::describe)
  int trials = 0;            // completed trials it excludes (a trial two rules exclude counts in both)
  std::vector<std::string> participants;  // codes it excludes whole
  std::string note;          // e.g. that no trial records servo overruns
};

struct PlanExclusions {
  DataExclusions data;       // what load_study_data leaves out
  std::vector<RuleCount> rules;  // plan order
  int completed_trials = 0;  // completed trials in the database, practice ones included
  int excluded_trials = 0;   // distinct counted trials excluded by some rule (not counting practice trials)
};
common::Result<PlanExclusions> plan_exclusions(const std::filesystem::path& db, const AnalysisPlan& plan);

struct HypothesisTest {
  Hypothesis hypothesis;
  std::string scope = "all";     // the measure's analysis: "all" or a task id
  std::string model;             // as the plan names it
  std::optional<std::string> test;           // e.g. "F(1, 38) = 12.30"
  std::optional<analysis::PValue> p;         // two-sided
  std::optional<double> p_adjusted;          // after the plan's correction over the family
  std::optional<std::string> observed;       // "LOW < HIGH" of the marginal means of the effect's factor
  std::optional<bool> supported;             // p_adjusted < alpha and, when predicted, in the predicted direction
  std::optional<std::string> not_tested;     // why there is no test
};

struct PlannedStudyAnalysis {
  std::optional<StudyPlan> plan;       // empty: the protocol has none
  PlanExclusions exclusions;           // empty without a plan
  StudyData data;                      // after the exclusions
  StudyAnalysis analysis;              // every analysis, on data
  std::vector<MeasureModelFit> fits;   // the plan's mixed models (study_models.hpp), on the trials of data
  std::vector<HypothesisTest> hypotheses;  // the family the correction covers
  size_t family_size = 0;              // tests with a p-value
};

// The whole of analyze's computation. `dv`: one measure only (bad input when
// the database lacks it); the hypotheses are then those about that measure.
common::Result<PlannedStudyAnalysis> analyse_with_plan(const std::filesystem::path& db, analysis::SsType type,
                                                       const std::optional<std::string>& dv);

// The label of an analysis: planned, exploratory, or "" without a plan.
std::string label_of(const PlannedStudyAnalysis& a, const MeasureAnalysis& m);
std::string exploratory_label(const PlannedStudyAnalysis& a);  // kExploratoryLabel, or "" without a plan

// {"sha256", "sealed", "alpha", "correction", "family_size", "plan": to_json(plan),
//  "exclusions": {"completed_trials", "excluded_trials", "rules": [...]}, "hypotheses": [...]}; null without a plan.
nlohmann::json plan_json(const PlannedStudyAnalysis& a);

}  // namespace heritage::study
