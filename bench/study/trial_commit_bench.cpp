// The latency of committing one trial (summary row, metrics, audit row and
// session advance in one transaction), against durability: synchronous=FULL
// (the store's policy, fsync at every commit) versus NORMAL (WAL fsync only at
// checkpoints; a power cut may lose the last commits), and the number of
// metrics per trial. Reports the p50/p99 of Session::end_trial; the goal is
// p99 <= 5 ms with FULL.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "bench/study/bench_study_setup.hpp"

namespace heritage::bench {
namespace {

void BM_TrialCommit(benchmark::State& state) {
  const bool full = state.range(0) == 2;
  const int metric_count = static_cast<int>(state.range(1));
  BenchStudy study;
  auto db = std::move(study::store::open_study(study.db_path)).value();
  if (!full) CHECK(db.exec("PRAGMA synchronous = NORMAL").ok());
  std::vector<study::Metric> metrics;
  for (int i = 0; i < metric_count; ++i) metrics.push_back({"metric_" + std::to_string(i), 1.0 + i, "1"});
  std::vector<double> latencies_ms;
  int participant = 0;
  std::optional<study::Session> session;
  for (auto _ : state) {
    state.PauseTiming();
    if (!session || (session->state() != study::SessionState::task && session->state() != study::SessionState::created)) {
      study::EnrollRequest r;
      r.gender = participant++ % 2 ? 'M' : 'F';
      r.age_years = 25;
      session.emplace(std::move(study::Session::enroll(db, study.protocol, r, {common::virtual_utc(participant), "bench",
                                                                               study::seeded_code_source(1)}))
                          .value());
    }
    auto trial = session->begin_trial(common::virtual_utc(1));
    CHECK(trial.ok());
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    CHECK(session->end_trial(*trial, metrics, common::virtual_utc(2)).ok());
    latencies_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(latencies_ms.begin(), latencies_ms.end());
  auto pct = [&](double p) { return latencies_ms[std::min(latencies_ms.size() - 1, static_cast<size_t>(p * latencies_ms.size()))]; };
  state.counters["p50_ms"] = pct(0.50);
  state.counters["p99_ms"] = pct(0.99);
  state.counters["max_ms"] = latencies_ms.back();
  state.SetLabel(full ? "synchronous=FULL" : "synchronous=NORMAL");
}
BENCHMARK(BM_TrialCommit)->ArgNames({"sync", "metrics"})->Args({2, 3})->Args({2, 12})->Args({1, 3})->Args({1, 12})
    ->Iterations(400)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace heritage::bench
