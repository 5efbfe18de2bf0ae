// `heritage power-sim` end to end on the pilot protocol (tiny runs): the
// result is byte-identical for any --jobs, MPI rank count and sharding, a
// shard killed with SIGKILL resumes from its checkpoint to the same result,
// bad input exits 2 and writes nothing; and the validation mode's simulated
// power agrees with the noncentral F within the binomial error of R
// replicates.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/math/distributions/binomial.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "analysis/power.hpp"
#include "study/power/normal_model.hpp"
#include "study/power/power_sim.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study::power {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string pilot() { return (testing::source_dir() / "protocols/pilot-small.json").string(); }

// The run every determinism test reproduces: 2 sample sizes x 2 replicates.
std::string run_args(const std::filesystem::path& out) {
  return " power-sim --protocol " + pilot() + " --participants 6,8 --replicates 2 --seed 5 --out " + out.string();
}

class PowerSimTest : public testing::HeritageTest {
 protected:
  static testing::CommandResult heritage(const std::string& args) {
    return testing::run_command(testing::heritage_bin().string() + args + " 2>&1");
  }
  // The serial run's JSON, computed once for the suite.
  static const std::string& serial() {
    static const std::string text = [] {
      const auto dir = std::filesystem::temp_directory_path() / ("heritage-power-serial-" + std::to_string(::getpid()));
      std::filesystem::create_directories(dir);
      auto r = heritage(run_args(dir / "serial.json") + " --jobs 1");
      EXPECT_EQ(r.exit_code, 0) << r.output;
      std::string t = slurp(dir / "serial.json");
      std::filesystem::remove_all(dir);
      return t;
    }();
    return text;
  }
};

TEST_F(PowerSimTest, SerialRunHasPowerPerEffectAndCell) {
  const auto j = nlohmann::json::parse(serial());
  EXPECT_EQ(j["format"], "heritage-power-sim");
  EXPECT_EQ(j["identity"]["mode"], "mechanistic");
  EXPECT_EQ(j["identity"]["fast_path"]["telemetry"], "not sampled, not stored");
  ASSERT_EQ(j["cells"].size(), 2u);
  ASSERT_FALSE(j["identity"]["effects"].empty());
  for (const auto& cell : j["cells"]) {
    ASSERT_EQ(cell["effects"].size(), j["identity"]["effects"].size());
    for (const auto& e : cell["effects"]) {
      EXPECT_EQ(e["replicates"], 2);
      const double power = e["power"];
      EXPECT_GE(power, e["power_ci95"][0].get<double>());
      EXPECT_LE(power, e["power_ci95"][1].get<double>());
      EXPECT_GT(e["power_ci95"][1].get<double>(), e["power_ci95"][0].get<double>());
    }
    EXPECT_GT(cell["simulated_s_per_replicate"].get<double>(), 0.0);
  }
}

TEST_F(PowerSimTest, JobsDoNotChangeTheResult) {
  auto r = heritage(run_args(scratch() / "j2.json") + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(slurp(scratch() / "j2.json"), serial());
  EXPECT_TRUE(std::filesystem::exists(scratch() / "j2.svg"));
  EXPECT_FALSE(std::filesystem::exists(scratch() / "j2.json.checkpoint"));
}

TEST_F(PowerSimTest, ThreeShardsMergedEqualTheSerialRun) {
  std::string files;
  for (int i = 0; i < 3; ++i) {
    const auto shard = scratch() / ("shard" + std::to_string(i) + ".json");
    auto r = heritage(run_args(shard) + " --shard " + std::to_string(i) + "/3");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    files += " " + shard.string();
  }
  auto m = heritage(" power-sim merge" + files + " --out " + (scratch() / "merged.json").string());
  ASSERT_EQ(m.exit_code, 0) << m.output;
  EXPECT_EQ(slurp(scratch() / "merged.json"), serial());
}

#ifdef HERITAGE_TEST_MPIRUN
TEST_F(PowerSimTest, MpiRanksGiveTheSerialResult) {
  for (int ranks : {2, 3}) {
    const auto out = scratch() / ("mpi" + std::to_string(ranks) + ".json");
    // Open MPI refuses root without the flag (CI containers run as root); its
    // own allocations are not ours to leak-check.
    const std::string cmd = std::string(HERITAGE_TEST_MPIRUN) + " --oversubscribe" +
                            (::geteuid() == 0 ? " --allow-run-as-root" : "") + " -x ASAN_OPTIONS=detect_leaks=0 -np " +
                            std::to_string(ranks) + " " + testing::heritage_bin().string() + run_args(out) + " 2>&1";
    auto r = testing::run_command(cmd);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(slurp(out), serial()) << ranks << " ranks";
    // Every rank's checkpoint is removed once the result is written.
    for (const auto& f : std::filesystem::directory_iterator(scratch()))
      EXPECT_EQ(f.path().filename().string().find("checkpoint"), std::string::npos) << f.path();
  }
}
#endif

TEST_F(PowerSimTest, BadInputExitsTwoAndWritesNothing) {
  const auto out = scratch() / "bad.json";
  const std::string cases[] = {
      " --vary simulation.population.no_such_trait=1,2",
      " --vary physics.puncture.yield_force_N=1,x",
      " --shard 3/3",
      " --shard 1",
      " --validate-normal f=0,design=2x2",
  };
  for (const auto& extra : cases) {
    auto r = heritage(run_args(out) + extra);
    EXPECT_EQ(r.exit_code, 2) << extra << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_NE(r.output.find(extra.substr(1, extra.find(' ', 1) - 1)), std::string::npos) << r.output;
    EXPECT_TRUE(std::filesystem::is_empty(scratch())) << extra;
  }
}

TEST_F(PowerSimTest, MergeRefusesShardsOfDifferentRunsAndMissingShards) {
  const auto a = scratch() / "a.json", b = scratch() / "b.json";
  const std::string run = " power-sim --protocol " + pilot() + " --participants 6 --replicates 1 --out ";
  auto ra = heritage(run + a.string() + " --seed 5 --shard 0/2");
  ASSERT_EQ(ra.exit_code, 0) << ra.output;
  auto rb = heritage(run + b.string() + " --seed 6 --shard 1/2");
  ASSERT_EQ(rb.exit_code, 0) << rb.output;
  const auto out = scratch() / "merged.json";
  auto m = heritage(" power-sim merge " + a.string() + " " + b.string() + " --out " + out.string());
  EXPECT_EQ(m.exit_code, 2) << m.output;
  EXPECT_NE(m.output.find("different run"), std::string::npos) << m.output;
  auto missing = heritage(" power-sim merge " + a.string() + " --out " + out.string());
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("missing"), std::string::npos) << missing.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(scratch() / "merged.svg"));
}

TEST_F(PowerSimTest, ShardKilledMidRunResumesToTheSameResult) {
  const auto out = scratch() / "killed.json";
  const auto checkpoint = scratch() / "killed.json.checkpoint";
  const std::string cmd = testing::heritage_bin().string() + run_args(out) + " --checkpoint-every 1";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + cmd + " >/dev/null 2>&1").c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Kill it once its first checkpoint is on disk, before it ends.
  bool exited = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (!std::filesystem::exists(checkpoint) && std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_FALSE(exited) << "the run ended before its first checkpoint";
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_FALSE(std::filesystem::exists(out));
  auto resumed = heritage(run_args(out) + " --checkpoint-every 1");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resumed from the checkpoint"), std::string::npos) << resumed.output;
  EXPECT_EQ(resumed.output.find("(0 resumed from the checkpoint)"), std::string::npos) << resumed.output;
  EXPECT_EQ(slurp(out), serial());
}

TEST_F(PowerSimTest, VaryGivesOneCellPerValue) {
  const auto out = scratch() / "vary.json";
  auto r = heritage(" power-sim --protocol " + pilot() +
                    " --participants 6 --replicates 1 --out " + out.string() +
                    " --vary simulation.population.depth_sd_mono_mm=0.3,1.2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(slurp(out));
  ASSERT_EQ(j["cells"].size(), 2u);
  EXPECT_EQ(j["cells"][0]["vary_value"], 0.3);
  EXPECT_EQ(j["cells"][1]["vary_value"], 1.2);
  EXPECT_EQ(j["identity"]["vary"]["name"], "simulation.population.depth_sd_mono_mm");
}

// A protocol with a sealed analysis plan: its ANOVA hypotheses are the
// effects (in every scope analysed), a hypothesis on another model is named
// as not simulated, and nothing else is tested.
TEST_F(PowerSimTest, TheSealedPlansHypothesesAreTheEffects) {
  std::ifstream in(pilot());
  nlohmann::json protocol = nlohmann::json::parse(in);
  for (auto& task : protocol["tasks"])
    task["scene"] = (testing::source_dir() / "protocols" / task["scene"].get<std::string>()).string();
  protocol["analysis_plan"] = {
      {"alpha", 0.05},
      {"correction", "holm"},
      {"primary", {{{"measure", "tct_s"}, {"model", "anova"}}}},
      {"secondary", {{{"measure", "realism"}, {"model", "clmm"}}}},
      {"hypotheses",
       {{{"id", "H1"}, {"text", "TCT differs by mode."}, {"measure", "tct_s"}, {"effect", "mode"}},
        {{"id", "H2"}, {"text", "Realism differs by mode."}, {"measure", "realism"}, {"effect", "mode"}}}}};
  const auto file = scratch() / "planned.json";
  std::ofstream(file) << protocol.dump(2);
  const auto out = scratch() / "planned-power.json";
  auto r = heritage(" power-sim --protocol " + file.string() + " --participants 8 --replicates 1 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(j["identity"]["effects_from"], "analysis_plan");
  ASSERT_EQ(j["identity"]["effects"].size(), 1u) << j["identity"]["effects"].dump();
  EXPECT_EQ(j["identity"]["effects"][0]["id"], "tct_s: mode");
  ASSERT_EQ(j["identity"]["not_simulated"].size(), 1u);
  EXPECT_EQ(j["identity"]["not_simulated"][0], "H2 (realism: clmm)");
  // Without a plan every ANOVA effect is tested.
  const auto all = nlohmann::json::parse(serial());
  EXPECT_EQ(all["identity"]["effects_from"], "every ANOVA effect");
  EXPECT_GT(all["identity"]["effects"].size(), 1u);
}

// The fast path leaves out the fabric's displacement field: only the
// renderer reads it, so every planned effect's test is the same with it.
TEST_F(PowerSimTest, LeavingOutVisualOnlyEffectsChangesNoOutcome) {
  std::ifstream in(pilot());
  std::stringstream text;
  text << in.rdbuf();
  ReplicateSpec spec{text.str(), pilot(), testing::source_dir() / "protocols", 8, 21, false, true};
  const std::vector<PlannedEffect> effects = {{"tct_s", "mode", "all"}, {"mean_error_mm", "mode", "embroidery"},
                                              {"camera_checks", "mode", "embroidery"}, {"realism", "mode:material", "all"}};
  auto fast = run_replicate(spec, effects);
  ASSERT_TRUE(fast.ok()) << fast.error().message();
  spec.skip_visual_only_effects = false;
  auto full = run_replicate(spec, effects);
  ASSERT_TRUE(full.ok()) << full.error().message();
  ASSERT_EQ(fast->effects.size(), effects.size());
  for (size_t e = 0; e < effects.size(); ++e) {
    EXPECT_TRUE(std::isfinite(fast->effects[e].p)) << effects[e].id();
    EXPECT_EQ(fast->effects[e].p, full->effects[e].p) << effects[e].id();
    EXPECT_EQ(fast->effects[e].effect_size, full->effects[e].effect_size) << effects[e].id();
  }
  EXPECT_EQ(fast->ticks, full->ticks);
}

// f = 0.25, 2x2 between, N = 128: G*Power's power is 0.80 for each effect.
// The simulated count of significant replicates must lie in the central
// 99.9 % of Binomial(R, analytic power).
TEST_F(PowerSimTest, ValidationModeAgreesWithTheNoncentralF) {
  PowerSimOptions o;
  o.protocol_path = pilot();
  o.participants = {64, 128};
  o.replicates = 1000;
  o.seed = 3;
  o.jobs = 2;
  o.validate = NormalModel{0.25, {2, 2}};
  auto r = run_power_sim(o, log());
  ASSERT_TRUE(r.ok()) << r.error().message();
  ASSERT_TRUE(r->complete());
  const auto cells = summarise(*r);
  ASSERT_EQ(cells.size(), 2u);
  for (const auto& cell : cells) {
    ASSERT_EQ(cell.effects.size(), 3u);  // A, B, A:B
    for (size_t e = 0; e < cell.effects.size(); ++e) {
      const auto& p = cell.effects[e];
      auto analytic = analysis::power_at(analysis::BetweenDesign{1.0, 4}, 0.25, 0.05, static_cast<size_t>(cell.participants));
      ASSERT_TRUE(analytic.ok());
      const boost::math::binomial_distribution<double> b(o.replicates, analytic->power);
      const double lo = boost::math::quantile(b, 0.0005), hi = boost::math::quantile(b, 0.9995);
      EXPECT_GE(p.significant, lo) << p.id << " N=" << cell.participants << " analytic " << analytic->power;
      EXPECT_LE(p.significant, hi) << p.id << " N=" << cell.participants << " analytic " << analytic->power;
      EXPECT_EQ(p.undefined, 0);
    }
  }
  // N = 128 is G*Power's answer for 0.80.
  auto at128 = analysis::power_at(analysis::BetweenDesign{1.0, 4}, 0.25, 0.05, 128);
  ASSERT_TRUE(at128.ok());
  EXPECT_NEAR(at128->power, 0.80, 0.01);
}

}  // namespace
}  // namespace heritage::study::power
