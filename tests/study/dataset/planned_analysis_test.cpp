// `heritage analyze` with and without a sealed analysis plan, and `heritage
// study preregistration` (issue 17 item 4), on three simulated studies of the
// replication protocol (N = 12 each, with a practice trial per task): one
// with its analysis plan, one with the plan removed, one whose plan names the
// aligned rank transform for two measures (otherwise the same protocol and
// seed, so the same data). Also the servo_overruns exclusion rule on trials
// committed through the session API.
#include <unistd.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "analysis/descriptives.hpp"
#include "analysis/power.hpp"
#include "study/dataset/planned_analysis.hpp"
#include "study/session/trial_metrics.hpp"
#include "study/store/study_store.hpp"
#include "study/store/trial_quality.hpp"
#include "tests/study/support/study_protocol_fixture.hpp"
#include "tests/support/simulated_study.hpp"

namespace heritage::study {
namespace {

constexpr int kParticipants = 12;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class PlannedAnalysisTest : public testing::HeritageTest {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("heritage-plan-" + std::to_string(::getpid()) + "-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
                                      std::to_string(std::hash<std::string>{}(std::filesystem::current_path().string()))));
    std::filesystem::remove_all(*dir_);
    std::filesystem::create_directories(*dir_);
    auto j = testing::replication_json();
    for (auto& t : j["tasks"]) {
      t["practice_trial"] = true;
      t["scene"] = (testing::source_dir() / "protocols" / t["scene"].get<std::string>()).string();
    }
    std::ofstream(*dir_ / "planned.json") << j.dump(2);
    // The same plan with the aligned rank transform as the model of tct_s and mean_error_mm.
    auto art = j;
    for (auto& m : art["analysis_plan"]["primary"])
      if (m["measure"] == "tct_s" || m["measure"] == "mean_error_mm") m["model"] = "art";
    std::ofstream(*dir_ / "art.json") << art.dump(2);
    j.erase("analysis_plan");
    std::ofstream(*dir_ / "unplanned.json") << j.dump(2);
    simulated_ = simulate("planned") && simulate("unplanned") && simulate("art");
  }
  static bool simulate(const std::string& name) {
    const auto r = testing::run_command(testing::heritage_bin().string() + " simulate --protocol " + (*dir_ / (name + ".json")).string() +
                                        " --db " + db(name).string() + " --participants " + std::to_string(kParticipants) +
                                        " --jobs 2");
    if (r.exit_code != 0) std::fprintf(stderr, "%s\n", r.output.c_str());
    return r.exit_code == 0;
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  void SetUp() override { ASSERT_TRUE(simulated_) << "heritage simulate failed"; }

  static std::filesystem::path db(const std::string& name) { return *dir_ / (name + ".db"); }
  static testing::CommandResult heritage(const std::string& args) {
    return testing::run_command(testing::heritage_bin().string() + " " + args);
  }
  static nlohmann::json analyze_json(const std::filesystem::path& file, const std::string& more = "") {
    auto r = heritage("analyze --db " + file.string() + " --format json" + more);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const size_t start = r.output.find('{');  // after what analyze says on stderr (exclusions)
    return nlohmann::json::parse(start == std::string::npos ? r.output : r.output.substr(start), nullptr, false);
  }
  // A copy of the planned study to tamper with.
  std::filesystem::path copy(const std::string& name) {
    const auto to = scratch() / name;
    std::filesystem::copy_file(db("planned"), to);
    return to;
  }
  static std::filesystem::path* dir_;
  static bool simulated_;
};
std::filesystem::path* PlannedAnalysisTest::dir_ = nullptr;
bool PlannedAnalysisTest::simulated_ = false;

const std::set<std::string> kPlannedAnova = {"tct_s", "mean_error_mm", "glaze_cv", "tlx_frustration", "tlx_physical"};

TEST_F(PlannedAnalysisTest, ThePlanIsRunAndEverythingElseIsLabelledExploratory) {
  const auto j = analyze_json(db("planned"));
  ASSERT_TRUE(j["analysis_plan"].is_object()) << j.dump();
  const auto& plan = j["analysis_plan"];
  EXPECT_EQ(plan["sha256"], j["provenance"]["analysis_plan_sha256"]);
  EXPECT_TRUE(plan["sealed"].get<bool>());
  EXPECT_EQ(plan["correction"], "holm");
  std::set<std::string> planned, exploratory;
  for (const auto& a : j["analyses"]) {
    ASSERT_TRUE(a.contains("label")) << a["dv"];
    (a["label"] == kPlannedLabel ? planned : exploratory).insert(a["dv"].get<std::string>());
    if (a["label"] != kPlannedLabel) {
      EXPECT_EQ(a["label"], "exploratory (not in the sealed plan)");
    }
  }
  EXPECT_EQ(planned, kPlannedAnova);
  EXPECT_TRUE(exploratory.count("camera_checks"));
  EXPECT_TRUE(exploratory.count("realism")) << "realism is planned with clmm: its ANOVA is exploratory";
  ASSERT_FALSE(j["comparisons"].empty());
  for (const auto& c : j["comparisons"]) EXPECT_EQ(c["label"], "exploratory (not in the sealed plan)");
  // The planned analyses come first.
  EXPECT_EQ(j["analyses"][0]["label"], kPlannedLabel);
  // realism's planned model is a CLMM on the ratings: fitted and labelled planned, without --models.
  ASSERT_TRUE(j["models"].is_array()) << j.dump();
  ASSERT_EQ(j["models"].size(), 1u);
  EXPECT_EQ(j["models"][0]["dv"], "realism");
  EXPECT_EQ(j["models"][0]["model"], "clmm");
  EXPECT_EQ(j["models"][0]["label"], kPlannedLabel);
  // With --models, the models the plan does not name are exploratory, and the planned one is not fitted twice.
  const auto all = analyze_json(db("planned"), " --models");
  int realism = 0;
  for (const auto& m : all["models"]) {
    if (m["dv"] == "realism") ++realism;
    EXPECT_EQ(m["label"], m["dv"] == "realism" ? "planned" : "exploratory (not in the sealed plan)") << m["dv"];
  }
  EXPECT_EQ(realism, 1);
}

TEST_F(PlannedAnalysisTest, TheCorrectionCoversTheFamilyOfHypothesisTests) {
  const auto j = analyze_json(db("planned"));
  const auto& hs = j["analysis_plan"]["hypotheses"];
  ASSERT_EQ(hs.size(), 7u);
  std::vector<double> p;
  for (const auto& h : hs)
    if (!h["p"].is_null()) p.push_back(h["p"].get<double>());
  ASSERT_EQ(p.size(), 7u);  // every hypothesis is tested, H7 (realism, clmm) by likelihood ratio
  EXPECT_EQ(j["analysis_plan"]["family_size"], 7);
  const auto holm = analysis::holm(p);
  size_t k = 0;
  for (const auto& h : hs) {
    EXPECT_TRUE(h["not_tested"].is_null()) << h.dump();
    EXPECT_NEAR(h["p_adjusted"].get<double>(), holm[k], 1e-12) << h["id"];
    const bool significant = holm[k] < 0.05;
    const bool in_order = h["predicted"] == "two_sided" || h["predicted"] == h["observed"];
    EXPECT_EQ(h["supported"].get<bool>(), significant && in_order) << h.dump();
    ++k;
  }
  // The task-only measures are tested in their task.
  EXPECT_EQ(hs[2]["scope"], "embroidery");
  EXPECT_EQ(hs[3]["scope"], "glazing");
  // H7, a main effect in the crossed CLMM: the LR test of the planned model's
  // lr_tests row for mode (realism ~ mode + material against realism ~ material).
  EXPECT_EQ(hs[6]["id"], "H7");
  EXPECT_EQ(hs[6]["model"], "clmm");
  EXPECT_EQ(hs[6]["test"].get<std::string>().rfind("LR chi2(1) = ", 0), 0u) << hs[6].dump();
  const nlohmann::json* lr = nullptr;
  for (const auto& m : j["models"])
    if (m["dv"] == "realism")
      for (const auto& row : m["lr_tests"])
        if (row["effect"] == "mode") lr = &row;
  ASSERT_NE(lr, nullptr) << j["models"].dump();
  EXPECT_EQ((*lr)["model"], "realism ~ mode + material + (1 | participant)");
  EXPECT_EQ((*lr)["reduced"], "realism ~ material + (1 | participant)");
  EXPECT_EQ(hs[6]["p"], (*lr)["p"]);
  EXPECT_GT((*lr)["chisq"].get<double>(), 0.0);
  // The text report says the family is 7.
  auto text = heritage("analyze --db " + db("planned").string());
  EXPECT_NE(text.output.find("correction holm over the family of 7 hypothesis tests"), std::string::npos) << text.output;
}

TEST_F(PlannedAnalysisTest, APlanNamingArtGetsTheAlignedRankTransform) {
  const auto j = analyze_json(db("art"));
  const auto& hs = j["analysis_plan"]["hypotheses"];
  ASSERT_EQ(hs.size(), 7u);
  EXPECT_EQ(j["analysis_plan"]["family_size"], 7);
  std::map<std::string, nlohmann::json> by_id;
  for (const auto& h : hs) by_id[h["id"].get<std::string>()] = h;
  for (const char* id : {"H1", "H2", "H3"}) {
    SCOPED_TRACE(id);
    const auto& h = by_id[id];
    EXPECT_EQ(h["model"], "art");
    EXPECT_TRUE(h["not_tested"].is_null()) << h.dump();
    ASSERT_TRUE(h["p"].is_number()) << h.dump();
    EXPECT_EQ(h["test"].get<std::string>().rfind("ART F(1, ", 0), 0u) << h.dump();
  }
  EXPECT_EQ(by_id["H1"]["scope"], "all");
  EXPECT_EQ(by_id["H3"]["scope"], "embroidery");
  EXPECT_EQ(by_id["H4"]["model"], "anova");
  EXPECT_EQ(by_id["H1"]["observed"], analyze_json(db("planned"))["analysis_plan"]["hypotheses"][0]["observed"]);
  // The same F as heritage art on the per-participant cells of the export
  // (one counted trial per task: the long export's rows are the cells).
  const auto db_copy = testing::copy_simulated_study(db("art"), scratch() / "db");
  const auto csv = scratch() / "art.csv";
  auto e = heritage("study export --db " + db_copy.string() + " --format csv --out " + csv.string() + " --provenance " + csv.string() + ".provenance.json");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const std::string exported = slurp(csv);
  EXPECT_NE(exported.substr(0, exported.find('\n')).find("servo_overruns"), std::string::npos) << "the export has the quality metric";
  auto cli = [&](const std::string& args) {
    auto r = heritage("art --csv " + csv.string() + " --format json " + args);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(r.output, nullptr, false);
  };
  auto f_of = [](const nlohmann::json& art, const std::string& effect) {
    for (const auto& row : art["anova"])
      if (row["effect"] == effect) return row["F"].get<double>();
    return std::nan("");
  };
  auto test_f = [](const nlohmann::json& h) {
    const std::string t = h["test"];
    return std::stod(t.substr(t.find("= ") + 2));
  };
  const auto mixed = cli("--dv tct_s --subject participant --between mode --within material");
  EXPECT_NEAR(f_of(mixed, "mode"), test_f(by_id["H1"]), 0.005) << mixed.dump();
  EXPECT_NEAR(f_of(mixed, "mode:material"), test_f(by_id["H2"]), 0.005) << mixed.dump();
  for (const auto& row : mixed["anova"])
    if (row["effect"] == "mode") {
      EXPECT_NEAR(row["p"].get<double>(), by_id["H1"]["p"].get<double>(), 1e-12);
    }
}

TEST_F(PlannedAnalysisTest, ExclusionsAreAppliedAndCounted) {
  const auto clean = analyze_json(db("planned"));
  const auto& rules = clean["analysis_plan"]["exclusions"]["rules"];
  ASSERT_EQ(rules.size(), 5u);
  EXPECT_EQ(rules[0]["rule"], "practice_trials");
  EXPECT_EQ(rules[0]["excluded_trials"], 2 * kParticipants);  // one practice trial per task
  EXPECT_EQ(clean["analysis_plan"]["exclusions"]["excluded_trials"], 0);
  // Every simulated trial logs the servo core's count: 0 under the virtual clock, so the rule applies and excludes nothing.
  EXPECT_TRUE(rules[1]["note"].is_null()) << rules[1].dump();
  EXPECT_EQ(rules[1]["excluded_trials"], 0);
  {
    auto store = store::open_study(db("planned"), /*read_only=*/true);
    ASSERT_TRUE(store.ok()) << store.error().message();
    auto trials = store::completed_trial_quality(*store);
    ASSERT_TRUE(trials.ok()) << trials.error().message();
    ASSERT_EQ(trials->size(), 4u * kParticipants);  // a practice and a counted trial per task
    for (const auto& t : *trials) EXPECT_EQ(t.servo_overruns, std::optional<std::int64_t>(0)) << t.code << " " << t.task;
  }
  // A quality metric, not a measure: exported, not analysed.
  for (const auto& a : clean["analyses"]) EXPECT_NE(a["dv"], "servo_overruns");

  // More servo overruns than the plan allows: one trial over the per-trial
  // limit (100), one participant over the per-session limit (1000).
  const auto file = copy("overruns.db");
  testing::raw_sql(file,
                   "UPDATE trial_metric SET value = 150 WHERE name = 'servo_overruns' AND trial_id = (SELECT min(t.id) FROM trial t "
                   "JOIN session s ON s.id = t.session_id WHERE t.practice = 0 AND t.task = 'glazing' AND s.participant_id = 1);"
                   "UPDATE trial_metric SET value = 600 WHERE name = 'servo_overruns' AND trial_id IN (SELECT t.id FROM trial t "
                   "JOIN session s ON s.id = t.session_id WHERE t.practice = 0 AND s.participant_id = 2);");
  const auto j = analyze_json(file);
  const auto& r = j["analysis_plan"]["exclusions"]["rules"][1];
  EXPECT_EQ(r["rule"], "servo_overruns");
  EXPECT_EQ(r["excluded_trials"], 3) << r.dump();  // participant 1's glazing trial, participant 2's two trials
  ASSERT_EQ(r["excluded_participants"].size(), 1u) << r.dump();
  EXPECT_TRUE(r["note"].is_null());
  EXPECT_EQ(j["analysis_plan"]["exclusions"]["excluded_trials"], 3);
  // The mixed tct_s ANOVA lost participant 2 (excluded) and participant 1 (no glazing cell left).
  auto subjects = [](const nlohmann::json& analyses, const std::string& dv) {
    for (const auto& a : analyses)
      if (a["dv"] == dv && a["scope"] == "all") return a["n_subjects"].get<int>();
    return -1;
  };
  EXPECT_EQ(subjects(clean["analyses"], "tct_s"), kParticipants);
  EXPECT_EQ(subjects(j["analyses"], "tct_s"), kParticipants - 2);
  // Participant 2's questionnaire answers go with it.
  EXPECT_EQ(subjects(j["analyses"], "tlx_physical"), kParticipants - 1);
  auto text = heritage("analyze --db " + file.string() + " --dv tct_s");
  EXPECT_NE(text.output.find("leave out 3 counted trial(s) (1 participant(s) whole)"), std::string::npos) << text.output;
}

TEST_F(PlannedAnalysisTest, LabelsAndProvenanceInEveryFormat) {
  struct Case {
    const char* format;
    std::vector<std::string> expect;
  };
  const Case cases[] = {
      {"text", {"[planned] tct_s, mixed ANOVA; the plan: primary measure, model anova", "[exploratory (not in the sealed plan)] camera_checks",
                "[planned] realism, model clmm", "[exploratory (not in the sealed plan)] realism, mixed ANOVA; the plan: secondary measure, model clmm",
                "[exploratory (not in the sealed plan)] the comparisons", "Hypotheses of the sealed plan", "\nProvenance\n  heritage "}},
      {"markdown", {"**planned**: tct_s", "**exploratory (not in the sealed plan)**: camera_checks", "## Provenance", "- analysis plan sha256 "}},
      {"latex", {"\\textbf{planned}: tct\\_s", "\\textbf{exploratory (not in the sealed plan)}: camera\\_checks", "\\paragraph{Provenance}"}},
      {"csv", {"label,planned,tct_s", "label,exploratory (not in the sealed plan),camera_checks", "# analysis plan sha256 "}},
  };
  for (const auto& c : cases) {
    auto r = heritage("analyze --db " + db("planned").string() + " --format " + c.format);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const auto& e : c.expect) EXPECT_NE(r.output.find(e), std::string::npos) << c.format << ": " << e << "\n" << r.output;
  }
  const auto j = analyze_json(db("planned"), " --replication " + testing::reported_summaries().string());
  for (const auto& row : j["replication"]) EXPECT_EQ(row["label"], "exploratory (not in the sealed plan)");
  for (const char* k : {"heritage_version", "git_commit", "protocol_sha256", "analysis_plan_sha256", "seed", "chain_head", "sessions"})
    EXPECT_TRUE(j["provenance"].contains(k)) << k;
  EXPECT_EQ(j["provenance"]["chain_head"]["sha256"].get<std::string>().size(), 64u);
}

TEST_F(PlannedAnalysisTest, OneMeasureOnly) {
  const auto planned = analyze_json(db("planned"), " --dv tct_s");
  for (const auto& a : planned["analyses"]) EXPECT_EQ(a["label"], kPlannedLabel);
  ASSERT_EQ(planned["analysis_plan"]["hypotheses"].size(), 2u);  // H1, H2
  const auto unplanned = analyze_json(db("planned"), " --dv camera_checks");
  for (const auto& a : unplanned["analyses"]) EXPECT_EQ(a["label"], "exploratory (not in the sealed plan)");
  EXPECT_TRUE(unplanned["analysis_plan"]["hypotheses"].empty());
}

TEST_F(PlannedAnalysisTest, WithoutAPlanAnalyzeIsUnchanged) {
  const auto without = analyze_json(db("unplanned"));
  EXPECT_TRUE(without["analysis_plan"].is_null());
  EXPECT_TRUE(without["provenance"]["analysis_plan_sha256"].is_null());
  for (const auto& a : without["analyses"]) EXPECT_FALSE(a.contains("label"));
  for (const auto& c : without["comparisons"]) EXPECT_FALSE(c.contains("label"));
  // The same data: the same analyses, less the labels (the plan excludes nothing here).
  auto with = analyze_json(db("planned"));
  std::map<std::string, nlohmann::json> by_name;
  for (auto a : with["analyses"]) {
    a.erase("label");
    by_name[a["dv"].get<std::string>() + "/" + a["scope"].get<std::string>()] = a;
  }
  ASSERT_EQ(by_name.size(), without["analyses"].size());
  for (const auto& a : without["analyses"]) EXPECT_EQ(a, by_name[a["dv"].get<std::string>() + "/" + a["scope"].get<std::string>()]) << a["dv"];
  auto text = heritage("analyze --db " + db("unplanned").string());
  EXPECT_EQ(text.output.find("planned"), std::string::npos) << "no labels without a plan";
  EXPECT_NE(text.output.find("analysis plan sha256 none"), std::string::npos);
}

TEST_F(PlannedAnalysisTest, ThePreregistrationHasEverySectionAndTheDatabasesHashes) {
  const auto out = scratch() / "prereg.md";
  auto r = heritage("study preregistration --db " + db("planned").string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string doc = slurp(out);
  for (const char* section : {"# Preregistration: ", "## 1. Hypotheses", "## 2. Design", "## 3. Allocation and its seal", "## 4. Measures",
                              "## 5. Analysis plan", "## 6. Exclusion rules", "## 7. Sample size and power", "## 8. Seals",
                              "## 9. Provenance"})
    EXPECT_NE(doc.find(section), std::string::npos) << section;
  for (const char* h : {"**H1**", "**H7**", "Task completion time is shorter"}) EXPECT_NE(doc.find(h), std::string::npos) << h;
  const auto j = analyze_json(db("planned"));
  EXPECT_NE(doc.find("Protocol SHA-256 (the exact bytes of the protocol file): `" + j["provenance"]["protocol_sha256"].get<std::string>()),
            std::string::npos);
  EXPECT_NE(doc.find("Analysis plan SHA-256 (its compact canonical JSON): `" + j["analysis_plan"]["sha256"].get<std::string>()),
            std::string::npos);
  EXPECT_NE(doc.find("Sealed sequence SHA-256: `"), std::string::npos);
  EXPECT_NE(doc.find("block sizes drawn at random from {2, 4, 6}, strata by gender"), std::string::npos);
  EXPECT_NE(doc.find("| `tct_s` | primary | s | glazing, embroidery | anova |"), std::string::npos);
  EXPECT_NE(doc.find("ordinal::clmm(factor(realism, ordered = TRUE) ~ mode * material + (1 | participant)"), std::string::npos);
  EXPECT_NE(doc.find("`servo_overruns`: a trial with more than 100 haptic servo overruns is excluded"), std::string::npos);
  // The power justification is analysis/power.hpp's, for the plan's f.
  auto n = analysis::sample_size_for(analysis::WithinBetweenDesign{2, 2, 0.5, 1.0}, 0.25, 0.05, 0.8);
  ASSERT_TRUE(n.ok());
  EXPECT_NE(doc.find("Cohen's f = 0.25"), std::string::npos);
  EXPECT_NE(doc.find("Within-between interaction (2 groups x 2 measurements, correlation 0.5): N = " + std::to_string(n->total_n)),
            std::string::npos)
      << doc;
  // `study verify --export` recognises the document.
  auto v = heritage("study verify --db " + db("planned").string() + " --export " + out.string());
  EXPECT_EQ(v.exit_code, 0) << v.output;
  // An existing file needs --force and is left as it was.
  std::ofstream(out) << "mine";
  auto again = heritage("study preregistration --db " + db("planned").string() + " --out " + out.string());
  EXPECT_EQ(again.exit_code, 2) << again.output;
  EXPECT_NE(again.output.find("--force"), std::string::npos);
  EXPECT_EQ(slurp(out), "mine");
  auto forced = heritage("study preregistration --db " + db("planned").string() + " --out " + out.string() + " --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_NE(slurp(out).find("## 1. Hypotheses"), std::string::npos);
}

TEST_F(PlannedAnalysisTest, APreregistrationNeedsAPlanAndAStudy) {
  const auto out = scratch() / "none.md";
  auto no_plan = heritage("study preregistration --db " + db("unplanned").string() + " --out " + out.string());
  EXPECT_EQ(no_plan.exit_code, 2) << no_plan.output;
  EXPECT_NE(no_plan.output.find("declares no analysis_plan"), std::string::npos) << no_plan.output;
  auto no_db = heritage("study preregistration --db " + (scratch() / "missing.db").string() + " --out " + out.string());
  EXPECT_EQ(no_db.exit_code, 2) << no_db.output;
  auto no_folder = heritage("study preregistration --db " + db("planned").string() + " --out " + (scratch() / "no/such.md").string());
  EXPECT_EQ(no_folder.exit_code, 2) << no_folder.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(scratch() / "missing.db"));
}

TEST(PValueAdjustment, BonferroniAndBenjaminiHochbergAsR) {
  const std::vector<double> p = {0.01, 0.04, 0.03, 0.2};
  // R: p.adjust(p, "bonferroni"); p.adjust(p, "BH")
  const auto b = analysis::bonferroni(p);
  const auto bh = analysis::benjamini_hochberg(p);
  const std::vector<double> b_r = {0.04, 0.16, 0.12, 0.8}, bh_r = {0.04, 0.0533333333333, 0.0533333333333, 0.2};
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(b[i], b_r[i], 1e-12);
    EXPECT_NEAR(bh[i], bh_r[i], 1e-12);
  }
}

// The servo_overruns rule on trials committed through the session API, as
// the session app and the simulator commit them (trial_metrics.hpp).
class ServoOverrunRule : public testing::StudyDbTest {};

TEST_F(ServoOverrunRule, ATrialWithMoreOverrunsThanThePlanAllowsIsExcluded) {
  make_study(testing::small_protocol_json());  // the replication plan: more than 100 in a trial excludes it
  Session s = enroll_one();
  std::vector<std::pair<std::string, int>> committed;  // task, trial index
  for (int k = 0;; ++k) {
    auto next = s.next();
    ASSERT_TRUE(next.ok()) << next.error().message();
    if (next->kind != NextStep::Kind::trial) break;
    auto t = s.begin_trial(common::virtual_utc(10.0 + 10.0 * k));
    ASSERT_TRUE(t.ok()) << t.error().message();
    // The second counted trial over the limit, the third at it; a practice trial never counts.
    const size_t c = committed.size();
    const std::uint64_t overruns = t->practice ? 500 : c == 1 ? 101 : c == 2 ? 100 : 0;
    ASSERT_TRUE(s.end_trial(*t, {{"tct_s", 40.0 + k, "s"}, servo_overruns_metric(overruns)}, common::virtual_utc(15.0 + 10.0 * k)).ok());
    if (!t->practice) committed.emplace_back(t->task_id, t->trial_index);
  }
  ASSERT_GE(committed.size(), 3u);
  auto plan = read_study_plan(db_path_);
  ASSERT_TRUE(plan.ok()) << plan.error().message();
  ASSERT_TRUE(plan->has_value());
  auto ex = plan_exclusions(db_path_, (*plan)->plan);
  ASSERT_TRUE(ex.ok()) << ex.error().message();
  const RuleCount* rule = nullptr;
  for (const auto& r : ex->rules)
    if (r.kind == ExclusionKind::servo_overruns) rule = &r;
  ASSERT_NE(rule, nullptr);
  EXPECT_EQ(rule->trials, 1);
  EXPECT_TRUE(rule->note.empty()) << rule->note;
  EXPECT_TRUE(rule->participants.empty());  // 201 in the session: under 1000
  ASSERT_EQ(ex->data.trials.size(), 1u);
  const auto& [code, task, index] = *ex->data.trials.begin();
  EXPECT_EQ(code, s.code());
  EXPECT_EQ(task, committed[1].first);
  EXPECT_EQ(index, committed[1].second);
  EXPECT_EQ(ex->excluded_trials, 1);
}

}  // namespace
}  // namespace heritage::study
