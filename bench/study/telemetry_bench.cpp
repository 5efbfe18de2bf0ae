// Sustained telemetry throughput of the logger thread (ring -> decimation ->
// BLOB chunks -> SQLite, synchronous=FULL) against the 1 kHz a haptic trial
// needs; the goal is >= 10x. The knob is the chunk size: bigger chunks mean
// fewer rows and fewer bytes of row overhead, but more samples lost to a
// crash in an unflushed chunk (at most one chunk per trial; end_trial
// flushes). A producer thread pushes 1 kHz-stamped samples as fast as the
// ring accepts them.
#include <benchmark/benchmark.h>

#include <chrono>
#include <thread>

#include "bench/study/bench_study_setup.hpp"
#include "study/logger/logger.hpp"

namespace heritage::bench {
namespace {

void BM_TelemetryThroughput(benchmark::State& state) {
  const int chunk = static_cast<int>(state.range(0));
  constexpr int kSamples = 200000;
  BenchStudy study;
  auto db = std::move(study::store::open_study(study.db_path)).value();
  auto session = std::move(study::Session::enroll(db, study.protocol, {'F', 25, false, std::nullopt},
                                                  {common::virtual_utc(1), "bench", study::seeded_code_source(1)}))
                     .value();
  const auto trial = std::move(session.begin_trial(common::virtual_utc(2))).value();
  double samples_per_s = 0;
  std::uint64_t written = 0;
  long long base = 0;
  for (auto _ : state) {
    study::LoggerChannels channels(64, 1 << 15);
    auto logger = std::move(study::Logger::start(study.db_path, channels, {.telemetry_rate_Hz = 1000, .chunk_samples = chunk})).value();
    const auto t0 = std::chrono::steady_clock::now();
    std::thread producer([&] {
      study::TrialSample s;
      s.trial_id = trial.trial_id;
      for (int k = 0; k < kSamples; ++k) {
        s.sample.t_s = 0.001 * static_cast<double>(base + k);
        s.sample.position_m = {0.001 * k, 0.0, 0.0};
        while (!channels.try_offer_sample(s)) std::this_thread::yield();
      }
    });
    producer.join();
    CHECK(logger->flush().ok());
    const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(logger->stop().ok());
    written = logger->stats().samples_written;
    CHECK_EQ(written, static_cast<std::uint64_t>(kSamples));
    samples_per_s = kSamples / elapsed_s;
    base += kSamples;
    state.SetIterationTime(elapsed_s);
  }
  state.counters["samples_per_s"] = samples_per_s;
  state.counters["x_1kHz"] = samples_per_s / 1000.0;
  state.counters["bytes_per_sample"] = static_cast<double>(study::kTelemetryRecordBytes);
}
BENCHMARK(BM_TelemetryThroughput)->ArgName("chunk_samples")->Arg(10)->Arg(100)->Arg(1000)->Iterations(3)->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace heritage::bench
