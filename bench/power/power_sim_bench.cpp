// One power-sim replicate against `heritage simulate` on the same study: the
// paper-replication protocol at N participants, one thread each, the same
// seed. `simulate` stores everything on a durable database (synchronous=FULL,
// telemetry at the protocol's rate); the replicate is the fast path
// (study/power: scratch database with synchronous=OFF, no telemetry) and
// includes its analysis. Goal: >= 5,000x real time per core for the replicate
// (issue 19).
//   x_realtime_per_core   simulated seconds per wall second, one core
//   simulated_s           simulated time of the N sessions [s]
//   wall_s                wall time of one iteration [s]
#include <unistd.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/check.hpp"
#include "common/log.hpp"
#include "study/participants/simulate.hpp"
#include "study/power/power_sim.hpp"

namespace heritage::bench {
namespace {

std::filesystem::path protocol_path() { return std::filesystem::path(HERITAGE_SOURCE_DIR) / "protocols/paper-replication.json"; }

void report(benchmark::State& state, double simulated_s, double wall_s) {
  state.counters["simulated_s"] = simulated_s;
  state.counters["wall_s"] = wall_s;
  state.counters["x_realtime_per_core"] = simulated_s / wall_s;
}

void BM_Simulate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto dir = std::filesystem::temp_directory_path() / ("heritage-bench-power-" + std::to_string(::getpid()));
  common::Log quiet([](const common::LogRecord&) {});
  double simulated_s = 0, wall_s = 0;
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    study::participants::SimulateOptions o;
    o.protocol_path = protocol_path();
    o.db_path = dir / "study.db";
    o.participants = n;
    o.seed = 11;
    const auto t0 = std::chrono::steady_clock::now();
    auto r = study::participants::simulate_study(o, quiet);
    wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(r.ok());
    simulated_s = r->simulated_s;
    state.SetIterationTime(wall_s);
  }
  std::filesystem::remove_all(dir);
  report(state, simulated_s, wall_s);
}

void BM_PowerSimReplicate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::ifstream in(protocol_path());
  std::stringstream text;
  text << in.rdbuf();
  study::power::ReplicateSpec spec{text.str(), protocol_path().string(), protocol_path().parent_path(), n, 11, false};
  double simulated_s = 0, wall_s = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = study::power::run_replicate(spec, {});
    wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(r.ok());
    simulated_s = r->simulated_s;
    state.SetIterationTime(wall_s);
  }
  report(state, simulated_s, wall_s);
}

BENCHMARK(BM_Simulate)->ArgName("N")->Arg(24)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_PowerSimReplicate)->ArgName("N")->Arg(24)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

}  // namespace
}  // namespace heritage::bench
