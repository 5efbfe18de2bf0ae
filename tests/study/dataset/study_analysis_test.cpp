// Every analysis `heritage analyze` makes of a simulated paper-replication
// study, the override comparison, the replication table and the JSON
// contract, on the seed's N = 120. The study is simulated once per build of
// the heritage executable and shared by the tests' processes
// (tests/support/simulated_study.hpp); each process works on its own copy,
// because an export appends an audit row.
#include <unistd.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "analysis/descriptives.hpp"
#include "study/dataset/replication.hpp"
#include "study/dataset/study_analysis.hpp"
#include "study/dataset/study_dataset.hpp"
#include "tests/support/fixture.hpp"
#include "tests/support/simulated_study.hpp"

namespace heritage::study {
namespace {

constexpr int kParticipants = 120;

class SimulatedStudyTest : public testing::HeritageTest {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("heritage-analysis-" + std::to_string(::getpid()) + "-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                      "-" + std::to_string(std::hash<std::string>{}(std::filesystem::current_path().string()))));
    std::filesystem::remove_all(*dir_);
    std::filesystem::create_directories(*dir_);
    const auto cached = testing::simulated_study_db({"paper-replication-n120", kParticipants, {}});
    simulated_ = !cached.empty();
    if (simulated_) testing::copy_simulated_study(cached, *dir_);
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  void SetUp() override { ASSERT_TRUE(simulated_) << "heritage simulate failed"; }

  static std::filesystem::path db() { return *dir_ / "study.db"; }
  static std::string heritage(const std::string& args) { return testing::heritage_bin().string() + " " + args; }

  static StudyData data() {
    auto d = load_study_data(db());
    EXPECT_TRUE(d.ok()) << d.error().message();
    return *d;
  }
  static const MeasureAnalysis* find(const StudyAnalysis& a, const std::string& dv, const std::string& scope) {
    for (const auto& m : a.analyses)
      if (m.dv == dv && m.scope == scope) return &m;
    return nullptr;
  }

  static std::filesystem::path* dir_;
  static bool simulated_;
};
std::filesystem::path* SimulatedStudyTest::dir_ = nullptr;
bool SimulatedStudyTest::simulated_ = false;

TEST_F(SimulatedStudyTest, EveryMeasureIsAnalysedOrSaysWhyNot) {
  const StudyData d = data();
  auto a = analyse_study(d, analysis::SsType::type3);
  ASSERT_TRUE(a.ok()) << a.error().message();
  std::set<std::string> seen;
  for (const auto& m : a->analyses) {
    seen.insert(m.dv);
    if (m.not_analysed) {
      EXPECT_FALSE(m.not_analysed->empty());
      continue;
    }
    ASSERT_TRUE(m.output.has_value()) << m.dv;
    EXPECT_EQ(m.output->anova.n_subjects, static_cast<size_t>(kParticipants)) << m.dv << " " << m.scope;
    for (const auto& e : m.output->anova.effects) {
      EXPECT_TRUE(std::isfinite(e.F)) << m.dv << " " << e.name;
      EXPECT_GT(e.p.p, 0.0) << m.dv << " " << e.name;
    }
  }
  EXPECT_EQ(seen, std::set<std::string>(d.metrics.begin(), d.metrics.end()));
  // Measured in both tasks: the mixed ANOVA with R-style effect names.
  for (const char* dv : {"tct_s", "error_rate_percent", "realism", "tlx_raw", "tlx_weighted", "tlx_mental", "tlx_physical",
                         "tlx_temporal", "tlx_performance", "tlx_effort", "tlx_frustration"}) {
    const auto* m = find(*a, dv, "all");
    ASSERT_NE(m, nullptr) << dv;
    ASSERT_TRUE(m->output) << dv << ": " << m->not_analysed.value_or("");
    EXPECT_EQ(m->design, "mixed") << dv;
    ASSERT_EQ(m->output->anova.effects.size(), 3u) << dv;
    EXPECT_EQ(m->output->anova.effects[2].name, "mode:material");
    ASSERT_TRUE(m->output->simple.has_value()) << dv;
    EXPECT_EQ(m->output->simple->size(), 2u) << dv;  // per task: Welch t and Hedges' g
  }
  // Constant counts cannot be analysed, and say so.
  const auto* targets = find(*a, "targets", "embroidery");
  ASSERT_NE(targets, nullptr);
  ASSERT_TRUE(targets->not_analysed.has_value());
  EXPECT_NE(targets->not_analysed->find("no variance"), std::string::npos) << *targets->not_analysed;
}

TEST_F(SimulatedStudyTest, SingleTaskMetricsGetTheBetweenAnalysisWithWelchAndHedgesG) {
  const StudyData d = data();
  auto a = analyse_study(d, analysis::SsType::type3);
  ASSERT_TRUE(a.ok());
  const std::vector<std::pair<std::string, std::string>> single = {
      {"glaze_cv", "glazing"},       {"coverage_percent", "glazing"}, {"mean_thickness_um", "glazing"},
      {"mean_error_mm", "embroidery"}, {"max_error_mm", "embroidery"}, {"camera_checks", "embroidery"},
      {"retries", "embroidery"}};
  for (const auto& [dv, task] : single) {
    EXPECT_EQ(find(*a, dv, "all"), nullptr) << dv;
    const auto* m = find(*a, dv, task);
    ASSERT_NE(m, nullptr) << dv;
    if (m->not_analysed) {
      EXPECT_EQ(dv, "retries") << *m->not_analysed;  // every simulated participant finishes without a retry
      continue;
    }
    EXPECT_EQ(m->design, "between") << dv;
    const auto& out = *m->output;
    ASSERT_EQ(out.anova.effects.size(), 1u);
    EXPECT_EQ(out.anova.effects[0].name, "mode");
    ASSERT_TRUE(out.welch.has_value()) << dv;
    // The one-way F of two groups is the pooled (Student) t squared.
    const auto& c1 = out.descriptives.cells[0];
    const auto& c2 = out.descriptives.cells[1];
    EXPECT_EQ(c1.levels[0], "visual_only");
    const auto student = analysis::student_t_test(static_cast<double>(c1.n), c1.mean, c1.sd, static_cast<double>(c2.n),
                                                  c2.mean, c2.sd);
    EXPECT_NEAR(out.anova.effects[0].F, student.t * student.t, 1e-9 * out.anova.effects[0].F) << dv;
    EXPECT_NEAR(out.welch->test.mean_difference, c1.mean - c2.mean, 1e-12 * std::fabs(c1.mean) + 1e-15);
    EXPECT_TRUE(std::isfinite(out.welch->test.effect.g)) << dv;
    EXPECT_LT(out.welch->test.effect.ci_low, out.welch->test.effect.g);
  }
}

TEST_F(SimulatedStudyTest, TlxIsReportedOnZeroToHundredAndTheSeedsZeroToTen) {
  auto r = testing::run_command(heritage("analyze --db " + db().string() + " --dv tlx_frustration --format json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["analyses"].size(), 1u);
  const auto& a = j["analyses"][0];
  EXPECT_EQ(a["dv"], "tlx_frustration");
  EXPECT_EQ(a["scope"], "all");
  EXPECT_EQ(a["design"], "mixed");
  EXPECT_EQ(a["scale"], "0-100");
  const auto& c100 = a["descriptives"]["cells"];
  const auto& c10 = a["descriptives_0_10"]["cells"];
  ASSERT_EQ(c100.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(c10[i]["mean"].get<double>(), c100[i]["mean"].get<double>() / 10.0, 1e-12);
    EXPECT_LE(c100[i]["mean"].get<double>(), 100.0);
  }
  auto text = testing::run_command(heritage("analyze --db " + db().string() + " --dv realism"));
  ASSERT_EQ(text.exit_code, 0) << text.output;
  EXPECT_NE(text.output.find("Mixed ANOVA of realism"), std::string::npos);
  EXPECT_NE(text.output.find("material=embroidery"), std::string::npos) << "realism per task";
}

TEST_F(SimulatedStudyTest, TheAblationSubArmIsComparedWithTheRestOfItsArm) {
  const StudyData d = data();
  auto a = analyse_study(d, analysis::SsType::type3);
  ASSERT_TRUE(a.ok());
  std::set<std::string> ablation, rest;
  for (const auto& r : d.rows) {
    if (r.between_level != "multimodal") continue;
    (r.sub_arm == std::optional<std::string>("blinn_phong_ablation") ? ablation : rest).insert(r.participant);
  }
  ASSERT_FALSE(ablation.empty());
  std::set<std::string> dvs;
  for (const auto& c : a->comparisons) {
    EXPECT_EQ(c.override_name, "blinn_phong_ablation");
    EXPECT_EQ(c.scope, "embroidery");
    dvs.insert(c.dv);
    EXPECT_EQ(c.subset.summary.n, ablation.size());
    EXPECT_EQ(c.rest.summary.n, rest.size());
    const auto w = analysis::welch_t_test(static_cast<double>(c.rest.summary.n), c.rest.summary.mean, c.rest.summary.sd,
                                          static_cast<double>(c.subset.summary.n), c.subset.summary.mean,
                                          c.subset.summary.sd);
    EXPECT_DOUBLE_EQ(c.welch.t, w.t);
    EXPECT_GT(c.rank.p.p, 0.0);
    EXPECT_LE(c.rank.p.p, 1.0);
    if (c.dv == "realism") {
      EXPECT_GT(c.rest.summary.mean, c.subset.summary.mean) << "Kajiya-Kay silk looks more real than Blinn-Phong";
      EXPECT_LT(c.welch.p.p, 0.05);
    }
  }
  EXPECT_EQ(dvs, (std::set<std::string>{"realism", "tct_s"}));
}

TEST_F(SimulatedStudyTest, JsonContractAndUnknownMeasure) {
  auto r = testing::run_command(heritage("analyze --db " + db().string() + " --format json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_TRUE(j["analyses"].is_array());
  ASSERT_TRUE(j["comparisons"].is_array());
  std::set<std::string> names;
  for (const auto& a : j["analyses"]) {
    names.insert(a["dv"].get<std::string>());
    for (const char* k : {"dv", "scope", "design", "effects"}) EXPECT_TRUE(a.contains(k)) << k;
    for (const auto& e : a["effects"])
      for (const char* k : {"effect", "df1", "df2", "ss", "ms", "F", "p", "partial_eta_sq", "ges"}) EXPECT_TRUE(e.contains(k)) << k;
    if (a["design"] == "between" && a["analysed"] == true) {
      for (const char* k : {"t", "df", "p", "hedges_g"}) EXPECT_TRUE(a["welch"].contains(k)) << a["dv"];
    }
  }
  for (const auto& c : j["comparisons"])
    for (const char* k : {"dv", "scope", "groups", "welch", "rank_test"}) EXPECT_TRUE(c.contains(k)) << k;
  EXPECT_EQ(j["comparisons"][0]["rank_test"]["name"], "Brunner-Munzel");
  // Every name of the default run is accepted by --dv.
  for (const auto& n : names) {
    auto one = testing::run_command(heritage("analyze --db " + db().string() + " --format json --dv " + n));
    ASSERT_EQ(one.exit_code, 0) << n << ": " << one.output;
    const auto parsed = nlohmann::json::parse(one.output);
    for (const auto& a : parsed["analyses"]) EXPECT_EQ(a["dv"], n);
  }
  auto bad = testing::run_command(heritage("analyze --db " + db().string() + " --dv tlx_nonsense"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("valid names: "), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("tlx_frustration"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("glaze_cv"), std::string::npos) << bad.output;
}

TEST_F(SimulatedStudyTest, ReplicationTableNamesEachClaimsSource) {
  const auto reported = testing::reported_summaries().string();
  auto r = testing::run_command(heritage("analyze --db " + db().string() + " --dv tct_s --format json --replication " + reported));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = nlohmann::json::parse(r.output)["replication"];
  ASSERT_EQ(rows.size(), 7u);
  std::map<std::string, std::string> source;
  for (const auto& row : rows) {
    for (const char* k : {"measure", "reported", "simulated", "p", "holds", "source"}) EXPECT_TRUE(row.contains(k)) << k;
    source[row["measure"].get<std::string>() + "/" + row["task"].get<std::string>()] = row["source"];
    EXPECT_TRUE(row["simulated"][0].is_number()) << row.dump();
  }
  EXPECT_EQ(source["tct_s/embroidery"], "emergent");
  EXPECT_EQ(source["realism/embroidery"], "set:answer_realism");
  EXPECT_EQ(source["tlx_frustration/embroidery"], "set:answer_tlx");
  auto text = testing::run_command(heritage("analyze --db " + db().string() + " --dv tct_s --replication " + reported));
  ASSERT_EQ(text.exit_code, 0);
  EXPECT_NE(text.output.find("set:answer_realism"), std::string::npos);
  auto bad = testing::run_command(heritage("analyze --db " + db().string() + " --replication " + db().string()));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
}

TEST_F(SimulatedStudyTest, ExportWritesOnlyWhatItIsNamed) {
  const auto out = scratch() / "study.csv";
  const std::string export_csv = "study export --db " + db().string() + " --format csv --out " + out.string();
  const std::string provenance = " --provenance " + (scratch() / "prov.json").string();
  auto files = [&] {
    std::set<std::string> names;
    for (const auto& f : std::filesystem::directory_iterator(scratch()))
      if (f.is_regular_file()) names.insert(f.path().filename().string());
    return names;
  };
  // The provenance has a file of its own, which the user names too.
  auto unnamed = testing::run_command(heritage(export_csv));
  EXPECT_EQ(unnamed.exit_code, 2) << unnamed.output;
  EXPECT_NE(unnamed.output.find("--provenance"), std::string::npos) << unnamed.output;
  EXPECT_TRUE(files().empty()) << "nothing written on bad input";
  auto e = testing::run_command(heritage(export_csv + provenance));
  ASSERT_EQ(e.exit_code, 0) << e.output;
  EXPECT_EQ(files(), (std::set<std::string>{"study.csv", "prov.json"})) << "only the two named files";
  auto again = testing::run_command(heritage(export_csv + provenance));
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find("--force"), std::string::npos);
  const auto script = scratch() / "check.R";
  auto with_r = testing::run_command(heritage(export_csv + provenance + " --force --r-script " + script.string()));
  ASSERT_EQ(with_r.exit_code, 0) << with_r.output;
  EXPECT_EQ(files(), (std::set<std::string>{"study.csv", "prov.json", "check.R"}));
  std::ifstream in(script);
  const std::string r_text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(r_text.find("study.csv"), std::string::npos);
  const std::string other = "study export --db " + db().string() + " --format csv --out " + (scratch() / "other.csv").string() +
                            " --provenance " + (scratch() / "other.json").string();
  auto r_again = testing::run_command(heritage(other + " --r-script " + script.string()));
  EXPECT_EQ(r_again.exit_code, 2) << r_again.output;
  auto r_same = testing::run_command(heritage(other + " --r-script " + (scratch() / "other.csv").string()));
  EXPECT_EQ(r_same.exit_code, 2) << r_same.output;
  auto json_r = testing::run_command(heritage("study export --db " + db().string() + " --format json --out " +
                                              (scratch() / "x.json").string() + provenance + "2 --r-script " +
                                              (scratch() / "y.R").string()));
  EXPECT_EQ(json_r.exit_code, 2);
  EXPECT_EQ(files(), (std::set<std::string>{"study.csv", "prov.json", "check.R"})) << "nothing written on bad input";
}

}  // namespace
}  // namespace heritage::study
