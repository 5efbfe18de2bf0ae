// Linear mixed models (issue 16) side by side with R in one run:
//  - BM_LmmSatterthwaite: log_tct_s ~ mode * task + (task | participant) on
//    120 participants x 2 tasks x 20 trials (4800 rows), REML fit plus the
//    t-tests and Type III F-tests with Satterthwaite df. Goal: <= 1/10 of
//    lmerTest's time (lmer + summary + anova).
//  - BM_LmmKenwardRoger: the same with Kenward-Roger. Goal: <= 1/50 of
//    pbkrtest's time through lmerTest (summary + anova with ddf = "Kenward-Roger").
//  - BM_Lmm1e5Fit: y ~ x + (x | participant), 1000 participants x 100
//    trials, the REML fit only. Goal: <= 1 s.
// Timed from the model frame (R: from the data frame; neither reads the
// CSV). R is timed by bench/analysis/lmm_bench.R through Rscript, once, on
// the CSV files written here; its medians are the R_s counters and
// R_over_ours their ratio to our mean. Set HERITAGE_BENCH_NO_R=1 (or have no
// Rscript) to skip R.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>

#include "analysis/csv.hpp"
#include "analysis/models/formula.hpp"
#include "analysis/models/lmm.hpp"
#include "analysis/models/lmm_tests.hpp"
#include "analysis/models/model_frame.hpp"

namespace {

using namespace heritage::analysis;
using namespace heritage::analysis::models;

std::string temp_file(const char* name) { return (std::filesystem::temp_directory_path() / name).string(); }

// 120 participants (60 per mode) x 2 tasks x 20 trials of log completion time.
const std::string& trials_csv() {
  static const std::string path = [] {
    const std::string p = temp_file("heritage-lmm-trials.csv");
    std::ofstream out(p);
    out << "participant,mode,task,trial,log_tct_s\n";
    std::mt19937_64 rng(16);
    std::normal_distribution<double> z(0.0, 1.0);
    for (int s = 0; s < 120; ++s) {
      const double u0 = 0.25 * z(rng), u1 = 0.15 * z(rng);
      const char* mode = s % 2 ? "visual" : "haptic";
      for (int t = 0; t < 2; ++t)
        for (int k = 0; k < 20; ++k) {
          const double y = 3.5 + 0.2 * (s % 2) + 0.4 * t - 0.1 * (s % 2) * t + u0 + u1 * t + 0.3 * z(rng);
          char buf[128];
          std::snprintf(buf, sizeof buf, "P%03d,%s,%s,%d,%.6f\n", s, mode, t ? "stitch" : "glaze", k, y);
          out << buf;
        }
    }
    return p;
  }();
  return path;
}

// 1000 participants x 100 trials, random intercept and slope on x.
const std::string& big_csv() {
  static const std::string path = [] {
    const std::string p = temp_file("heritage-lmm-1e5.csv");
    std::ofstream out(p);
    out << "participant,x,y\n";
    std::mt19937_64 rng(17);
    std::normal_distribution<double> z(0.0, 1.0);
    for (int s = 0; s < 1000; ++s) {
      const double u0 = 0.5 * z(rng), u1 = 0.2 * z(rng);
      for (int k = 0; k < 100; ++k) {
        const double x = k / 10.0;
        char buf[96];
        std::snprintf(buf, sizeof buf, "S%04d,%.1f,%.6f\n", s, x, 1.0 + 0.3 * x + u0 + u1 * x + z(rng));
        out << buf;
      }
    }
    return p;
  }();
  return path;
}

struct Problem {
  DataFrame data;
  ModelFrame frame;
};

Problem load(const std::string& csv, const std::string& formula_text) {
  auto table = read_csv(csv);
  auto formula = parse_formula(formula_text);
  if (!table || !formula) std::abort();
  auto data = data_frame_from_csv(*table, {}, {});
  if (!data) std::abort();
  auto frame = build_model_frame(*formula, *data);
  if (!frame) std::abort();
  return {std::move(*data), std::move(*frame)};
}

const std::map<std::string, double>& r_seconds() {
  static const std::map<std::string, double> times = [] {
    std::map<std::string, double> t;
    if (std::getenv("HERITAGE_BENCH_NO_R") || std::system("command -v Rscript > /dev/null 2>&1") != 0) return t;
    const std::string cmd = "Rscript " + std::string(HERITAGE_SOURCE_DIR) + "/bench/analysis/lmm_bench.R " +
                            trials_csv() + " " + big_csv() + " 2>/dev/null";
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return t;
    char line[256];
    while (std::fgets(line, sizeof line, p)) {
      std::string s(line);
      const auto comma = s.find(',');
      if (comma != std::string::npos) t[s.substr(0, comma)] = std::atof(s.c_str() + comma + 1);
    }
    pclose(p);
    return t;
  }();
  return times;
}

template <typename F>
void run(benchmark::State& state, const char* r_name, F&& body) {
  double total = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    body();
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const double ours = total / static_cast<double>(state.iterations());
  const auto& r = r_seconds();
  if (auto it = r.find(r_name); it != r.end()) {
    state.counters["R_s"] = it->second;
    state.counters["R_over_ours"] = it->second / ours;
  }
}

void BM_LmmSatterthwaite(benchmark::State& state) {
  static const Problem p = load(trials_csv(), "log_tct_s ~ mode * task + (task | participant)");
  run(state, "lmm_satterthwaite", [&] {
    auto fit = fit_lmm(p.frame);
    auto tests = test_lmm(*fit, p.frame, p.data, DfMethod::satterthwaite);
    benchmark::DoNotOptimize(tests->anova.data());
  });
}
BENCHMARK(BM_LmmSatterthwaite)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LmmKenwardRoger(benchmark::State& state) {
  static const Problem p = load(trials_csv(), "log_tct_s ~ mode * task + (task | participant)");
  run(state, "lmm_kenward_roger", [&] {
    auto fit = fit_lmm(p.frame);
    auto tests = test_lmm(*fit, p.frame, p.data, DfMethod::kenward_roger);
    benchmark::DoNotOptimize(tests->anova.data());
  });
}
BENCHMARK(BM_LmmKenwardRoger)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Lmm1e5Fit(benchmark::State& state) {
  static const Problem p = load(big_csv(), "y ~ x + (x | participant)");
  run(state, "lmm_1e5_fit", [&] {
    auto fit = fit_lmm(p.frame);
    benchmark::DoNotOptimize(fit->beta.data());
  });
}
BENCHMARK(BM_Lmm1e5Fit)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
