// The model each measure of a study calls for (study/dataset/study_models.hpp,
// issue 16): the choice per measure type, the fits on a simulated study
// (tests/study/support/simulated_models_study.hpp: N = 12, two trials per
// task), the protocol's level order, the reasons a model is not fitted, and a
// cross-check with R (lme4, lmerTest, ordinal; skipped without them) of the
// LMM on log tct_s, the binomial GLMM of stitch errors and the CLMM of the
// realism rating, R reading the study's long CSV export.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "study/dataset/study_dataset.hpp"
#include "study/dataset/study_models.hpp"
#include "tests/study/support/simulated_models_study.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study {
namespace {

const MeasureModelFit* find(const std::vector<MeasureModelFit>& fits, const std::string& dv, const std::string& scope) {
  for (const auto& f : fits)
    if (f.dv == dv && f.scope == scope) return &f;
  return nullptr;
}

class StudyModelsTest : public testing::HeritageTest {
 protected:
  void SetUp() override {
    db_ = testing::models_study_db();
    ASSERT_FALSE(db_.empty()) << "heritage simulate failed";
    auto d = load_study_data(db_);
    ASSERT_TRUE(d.ok()) << d.error().message();
    data_ = std::move(*d);
  }
  std::filesystem::path db_;
  StudyData data_;
};

TEST(MeasureModelNames, RoundTrip) {
  for (auto m : {MeasureModel::anova, MeasureModel::lmm, MeasureModel::lmm_log, MeasureModel::glmm_binomial,
                 MeasureModel::glmm_poisson, MeasureModel::clmm, MeasureModel::art}) {
    const auto back = measure_model_named(to_string(m));
    ASSERT_TRUE(back.has_value()) << to_string(m);
    EXPECT_EQ(*back, m);
  }
  EXPECT_EQ(std::string(to_string(MeasureModel::lmm_log)), "lmm_log");
  EXPECT_FALSE(measure_model_named("glmm").has_value());
  EXPECT_FALSE(measure_model_named("").has_value());
}

TEST_F(StudyModelsTest, EachMeasureTypeGetsItsModel) {
  EXPECT_EQ(default_model_for(data_, "tct_s"), MeasureModel::lmm_log);
  EXPECT_EQ(default_model_for(data_, "error_rate_percent"), MeasureModel::glmm_binomial);
  EXPECT_EQ(default_model_for(data_, "realism"), MeasureModel::clmm);
  EXPECT_EQ(default_model_for(data_, "camera_checks"), MeasureModel::glmm_poisson);
  EXPECT_EQ(default_model_for(data_, "retries"), MeasureModel::glmm_poisson);
  EXPECT_EQ(default_model_for(data_, "tlx_raw"), MeasureModel::lmm);
  EXPECT_EQ(default_model_for(data_, "glaze_cv"), MeasureModel::lmm);
  EXPECT_EQ(default_model_for(data_, "mean_error_mm"), MeasureModel::lmm);
  // Trials are the observations: two per participant and task.
  size_t tct_trials = 0;
  for (const auto& t : data_.trials) tct_trials += t.metric == "tct_s" ? 1 : 0;
  EXPECT_EQ(tct_trials, static_cast<size_t>(testing::kModelsStudyParticipants) * 2 * 2);
}

TEST_F(StudyModelsTest, FitsWithTheirFieldsAndTheProtocolsLevelOrder) {
  auto fits = fit_study_models(data_);
  ASSERT_TRUE(fits.ok()) << fits.error().message();
  std::set<std::string> dvs;
  for (const auto& f : *fits) {
    dvs.insert(f.dv);
    EXPECT_EQ(f.model, default_model_for(data_, f.dv)) << f.dv;
    EXPECT_FALSE(f.formula.empty()) << f.dv;
    if (f.not_fitted) {
      EXPECT_FALSE(f.not_fitted->empty());
      EXPECT_TRUE(f.json.is_null()) << f.dv;
      continue;
    }
    const nlohmann::json j = to_json(f);
    SCOPED_TRACE(f.dv + " " + f.scope);
    for (const char* k : {"dv", "scope", "model", "formula", "family", "link", "fixed", "random", "loglik", "aic",
                          "warnings", "levels", "reference_levels"})
      EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["levels"]["mode"], nlohmann::json({"visual_only", "multimodal"}));  // the protocol's order, not sorted
    EXPECT_EQ(j["reference_levels"]["mode"], "visual_only");
    for (const auto& row : j["fixed"]) {
      EXPECT_TRUE(row["estimate"].is_number()) << row.dump();
      EXPECT_GT(row["se"].get<double>(), 0.0) << row.dump();
    }
    EXPECT_TRUE(std::isfinite(j["loglik"].get<double>()));
    EXPECT_FALSE(f.r_call.empty());
    EXPECT_FALSE(f.rendered.at(analysis::Format::text).empty());
  }
  EXPECT_EQ(dvs, std::set<std::string>(data_.metrics.begin(), data_.metrics.end()));

  // Time: LMM on log time, the mode x material design, a random slope (two trials per participant and material).
  const auto* tct = find(*fits, "tct_s", "all");
  ASSERT_NE(tct, nullptr);
  ASSERT_FALSE(tct->not_fitted) << *tct->not_fitted;
  EXPECT_EQ(tct->formula, "log(tct_s) ~ mode + material + mode:material + (material | participant)");
  EXPECT_EQ(tct->json["transform"], "log");
  EXPECT_EQ(tct->json["reml"], true);
  EXPECT_TRUE(tct->json["residual_variance"].get<double>() > 0);
  EXPECT_EQ(tct->json["levels"]["material"], nlohmann::json({"ceramic", "embroidery"}));
  std::vector<std::string> terms;
  for (const auto& r : tct->json["fixed"]) terms.push_back(r["term"]);
  EXPECT_EQ(terms, (std::vector<std::string>{"(Intercept)", "modemultimodal", "materialembroidery",
                                             "modemultimodal:materialembroidery"}));
  EXPECT_EQ(tct->json["anova"].size(), 3u);
  EXPECT_EQ(tct->json["fixed"][1]["df"].is_number(), true);

  // Stitch errors: a binomial GLMM with one row per stitch, in the task that has stitches only.
  const auto* stitches = find(*fits, "error_rate_percent", "embroidery");
  ASSERT_NE(stitches, nullptr);
  ASSERT_FALSE(stitches->not_fitted) << *stitches->not_fitted;
  EXPECT_EQ(stitches->json["family"], "binomial");
  EXPECT_EQ(stitches->json["link"], "logit");
  double stitched = 0;
  for (const auto& t : data_.trials)
    if (t.metric == "stitched" && t.task == "embroidery") stitched += t.value;
  EXPECT_EQ(stitches->json["n_obs"].get<double>(), stitched);
  const auto* glaze_errors = find(*fits, "error_rate_percent", "glazing");
  ASSERT_NE(glaze_errors, nullptr);
  ASSERT_TRUE(glaze_errors->not_fitted);
  EXPECT_NE(glaze_errors->not_fitted->find("no stitch counts"), std::string::npos) << *glaze_errors->not_fitted;

  // The rating: a CLMM with thresholds and a random intercept.
  const auto* realism = find(*fits, "realism", "all");
  ASSERT_NE(realism, nullptr);
  ASSERT_FALSE(realism->not_fitted) << *realism->not_fitted;
  EXPECT_EQ(to_json(*realism)["fit"], "clmm");
  EXPECT_GE(realism->json["thresholds"].size(), 1u);
  EXPECT_EQ(realism->json["random"][0]["group"], "participant");
  EXPECT_EQ(realism->formula, "realism ~ mode + material + mode:material + (1 | participant)");

  // Counts: a Poisson GLMM; a count that never varies says so.
  const auto* checks = find(*fits, "camera_checks", "embroidery");
  ASSERT_NE(checks, nullptr);
  ASSERT_FALSE(checks->not_fitted) << *checks->not_fitted;
  EXPECT_EQ(checks->json["family"], "poisson");
  EXPECT_EQ(checks->json["link"], "log");
  const auto* targets = find(*fits, "targets", "embroidery");
  ASSERT_NE(targets, nullptr);
  ASSERT_TRUE(targets->not_fitted);
  EXPECT_NE(targets->not_fitted->find("no variance"), std::string::npos);

  // Other measures: an LMM on the raw scale.
  const auto* tlx = find(*fits, "tlx_raw", "all");
  ASSERT_NE(tlx, nullptr);
  ASSERT_FALSE(tlx->not_fitted) << *tlx->not_fitted;
  EXPECT_FALSE(tlx->json.contains("transform"));
  EXPECT_EQ(tlx->formula, "tlx_raw ~ mode + material + mode:material + (1 | participant)");  // one rating per task
}

TEST_F(StudyModelsTest, BadMeasureOrModelIsBadInput) {
  auto unknown = fit_measure_model(data_, "no_such", MeasureModel::lmm);
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().kind, common::ErrorKind::bad_input);
  EXPECT_NE(unknown.error().message().find("tct_s"), std::string::npos);  // lists the valid names
  auto anova = fit_measure_model(data_, "tct_s", MeasureModel::anova);
  ASSERT_FALSE(anova.ok());
  EXPECT_EQ(anova.error().kind, common::ErrorKind::bad_input);
  EXPECT_FALSE(fit_study_models(data_, std::string("no_such")).ok());
  // Another model than the default is fitted when asked for: tct_s on the raw scale.
  auto raw = fit_measure_model(data_, "tct_s", MeasureModel::lmm);
  ASSERT_TRUE(raw.ok());
  ASSERT_EQ(raw->size(), 1u);
  EXPECT_EQ(raw->front().formula.rfind("tct_s ~", 0), 0u) << raw->front().formula;
}

// A hand-made study: one trial per participant and task, so a measure of one
// task has one observation per participant, and one arm without variance.
StudyData one_trial_study() {
  StudyData d;
  d.db_file = "hand.db";
  d.design.between = "mode";
  d.design.between_levels = {"visual_only", "multimodal"};
  d.design.within = "material";
  d.design.within_levels = {"ceramic", "embroidery"};
  d.design.tasks = {{"glazing", "ceramic"}, {"embroidery", "embroidery"}};
  for (int p = 0; p < 8; ++p) {
    for (const auto& [task, level] : d.design.tasks) {
      StudyRow r;
      r.participant = "P" + std::to_string(p);
      r.between_level = p % 2 ? "multimodal" : "visual_only";
      r.within_level = level;
      r.task = task;
      r.metric = "tct_s";
      r.unit = "s";
      r.value = 30.0 + 5.0 * p + (task == "embroidery" ? 20.0 + p % 3 : 0.0);
      d.trials.push_back(r);
      d.rows.push_back(r);
      if (task == "embroidery") {
        r.metric = "camera_checks";
        r.unit = "1";
        r.value = p % 4;
        d.trials.push_back(r);
        d.rows.push_back(r);
      }
    }
  }
  d.metrics = {"camera_checks", "tct_s"};
  return d;
}

TEST(StudyModelsReasons, OneObservationPerParticipantIsAReasonNotAnError) {
  const StudyData d = one_trial_study();
  auto counts = fit_measure_model(d, "camera_checks", default_model_for(d, "camera_checks"));
  ASSERT_TRUE(counts.ok()) << counts.error().message();
  ASSERT_EQ(counts->size(), 1u);
  EXPECT_EQ(counts->front().scope, "embroidery");
  ASSERT_TRUE(counts->front().not_fitted);
  EXPECT_NE(counts->front().not_fitted->find("one observation per participant"), std::string::npos);
  // Two tasks give two observations per participant: the random intercept alone (no slope with one trial a level).
  auto tct = fit_measure_model(d, "tct_s", MeasureModel::lmm_log);
  ASSERT_TRUE(tct.ok());
  ASSERT_EQ(tct->size(), 1u);
  ASSERT_FALSE(tct->front().not_fitted) << *tct->front().not_fitted;
  EXPECT_EQ(tct->front().formula, "log(tct_s) ~ mode + material + mode:material + (1 | participant)");
}

TEST(StudyModelsReasons, OneArmIsAReason) {
  StudyData d = one_trial_study();
  for (auto& r : d.trials) r.between_level = "multimodal";
  auto tct = fit_measure_model(d, "tct_s", MeasureModel::lmm_log);
  ASSERT_TRUE(tct.ok());
  ASSERT_TRUE(tct->front().not_fitted);
  EXPECT_NE(tct->front().not_fitted->find("one level"), std::string::npos) << *tct->front().not_fitted;
}

bool have_r() {
  return testing::run_command(
             "Rscript -e 'suppressPackageStartupMessages({library(lme4); library(lmerTest); library(ordinal)})'")
             .exit_code == 0;
}

// Appended to the script `analyze --models --r-script` writes: each fit's
// fixed effects (and thresholds) with their SEs, one tab-separated line each.
constexpr const char* kREpilogue = R"R(
for (k in names(fits)) {
  m <- fits[[k]]
  if (inherits(m, "clmm")) {
    b <- m$beta; th <- m$alpha
    s <- tryCatch(sqrt(diag(vcov(m)))[names(b)], error = function(e) setNames(rep(NA, length(b)), names(b)))
  } else {
    b <- lme4::fixef(m); s <- sqrt(diag(as.matrix(vcov(m)))); th <- NULL
  }
  for (n in names(b)) cat(sprintf("R\t%s\t%s\t%.17g\t%s\n", k, n, b[[n]], format(s[[n]], digits = 17)))
  for (n in names(th)) cat(sprintf("R\t%s\t%s\t%.17g\tNA\n", k, n, th[[n]]))
  cat(sprintf("R\t%s\tlogLik\t%.17g\tNA\n", k, as.numeric(logLik(m))))
}
for (k in names(lr_tests)) cat(sprintf("LR\t%s\t%.17g\t%.17g\n", k, lr_tests[[k]]$LR.stat[2], lr_tests[[k]]$`Pr(>Chisq)`[2]))
)R";

// R's optimizers stop at their own tolerances (lmer's and glmer's BOBYQA,
// clmm's nlminb); Heritage's are tighter. The LMM and the binomial GLMM agree
// to 1e-4 relative in the estimates and 1e-3 in the SEs. The CLMM of 12
// participants has a flat likelihood (a large participant sd): nlminb stops
// with a gradient of ~5e-6 where Heritage's is ~1e-10, 2e-6 lower in log
// likelihood and up to 2e-4 away in the estimates, so there the estimates
// are held to 1e-3 and Heritage's log likelihood must be at least R's.
TEST_F(StudyModelsTest, AgreesWithROnTheExportedCsv) {
  if (!have_r()) GTEST_SKIP() << "Rscript with lme4, lmerTest and ordinal not found";
  const auto csv = scratch() / "study.csv";
  const auto script = scratch() / "models.R";
  const auto db = testing::copy_simulated_study(db_, scratch() / "db");  // an export writes its audit row
  auto r = testing::run_command(testing::heritage_bin().string() + " study export --db " + db.string() +
                                " --format csv --out " + csv.string() + " --provenance " + csv.string() + ".provenance.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = testing::run_command(testing::heritage_bin().string() + " analyze --db " + db_.string() +
                           " --models --format json --r-script " + script.string() + " > " +
                           (scratch() / "analysis.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(scratch() / "analysis.json");
  const nlohmann::json analysis = nlohmann::json::parse(in);
  std::ofstream(script, std::ios::app) << kREpilogue;
  r = testing::run_command("Rscript " + script.string() + " " + csv.string() + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::map<std::string, std::pair<double, double>> in_r;  // "dv scope|term" -> estimate, se
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("R\t", 0) != 0) continue;
    std::istringstream f(line.substr(2));
    std::string key, term, est, se;
    std::getline(f, key, '\t');
    std::getline(f, term, '\t');
    std::getline(f, est, '\t');
    std::getline(f, se, '\t');
    in_r[key + "|" + term] = {std::stod(est), se == "NA" ? std::nan("") : std::stod(se)};
  }
  int compared = 0;
  for (const auto& m : analysis["models"]) {
    const std::string key = m["dv"].get<std::string>() + " " + m["scope"].get<std::string>();
    if (key != "tct_s all" && key != "error_rate_percent embroidery" && key != "realism all") continue;
    SCOPED_TRACE(key);
    ASSERT_FALSE(m.contains("not_fitted"));
    const bool ordinal = m.contains("thresholds");
    const double est_tol = ordinal ? 1e-3 : 1e-4;
    const auto ll = in_r.find(key + "|logLik");
    ASSERT_NE(ll, in_r.end());
    if (ordinal) {
      EXPECT_GE(m["loglik"].get<double>(), ll->second.first - 1e-9);
    } else {
      EXPECT_NEAR(m["loglik"].get<double>(), ll->second.first, 1e-6 * std::abs(ll->second.first));
    }
    std::vector<nlohmann::json> rows(m["fixed"].begin(), m["fixed"].end());
    if (m.contains("thresholds")) rows.insert(rows.end(), m["thresholds"].begin(), m["thresholds"].end());
    for (const auto& row : rows) {
      const std::string term = row["term"];
      const auto it = in_r.find(key + "|" + term);
      ASSERT_NE(it, in_r.end()) << term << " is not in R's fit:\n" << r.output;
      const double est = row["estimate"], r_est = it->second.first;
      EXPECT_NEAR(est, r_est, est_tol * std::max(std::abs(r_est), 1e-2)) << term;
      if (std::isfinite(it->second.second)) {
        EXPECT_NEAR(row["se"].get<double>() / it->second.second, 1.0, 1e-3) << term;
      }
      ++compared;
    }
  }
  EXPECT_GE(compared, 4 + 2 + 3 + 1);  // every term of the three models
  // The likelihood-ratio tests of the CLMM's terms (anova(m0, m1) in R). Each
  // of R's fits stops within a few 1e-6 of its optimum in log likelihood
  // (nlminb at gradTol = 1e-10, on this flat likelihood), Heritage's closer:
  // the LR statistics agree to 1e-4, the p-values to 1e-3 relative.
  std::map<std::string, std::pair<double, double>> lr_in_r;  // "dv scope term" -> LR, p
  std::istringstream lr_lines(r.output);
  for (std::string line; std::getline(lr_lines, line);) {
    if (line.rfind("LR\t", 0) != 0) continue;
    std::istringstream f(line.substr(3));
    std::string key, chisq, p;
    std::getline(f, key, '\t');
    std::getline(f, chisq, '\t');
    std::getline(f, p, '\t');
    lr_in_r[key] = {std::stod(chisq), std::stod(p)};
  }
  int tests = 0;
  for (const auto& m : analysis["models"]) {
    if (m["dv"] != "realism" || m["scope"] != "all") continue;
    ASSERT_TRUE(m["lr_tests"].is_array()) << m.dump();
    for (const auto& t : m["lr_tests"]) {
      const std::string key = "realism all " + t["effect"].get<std::string>();
      const auto it = lr_in_r.find(key);
      ASSERT_NE(it, lr_in_r.end()) << key << "\n" << r.output;
      EXPECT_NEAR(t["chisq"].get<double>(), it->second.first, 1e-4) << key;
      EXPECT_NEAR(t["p"].get<double>() / it->second.second, 1.0, 1e-3) << key;
      ++tests;
    }
  }
  EXPECT_EQ(tests, 3);  // mode, material, mode:material
}

}  // namespace
}  // namespace heritage::study
