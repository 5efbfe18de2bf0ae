// `heritage simulate` end to end on the pilot protocol: a complete and
// analysable database, exports that depend only on the seed (not on --jobs,
// not on being killed and resumed), and the model's mechanisms (ablations).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/math/distributions/students_t.hpp>
#include <boost/random/uniform_int_distribution.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/model.hpp"
#include "study/export/export.hpp"
#include "study/participants/simulate.hpp"
#include "study/participants/trial_runner.hpp"
#include "study/protocol/loader.hpp"
#include "study/protocol/scene_overrides.hpp"
#include "study/store/audit.hpp"
#include "study/store/study_store.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study::participants {
namespace {

class SimulateTest : public testing::HeritageTest {
 protected:
  static std::filesystem::path pilot() { return testing::source_dir() / "protocols/pilot-small.json"; }

  common::Result<SimulateReport> simulate(const std::filesystem::path& db, int participants, std::uint64_t seed,
                                          int jobs) {
    SimulateOptions o;
    o.protocol_path = pilot();
    o.db_path = db;
    o.participants = participants;
    o.seed = seed;
    o.jobs = jobs;
    return simulate_study(o, log());
  }
  // The long CSV export, rendered in memory (no audit row, nothing written).
  static std::string export_csv(const std::filesystem::path& db_path) {
    auto db = store::open_study(db_path, /*read_only=*/true);
    EXPECT_TRUE(db.ok()) << (db.ok() ? "" : db.error().message());
    auto data = load_export_data(*db);
    EXPECT_TRUE(data.ok()) << (data.ok() ? "" : data.error().message());
    return to_csv(long_table(*data));
  }
};

TEST_F(SimulateTest, SmallStudyIsCompleteAndAnalysable) {
  const auto db_path = scratch() / "s.db";
  auto r = simulate(db_path, 12, 11, 2);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r->total_participants, 12);
  EXPECT_EQ(r->completed_now, 12);
  EXPECT_GT(r->ticks, 12u * 20000u);
  auto db = store::open_study(db_path, true);
  ASSERT_TRUE(db.ok());
  auto data = load_export_data(*db);
  ASSERT_TRUE(data.ok());
  ASSERT_EQ(data->participants.size(), 12u);
  int visual = 0;
  for (const auto& p : data->participants) {
    EXPECT_TRUE(p.analysable) << p.code;
    EXPECT_EQ(p.session_state, "complete");
    ASSERT_EQ(p.tasks.size(), 2u);
    for (const auto& t : p.tasks) {
      ASSERT_EQ(t.trials.size(), 1u) << p.code << " " << t.task_id;
      const auto& m = t.trials[0].metrics;
      ASSERT_TRUE(m.count("tct_s")) << t.task_id;
      ASSERT_TRUE(m.count("error_rate_percent"));
      EXPECT_GT(m.at("tct_s").first, 5.0);
      EXPECT_LE(m.at("tct_s").first, 125.0);  // within the pilot's 120 s limit plus the last tick
      for (const char* scale : {"mental", "physical", "temporal", "performance", "effort", "frustration"}) {
        EXPECT_TRUE(t.nasa_tlx.count(scale)) << scale;                       // the rating
        EXPECT_TRUE(t.nasa_tlx.count(std::string("weight_") + scale)) << scale;  // its pairwise weight
      }
      ASSERT_TRUE(t.realism.has_value());
      EXPECT_GE(*t.realism, 1);
      EXPECT_LE(*t.realism, 7);
    }
    for (const auto& [f, level] : p.allocation.arm) visual += level == "visual_only";
  }
  EXPECT_GT(visual, 0);
  EXPECT_LT(visual, 12);
  // Events and telemetry went through the logger.
  auto q = db->prepare("SELECT (SELECT count(*) FROM event), (SELECT count(*) FROM telemetry_chunk), "
                       "(SELECT coalesce(sum(dropped_count), 0) FROM telemetry_chunk)");
  ASSERT_TRUE(q.ok());
  ASSERT_TRUE(*q->step());
  EXPECT_GT(q->column_int(0), 12 * 8);
  EXPECT_GT(q->column_int(1), 12 * 2);
  EXPECT_EQ(q->column_int(2), 0);
  auto audit = store::verify_audit(*db);
  ASSERT_TRUE(audit.ok());
  EXPECT_TRUE(audit->ok());
  EXPECT_TRUE(db->check_integrity().ok());
}

// The protocol's Blinn-Phong sub-arm (the seed's shading ablation: n = 2 of
// the pilot's multimodal arm see Blinn-Phong silk) goes protocol -> scene
// override -> model -> the response model -> Session -> store, and the
// realism ratings read back from the database are lower than the
// physically based (Kajiya-Kay) silk's in the same arm.
TEST_F(SimulateTest, TheBlinnPhongSubArmRatesRealismLowerInTheStore) {
  const auto db_path = scratch() / "s.db";
  ASSERT_TRUE(simulate(db_path, 12, 3, 2).ok());
  auto db = store::open_study(db_path, true);
  ASSERT_TRUE(db.ok());
  auto data = load_export_data(*db);
  ASSERT_TRUE(data.ok());
  std::vector<double> blinn_phong, physically_based;
  for (const auto& p : data->participants) {
    bool multimodal = false;
    for (const auto& [factor, level] : p.allocation.arm) multimodal |= factor == "mode" && level == "multimodal";
    if (!multimodal) continue;
    for (const auto& t : p.tasks) {
      if (t.task_id != "embroidery") continue;
      ASSERT_TRUE(t.realism.has_value()) << p.code;
      EXPECT_TRUE(!t.shader_override || *t.shader_override == "blinn_phong") << *t.shader_override;
      (t.shader_override ? blinn_phong : physically_based).push_back(*t.realism);
    }
  }
  ASSERT_EQ(blinn_phong.size(), 2u);  // the protocol's n
  ASSERT_GE(physically_based.size(), 2u);
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  // The response model puts Blinn-Phong silk 2.4 points below Kajiya-Kay
  // (per-person SD about 0.8); at least one point of that must survive the
  // whole pipeline, and no Blinn-Phong rating may reach the other mean.
  EXPECT_LT(mean(blinn_phong), mean(physically_based) - 1.0)
      << "Blinn-Phong " << mean(blinn_phong) << ", Kajiya-Kay " << mean(physically_based);
  for (double r : blinn_phong) EXPECT_LT(r, mean(physically_based));
}

TEST_F(SimulateTest, ExportDependsOnTheSeedOnly) {
  ASSERT_TRUE(simulate(scratch() / "a.db", 4, 5, 1).ok());
  ASSERT_TRUE(simulate(scratch() / "b.db", 4, 5, 2).ok());
  ASSERT_TRUE(simulate(scratch() / "c.db", 4, 6, 2).ok());
  const std::string a = export_csv(scratch() / "a.db");
  EXPECT_GT(a.size(), 200u);
  EXPECT_EQ(a, export_csv(scratch() / "b.db"));  // --jobs 1 and --jobs 2
  EXPECT_NE(a, export_csv(scratch() / "c.db"));  // another seed
}

TEST_F(SimulateTest, ResumeAfterSigkillGivesTheUninterruptedExport) {
  ASSERT_TRUE(simulate(scratch() / "reference.db", 4, 9, 1).ok());
  const std::string reference = export_csv(scratch() / "reference.db");
  const auto db = scratch() / "killed.db";
  Rng rng = participant_stream(123, 0, 0);
  int kills = 0;
  for (int round = 0; round < 40; ++round) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      common::Log quiet([](const common::LogRecord&) {});
      SimulateOptions o;
      o.protocol_path = pilot();
      o.db_path = db;
      o.participants = 4;
      o.seed = 9;
      auto r = simulate_study(o, quiet);
      ::_exit(r.ok() ? 0 : 3);
    }
    boost::random::uniform_int_distribution<int> delay_ms(5, 400);
    ::usleep(static_cast<useconds_t>(delay_ms(rng)) * 1000);
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (WIFEXITED(status)) {
      ASSERT_EQ(WEXITSTATUS(status), 0) << "the simulation failed after a kill";
      break;  // it finished before the kill
    }
    ++kills;
  }
  // Whatever state the kills left, a final resume completes the study.
  auto r = simulate(db, 4, 9, 1);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_GE(kills, 1);
  EXPECT_EQ(export_csv(db), reference);
  auto open = store::open_study(db, true);
  ASSERT_TRUE(open.ok());
  EXPECT_TRUE(store::verify_audit(*open)->ok());
}

TEST_F(SimulateTest, ADifferentProtocolIsRefusedOnResume) {
  const auto db = scratch() / "s.db";
  ASSERT_TRUE(simulate(db, 2, 1, 1).ok());
  SimulateOptions o;
  o.protocol_path = testing::source_dir() / "protocols/paper-replication.json";
  o.db_path = db;
  auto r = simulate_study(o, log());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().exit_code(), 2);
  EXPECT_NE(r.error().reason.find("is not the protocol"), std::string::npos);
}

// ---- Mechanism, not tuning: switch a mechanism off and the effect follows.

class MechanismTest : public testing::HeritageTest {
 protected:
  void SetUp() override {
    auto p = load_protocol(testing::source_dir() / "protocols/pilot-small.json");
    ASSERT_TRUE(p.ok());
    protocol_ = std::move(p).value();
    auto pop = parse_population(protocol_.simulation, "pilot");
    ASSERT_TRUE(pop.ok());
    population_ = *pop;
    auto scene = scene_for_task(protocol_, *protocol_.find_task("embroidery"), std::nullopt);
    ASSERT_TRUE(scene.ok());
    auto model = engine::Model::build(*scene);
    ASSERT_TRUE(model.ok());
    model_ = std::make_unique<engine::Model>(std::move(model).value());
  }
  struct Means {
    double error_percent = 0, tct_s = 0, mean_error_mm = 0;
  };
  Means run(const Population& pop, bool haptics, int n = 10) {
    Means m;
    for (int i = 0; i < n; ++i) {
      Rng traits = participant_stream(77, static_cast<std::uint64_t>(i), 0);
      TrialSetup setup;
      setup.model = model_.get();
      setup.arm.haptics = haptics;
      setup.arm.stereo = haptics;
      setup.traits = draw_traits(pop, traits);
      Rng rng = participant_stream(77, static_cast<std::uint64_t>(i), 1);
      const TrialOutcome out = run_trial(setup, rng);
      for (const auto& [name, value, unit] : out.metrics) {
        if (name == "error_rate_percent") m.error_percent += value / n;
        if (name == "tct_s") m.tct_s += value / n;
        if (name == "mean_error_mm") m.mean_error_mm += value / n;
      }
    }
    return m;
  }
  Protocol protocol_;
  Population population_;
  std::unique_ptr<engine::Model> model_;
};

// Without force perception the stylus still pushes back, but the participant
// feels neither the contact nor the pop: the hand no longer braces against
// the needle (contact anchoring needs a felt force), so it drifts through the
// whole push as the mouse arm's does, and puncture is judged from a visual
// depth goal under stereo depth noise instead of the pop. The same 16
// participants run all three conditions; every stitch and push draws its
// noise from its own stream (common random numbers), so the conditions
// differ by the mechanism, not by reshuffled draws.
TEST_F(MechanismTest, WithoutHapticDetectionTheMultimodalArmLosesItsAdvantage) {
  const Means felt = run(population_, true, 16);
  Population numb = population_;
  numb.haptic_detection = false;
  const Means unfelt = run(numb, true, 16);
  const Means visual = run(population_, false, 16);
  ASSERT_LT(felt.tct_s, visual.tct_s);
  ASSERT_LT(felt.error_percent, visual.error_percent);
  ASSERT_LT(felt.mean_error_mm, visual.mean_error_mm);
  const auto share = [&](double Means::*m) { return (unfelt.*m - felt.*m) / (visual.*m - felt.*m); };
  // Measured (4 seeds x 16 participants, Release): the error rate moves 28-57 %
  // of the way to the visual arm's, the mean puncture error 44-63 %, TCT +0.4-0.5 s.
  EXPECT_GE(share(&Means::error_percent), 0.25)
      << "error rate: felt " << felt.error_percent << ", unfelt " << unfelt.error_percent << ", visual " << visual.error_percent;
  EXPECT_GE(share(&Means::mean_error_mm), 1.0 / 3.0)
      << "mean error: felt " << felt.mean_error_mm << ", unfelt " << unfelt.mean_error_mm << ", visual " << visual.mean_error_mm;
  EXPECT_LT(unfelt.error_percent, visual.error_percent);  // stereo still beats the monoscopic view
  // Waiting for a visual depth goal instead of the pop makes every push longer;
  // most of the arm's time advantage (fewer camera checks in stereo, a faster
  // push than the wheel) does not depend on force perception.
  EXPECT_GT(unfelt.tct_s, felt.tct_s + 0.2) << "felt " << felt.tct_s << " s, unfelt " << unfelt.tct_s << " s";
  EXPECT_LT(unfelt.tct_s, visual.tct_s);
}

TEST_F(MechanismTest, PerfectDepthPerceptionShrinksTheVisualArmsErrors) {
  const Means noisy = run(population_, false);
  Population sharp = population_;
  sharp.depth_noise_scale = 0.0;
  const Means clear = run(sharp, false);
  EXPECT_LT(clear.mean_error_mm, noisy.mean_error_mm * 0.8);
  EXPECT_LT(clear.tct_s, noisy.tct_s);  // and nobody needs to rotate the camera to check
}


// ---- The replication: the seed's design at N = 120 on the protocol's seed.

namespace replication {

struct Cell {
  std::vector<double> tct, error;
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
double variance(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return s / static_cast<double>(v.size() - 1);
}
// Two-sided Welch p, from Boost's upper tail.
double welch_p(const std::vector<double>& a, const std::vector<double>& b) {
  const double va = variance(a) / static_cast<double>(a.size()), vb = variance(b) / static_cast<double>(b.size());
  const double t = (mean(a) - mean(b)) / std::sqrt(va + vb);
  const double df = (va + vb) * (va + vb) /
                    (va * va / static_cast<double>(a.size() - 1) + vb * vb / static_cast<double>(b.size() - 1));
  return 2.0 * boost::math::cdf(boost::math::complement(boost::math::students_t(df), std::fabs(t)));
}

}  // namespace replication

TEST_F(SimulateTest, ReplicatesTheSeedsEmbroideryEffectsAtN120) {
  using namespace replication;
  SimulateOptions o;
  o.protocol_path = testing::source_dir() / "protocols/paper-replication.json";
  o.db_path = scratch() / "replication.db";
  o.jobs = 2;
  auto r = simulate_study(o, log());
  ASSERT_TRUE(r.ok()) << r.error().message();
  ASSERT_EQ(r->total_participants, 120);
  auto db = store::open_study(o.db_path, true);
  ASSERT_TRUE(db.ok());
  auto data = load_export_data(*db);
  ASSERT_TRUE(data.ok());
  std::map<std::pair<std::string, std::string>, Cell> cells;  // (mode, task) -> values
  std::vector<double> realism_blinn_phong, realism_kajiya_kay;  // multimodal embroidery, from the store
  for (const auto& p : data->participants) {
    std::string mode;
    for (const auto& [f, level] : p.allocation.arm)
      if (f == "mode") mode = level;
    for (const auto& t : p.tasks) {
      ASSERT_EQ(t.trials.size(), 1u);
      cells[{mode, t.task_id}].tct.push_back(t.trials[0].metrics.at("tct_s").first);
      cells[{mode, t.task_id}].error.push_back(t.trials[0].metrics.at("error_rate_percent").first);
      if (mode == "multimodal" && t.task_id == "embroidery" && t.realism)
        (t.shader_override ? realism_blinn_phong : realism_kajiya_kay).push_back(*t.realism);
    }
  }
  const Cell& a = cells[{"visual_only", "embroidery"}];
  const Cell& b = cells[{"multimodal", "embroidery"}];
  ASSERT_GT(a.tct.size(), 50u);
  ASSERT_GT(b.tct.size(), 50u);
  // The seed's Table 1-2 embroidery effects: p < .001, and the improvements within +-25 % of 26.1 % and 59 %.
  EXPECT_LT(welch_p(a.tct, b.tct), 1e-3);
  EXPECT_LT(welch_p(a.error, b.error), 1e-3);
  const double d_tct = (mean(a.tct) - mean(b.tct)) / mean(a.tct) * 100.0;
  const double d_err = (mean(a.error) - mean(b.error)) / mean(a.error) * 100.0;
  EXPECT_NEAR(d_tct, 26.1, 0.25 * 26.1);
  EXPECT_NEAR(d_err, 59.0, 0.25 * 59.0);
  // Mean TCT per cell within 15 % of the seed's.
  const std::map<std::pair<std::string, std::string>, double> seed_tct = {
      {{"visual_only", "glazing"}, 45.2}, {{"multimodal", "glazing"}, 42.1},
      {{"visual_only", "embroidery"}, 88.5}, {{"multimodal", "embroidery"}, 65.4}};
  for (const auto& [cell, seed] : seed_tct) {
    ASSERT_TRUE(cells.count(cell)) << cell.first << " " << cell.second;
    EXPECT_NEAR(mean(cells[cell].tct), seed, 0.15 * seed) << cell.first << " " << cell.second;
  }
  // The protocol's Blinn-Phong sub-arm (n = 20) rates the silk less realistic
  // than the rest of its arm (measured 3.65 vs 5.97).
  ASSERT_EQ(realism_blinn_phong.size(), 20u);
  EXPECT_LT(mean(realism_blinn_phong), mean(realism_kajiya_kay) - 1.5);
  EXPECT_LT(welch_p(realism_blinn_phong, realism_kajiya_kay), 1e-3);
}

}  // namespace
}  // namespace heritage::study::participants
