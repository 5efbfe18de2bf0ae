// Telemetry through the logger thread (ring -> decimation -> BLOB chunks ->
// SQLite, synchronous=FULL). A producer thread pushes 1 kHz-stamped samples
// as fast as the ring accepts them.
//   - BM_TelemetryThroughput/chunk_samples: sustained throughput against the
//     1 kHz a haptic trial needs; the goal is >= 10x. The knob is the chunk
//     size: bigger chunks mean fewer rows and fewer bytes of row overhead, but
//     more samples lost to a crash in an unflushed chunk (at most one chunk
//     per trial; end_trial flushes).
//   - BM_TelemetryRate/rate_Hz: the knob telemetry_rate of `heritage bench
//     report` (bench/knob.hpp). The 1 kHz samples of an embroidery stitching
//     path driven through engine::step are logged at the rate and read back
//     from the study file; counter "error" is the RMS of |F_sent(t) -
//     F_rec(t)| [N], F_rec linearly interpolated between the stored samples,
//     against the 1 kHz trace. The time is logging the path; the shipped
//     default is paper-replication.json's rate.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include "bench/engine/stitch_path.hpp"
#include "bench/knob.hpp"
#include "bench/study/bench_study_setup.hpp"
#include "engine/scene/scene.hpp"
#include "engine/step.hpp"
#include "study/logger/logger.hpp"
#include "study/logger/telemetry.hpp"

namespace heritage::bench {
namespace {

struct LoggedRun {
  double elapsed_s = 0;
  std::uint64_t samples_written = 0;
};

// Pushes n samples (sample(k) for k = 0..n-1) through a fresh logger into db_path; the wall time from the
// first push to the flush.
template <class Sample>
LoggedRun log_samples(const std::filesystem::path& db_path, const study::LoggerOptions& options, int n, Sample sample) {
  study::LoggerChannels channels(64, 1 << 15);
  auto logger = std::move(study::Logger::start(db_path, channels, options)).value();
  const auto t0 = std::chrono::steady_clock::now();
  std::thread producer([&] {
    for (int k = 0; k < n; ++k) {
      const study::TrialSample s = sample(k);
      while (!channels.try_offer_sample(s)) std::this_thread::yield();
    }
  });
  producer.join();
  CHECK(logger->flush().ok());
  LoggedRun run;
  run.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(logger->stop().ok());
  run.samples_written = logger->stats().samples_written;
  return run;
}

// A throw-away study with one participant in one open trial.
struct BenchTrial {
  BenchStudy study;
  study::store::Database db = std::move(study::store::open_study(study.db_path)).value();
  study::Session session = std::move(study::Session::enroll(db, study.protocol, {'F', 25, false, std::nullopt},
                                                            {common::virtual_utc(1), "bench", study::seeded_code_source(1)}))
                               .value();
  std::int64_t trial_id = std::move(session.begin_trial(common::virtual_utc(2))).value().trial_id;
};

void BM_TelemetryThroughput(benchmark::State& state) {
  const int chunk = static_cast<int>(state.range(0));
  constexpr int kSamples = 200000;
  BenchTrial bt;
  double samples_per_s = 0;
  long long base = 0;
  for (auto _ : state) {
    const LoggedRun run = log_samples(bt.study.db_path, {.telemetry_rate_Hz = 1000, .chunk_samples = chunk}, kSamples, [&](int k) {
      study::TrialSample s;
      s.trial_id = bt.trial_id;
      s.sample.t_s = 0.001 * static_cast<double>(base + k);
      s.sample.position_m = {0.001 * k, 0.0, 0.0};
      return s;
    });
    CHECK_EQ(run.samples_written, static_cast<std::uint64_t>(kSamples));
    samples_per_s = kSamples / run.elapsed_s;
    base += kSamples;
    state.SetIterationTime(run.elapsed_s);
  }
  state.counters["samples_per_s"] = samples_per_s;
  state.counters["x_1kHz"] = samples_per_s / 1000.0;
  state.counters["bytes_per_sample"] = static_cast<double>(study::kTelemetryRecordBytes);
}
BENCHMARK(BM_TelemetryThroughput)->ArgName("chunk_samples")->Arg(10)->Arg(100)->Arg(1000)->Iterations(3)->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// The 1 kHz telemetry of the stitching path through silk_embroidery.json, as the servo loop records it.
std::vector<study::TelemetrySample> stitching_telemetry() {
  auto scene = engine::load_scene(std::string(HERITAGE_SOURCE_DIR) + "/protocols/scenes/silk_embroidery.json");
  CHECK(scene.ok());
  const engine::Model model = std::move(engine::Model::build(*scene)).value();
  engine::State state = engine::make_state(model);
  std::vector<study::TelemetrySample> out;
  const auto path = stitching_path(model);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const engine::ForceCommand f = engine::step(model, state, path[i], 1e-3);
    state.events.clear();
    study::TelemetrySample s;
    s.t_s = 1e-3 * static_cast<double>(i);
    s.position_m = path[i].position_m;
    s.velocity_m_per_s = path[i].velocity_m_per_s;
    s.force_commanded_N = s.force_sent_N = f.force_N;
    out.push_back(s);
  }
  return out;
}

// RMS over the trace of |F(t) - F_rec(t)|, F_rec linear between the stored samples (held beyond them).
double force_rms_error_N(const std::vector<study::TelemetrySample>& trace, const std::vector<study::TelemetrySample>& stored) {
  CHECK(!stored.empty());
  double sum = 0;
  std::size_t j = 0;
  for (const auto& s : trace) {
    while (j + 1 < stored.size() && stored[j + 1].t_s <= s.t_s) ++j;
    glm::dvec3 rec = stored[j].force_sent_N;
    if (j + 1 < stored.size() && s.t_s > stored[j].t_s) {
      const double w = (s.t_s - stored[j].t_s) / (stored[j + 1].t_s - stored[j].t_s);
      rec = stored[j].force_sent_N + w * (stored[j + 1].force_sent_N - stored[j].force_sent_N);
    }
    const glm::dvec3 d = rec - s.force_sent_N;
    sum += glm::dot(d, d);
  }
  return std::sqrt(sum / static_cast<double>(trace.size()));
}

void BM_TelemetryRate(benchmark::State& state) {
  const double rate_Hz = static_cast<double>(state.range(0));
  static const std::vector<study::TelemetrySample> trace = stitching_telemetry();
  const int n = static_cast<int>(trace.size());
  BenchTrial bt;
  const study::LoggerOptions options{.telemetry_rate_Hz = rate_Hz};
  double offset_s = 0;
  auto sample = [&](int k) {
    study::TrialSample s{bt.trial_id, trace[static_cast<std::size_t>(k)]};
    s.sample.t_s += offset_s;
    return s;
  };
  // Once for the error: what the logger stored of the path, read back from the study file.
  (void)log_samples(bt.study.db_path, options, n, sample);
  double error_N = 0;
  {
    const auto stored = std::move(study::read_trial_telemetry(bt.db, bt.trial_id)).value();
    error_N = force_rms_error_N(trace, stored.samples);
    state.counters["stored_samples"] = static_cast<double>(stored.samples.size());
  }
  for (auto _ : state) {
    offset_s += 1e-3 * n + 1.0;
    state.SetIterationTime(log_samples(bt.study.db_path, options, n, sample).elapsed_s);
  }
  state.counters["path_s"] = 1e-3 * n;
  report_knob(state,
              {.knob = "telemetry_rate", .value = std::to_string(state.range(0)) + " Hz",
               .is_default = rate_Hz == bt.study.protocol.telemetry_rate_Hz, .error_unit = "N"},
              error_N);
}
BENCHMARK(BM_TelemetryRate)->ArgName("rate_Hz")->Arg(1000)->Arg(500)->Arg(250)->Arg(100)->Arg(50)->Arg(20)->Arg(10)
    ->Iterations(10)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace heritage::bench
